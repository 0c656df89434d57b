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

const char* toString(ElementKind kind) {
  switch (kind) {
    case ElementKind::None:
      return "none";
    case ElementKind::Base:
      return "base";
    case ElementKind::Joint:
      return "joint";
    case ElementKind::Link:
      return "link";
    case ElementKind::Body:
      return "body";
    case ElementKind::Frame:
      return "frame";
    case ElementKind::Rod:
      return "connecting rod";
    case ElementKind::CutJoint:
      return "cut joint";
    case ElementKind::Spring:
      return "spring";
    case ElementKind::Load:
      return "external load";
    case ElementKind::Assembly:
      return "assembly";
  }
  return "?";
}

Error::Error(const std::string& what, ElementKind kind, std::string component)
    : std::runtime_error(what), kind_(kind), component_(std::move(component)) {}

ModelError::ModelError(const ModelError& e, const std::string& file, int line)
    : Error(location(file, line) + e.what(), e.kind(), e.component()), file_(file), line_(line) {}

ParseError::ParseError(const std::string& file, int line, const std::string& what)
    : Error(location(file, line) + what), file_(file), line_(line) {}

}  // namespace modyn
