#pragma once
// Counts global operator new calls, to prove that hot paths do not allocate.
#include <cstddef>

namespace modyn::test {
// Number of operator new calls since the program started.
std::size_t allocationCount();
// Allocations made while running f.
template <class F>
std::size_t allocationsDuring(F&& f) {
  const std::size_t before = allocationCount();
  f();
  return allocationCount() - before;
}
}  // namespace modyn::test
