#pragma once
// Reading ../shared/robots/reference/*.json in the tests.
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "modyn/math/types.hpp"

namespace modyn::test {

inline nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

inline VectorX toVector(const nlohmann::json& a) {
  VectorX v(static_cast<Eigen::Index>(a.size()));
  for (size_t i = 0; i < a.size(); ++i) v(static_cast<Eigen::Index>(i)) = a[i].get<double>();
  return v;
}

// Row-major flat array to a rows x cols matrix.
inline MatrixX toMatrix(const nlohmann::json& a, Eigen::Index rows, Eigen::Index cols) {
  if (a.size() != static_cast<size_t>(rows * cols))
    throw std::runtime_error("reference matrix has " + std::to_string(a.size()) + " entries, expected " +
                             std::to_string(rows * cols));
  MatrixX m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c) m(r, c) = a[static_cast<size_t>(r * cols + c)].get<double>();
  return m;
}

}  // namespace modyn::test
