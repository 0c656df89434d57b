#include "modyn/errors.hpp"

namespace modyn {

namespace {
std::string location(const std::string& file, int line) {
  std::string s;
  s.reserve(file.size() + 16);
  s.append(file);
  if (line > 0) s.append(":").append(std::to_string(line));
  s.append(": ");
  return s;
}
}  // namespace

ParseError::ParseError(const std::string& file, int line, const std::string& what)
    : Error(location(file, line) + what), file_(file), line_(line) {}

}  // namespace modyn
