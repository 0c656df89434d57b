#pragma once
// Internal to modyn (not installed): the one way model, catalogue and assembly
// files are read from disk, with a clear ParseError for a file that is missing,
// a directory, unreadable or binary.
#include <string>

namespace modyn::io {

// The whole file as text; throws ParseError(path, 0, ...) naming the problem.
std::string readTextFile(const std::string& path);

}  // namespace modyn::io
