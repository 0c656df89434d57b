#pragma once
// One exception family for everything modyn reports. Messages name the file and
// line, or the component and connector, and say what is wrong.
#include <stdexcept>
#include <string>

namespace modyn {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An invalid or non-physical model description (found by connect() or init()).
class ModelError : public Error {
 public:
  using Error::Error;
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
