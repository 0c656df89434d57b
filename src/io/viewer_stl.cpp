// STL meshes for the viewer (include/modyn/io/viewer.hpp): ASCII and binary.
// Errors name the byte offset (the file:offset of a binary file has no line).
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "modyn/errors.hpp"
#include "modyn/io/viewer.hpp"

namespace modyn {

namespace {

[[noreturn]] void failAt(const std::string& source, std::size_t offset, const std::string& what) {
  throw ParseError(source + ":" + std::to_string(offset), 0, what);
}

// A binary file is 80 header bytes, a uint32 count and 50 bytes a triangle.
// Some binary files start with "solid" too, so the size decides first.
bool looksBinary(const std::string& bytes) {
  if (bytes.size() < 84) return false;
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  if (84 + 50 * static_cast<std::uint64_t>(n) == bytes.size()) return true;
  return bytes.compare(0, 5, "solid") != 0;
}

TriangleMesh readBinary(const std::string& bytes, const std::string& source) {
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  const std::uint64_t expected = 84 + 50 * static_cast<std::uint64_t>(n);
  if (bytes.size() < expected)
    failAt(source, bytes.size(),
           "binary STL ends early: " + std::to_string(n) + " triangles need " +
               std::to_string(expected) + " bytes, the file has " + std::to_string(bytes.size()));
  TriangleMesh mesh;
  mesh.vertices.resize(9 * static_cast<std::size_t>(n));
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t at = 84 + 50 * static_cast<std::size_t>(t) + 12;  // after the normal
    std::memcpy(&mesh.vertices[9 * static_cast<std::size_t>(t)], bytes.data() + at, 36);
    for (int k = 0; k < 9; ++k)
      if (!std::isfinite(mesh.vertices[9 * static_cast<std::size_t>(t) + k]))
        failAt(source, at + 4 * static_cast<std::size_t>(k),
               "triangle " + std::to_string(t) + " has a coordinate that is not finite");
  }
  return mesh;
}

// ASCII: solid NAME (facet normal x y z outer loop (vertex x y z){3} endloop endfacet)* endsolid
class AsciiReader {
 public:
  AsciiReader(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  TriangleMesh read() {
    expect("solid");
    skipLine();  // the solid's name
    TriangleMesh mesh;
    for (;;) {
      const std::size_t at = skipSpace();
      const std::string word = token();
      if (word == "endsolid") break;
      if (word != "facet")
        failAt(source_, at,
               word.empty() ? "ASCII STL ends before 'endsolid'"
                            : "expected 'facet' or 'endsolid', found '" + word + "'");
      expect("normal");
      for (int k = 0; k < 3; ++k) number();
      expect("outer");
      expect("loop");
      for (int v = 0; v < 3; ++v) {
        expect("vertex");
        for (int k = 0; k < 3; ++k) mesh.vertices.push_back(static_cast<float>(number()));
      }
      expect("endloop");
      expect("endfacet");
    }
    return mesh;
  }

 private:
  std::size_t skipSpace() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_;
  }
  void skipLine() {
    while (i_ < s_.size() && s_[i_] != '\n') ++i_;
  }
  std::string token() {
    skipSpace();
    const std::size_t b = i_;
    while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    return s_.substr(b, i_ - b);
  }
  void expect(const char* word) {
    const std::size_t at = skipSpace();
    const std::string t = token();
    if (t != word)
      failAt(source_, at,
             std::string("expected '") + word + "', found " +
                 (t.empty() ? std::string("the end of the file") : "'" + t + "'"));
  }
  double number() {
    const std::size_t at = skipSpace();
    const std::string t = token();
    double x = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(x))
      failAt(source_, at,
             "expected a number, found " +
                 (t.empty() ? std::string("the end of the file") : "'" + t + "'"));
    return x;
  }

  const std::string& s_;
  const std::string& source_;
  std::size_t i_ = 0;
};

}  // namespace

TriangleMesh readStlString(const std::string& bytes, const std::string& source_name) {
  if (looksBinary(bytes)) return readBinary(bytes, source_name);
  if (bytes.compare(0, 5, "solid") != 0)
    failAt(source_name, 0,
           "not an STL file: too short for a binary STL (84 bytes) and no ASCII 'solid'");
  return AsciiReader(bytes, source_name).read();
}

TriangleMesh readStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("STL mesh '" + path + "': cannot be read");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error("STL mesh '" + path + "': reading failed");
  return readStlString(bytes, path);
}

}  // namespace modyn
