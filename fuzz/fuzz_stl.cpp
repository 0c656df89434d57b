// libFuzzer target of the viewer's STL reader (ASCII and binary): any input
// either reads or throws a modyn::ParseError naming the byte offset; anything
// else (another exception, a crash, a sanitizer report, a hang) is a bug.
//   cmake -DCMAKE_CXX_COMPILER=clang++ -DMODYN_BUILD_FUZZ=ON ... && ninja fuzz_stl
//   ./fuzz/fuzz_stl -max_total_time=120 corpus/ ../fuzz/corpus/fuzz_stl
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "modyn/errors.hpp"
#include "modyn/io/viewer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const modyn::TriangleMesh mesh = modyn::readStlString(bytes, "fuzz.stl");
    // Whole triangles of finite coordinates, no more than the input can hold.
    if (mesh.vertices.size() % 9 != 0 || mesh.triangles() > size) std::abort();
    for (const float v : mesh.vertices)
      if (!std::isfinite(v)) std::abort();
  } catch (const modyn::ParseError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
