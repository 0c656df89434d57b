#pragma once
// prefix followed by k ("j3"), built by appending: GCC 12 at -O3 warns falsely
// (-Wstringop-overflow) about "j" + std::to_string(k).
#include <string>

namespace modyn::design {

inline std::string indexedName(const char* prefix, int k) {
  return std::string(prefix).append(std::to_string(k));
}

}  // namespace modyn::design
