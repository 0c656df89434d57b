#pragma once
// The bodies supporting a body (those whose joints move it), root first,
// written into data.path: walking `parent` gives them leaf first, and
// Model::depth says where each goes. Part of the layout layer.
#include <span>

#include "modyn/compile/data.hpp"

namespace modyn::detail {

inline std::span<const int> supportRootFirst(const Model& m, Data& d, int body) {
  const int n = m.depth[body];
  int k = n;
  for (int b = body; b > 0; b = m.parent[b]) d.path[--k] = b;
  return {d.path.data(), static_cast<size_t>(n)};
}

}  // namespace modyn::detail
