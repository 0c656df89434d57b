// Reading a model file (see text_file.hpp).
#include "text_file.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "modyn/errors.hpp"

namespace modyn::io {

std::string readTextFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw ParseError(path, 0, "cannot open the file: it does not exist");
  if (fs::is_directory(st))
    throw ParseError(path, 0, "is a directory; give the path of a model file inside it");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ParseError(
        path, 0, std::string("cannot open the file for reading (") + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ParseError(path, 0, "error while reading the file");
  std::string s = std::move(text).str();
  // Text formats have no NUL bytes; a parser would stop at one and see an
  // empty or truncated document.
  if (const size_t nul = s.find('\0'); nul != std::string::npos)
    throw ParseError(path, 0,
                     "is a binary file, not text (byte " + std::to_string(nul) +
                         " is NUL); give a YAML or URDF model file");
  return s;
}

}  // namespace modyn::io
