// libFuzzer target of the YAML model reader: any input either loads or throws a
// modyn::Error (a ParseError naming the line); anything else (another exception,
// a crash, a sanitizer report, a hang) is a bug.
//   cmake -DCMAKE_CXX_COMPILER=clang++ -DMODYN_BUILD_FUZZ=ON ... && ninja fuzz_yaml
//   ./fuzz/fuzz_yaml -max_total_time=120 corpus/ ../models
#include <cstddef>
#include <cstdint>
#include <string>

#include "modyn/errors.hpp"
#include "modyn/io/yaml_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto robot = modyn::loadYamlString(text, modyn::YamlOptions{}, "fuzz.yaml");
    (void)robot->model().nv;
  } catch (const modyn::Error&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
