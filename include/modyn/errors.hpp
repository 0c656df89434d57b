#pragma once
// One exception family for everything modyn reports. Messages name the file and
// line, or the component and connector, and say what is wrong.
#include <stdexcept>
#include <string>

namespace modyn {

class Component;

// What an error is about.
enum class ElementKind {
  None,
  Base,
  Joint,
  Link,
  Body,
  Frame,
  Rod,
  CutJoint,
  Spring,
  Load,
  Assembly
};
const char* toString(ElementKind kind);

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  // About one element: `component` is a component's full name ("arm/r1"), which
  // is also the name of its joint, body or frame in the Model, so that a file
  // reader can report the line the element came from.
  Error(const std::string& what, ElementKind kind, std::string component);
  // About component `c` (its kind and full name).
  Error(const std::string& what, const Component& c);

  ElementKind kind() const { return kind_; }
  const std::string& component() const { return component_; }  // "" if none

 private:
  ElementKind kind_ = ElementKind::None;
  std::string component_;
};

// An invalid or non-physical model description (found by connect() or init()).
class ModelError : public Error {
 public:
  using Error::Error;
  // `e` placed where its element is written: the message gains "file:line: ".
  ModelError(const ModelError& e, const std::string& file, int line);

  // Where the element is written ("" and 0 unless a file reader placed it).
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_ = 0;
};

// A malformed model file; the message starts with "file:line: ".
class ParseError : public Error {
 public:
  ParseError(const std::string& file, int line, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

// Bad arguments to an algorithm (wrong vector size, unknown frame, ...).
class ArgumentError : public Error {
 public:
  using Error::Error;
};

// A kinematic loop that cannot close in the requested configuration.
class ClosureError : public Error {
 public:
  using Error::Error;
};

}  // namespace modyn
