#pragma once
// Counts global operator new calls, to prove that hot paths do not allocate.
#include <cstddef>

namespace modyn::test {
// Number of allocations since the program started: every malloc (so Eigen's
// dynamic matrices too) in a build without sanitizers, operator new calls
// under AddressSanitizer (which owns malloc).
std::size_t allocationCount();
// Whether malloc itself is counted (false under AddressSanitizer).
bool countsMalloc();
// Allocations made while running f.
template <class F>
std::size_t allocationsDuring(F&& f) {
  const std::size_t before = allocationCount();
  f();
  return allocationCount() - before;
}
}  // namespace modyn::test
