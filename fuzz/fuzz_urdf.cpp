// libFuzzer target: any bytes given to loadUrdfString either load or throw a
// modyn::Error; anything else (a crash, a sanitizer report, another exception)
// is a bug. A loaded model is also exported and re-imported.
#include <cstddef>
#include <cstdint>
#include <string>

#include "modyn/errors.hpp"
#include "modyn/io/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  for (const bool strict : {false, true}) {
    try {
      auto robot = modyn::loadUrdfString(xml, {.strict_inertia = strict, .floating_base = !strict},
                                         "fuzz.urdf");
      try {
        modyn::loadUrdfString(modyn::toUrdf(robot->model()), {}, "fuzz-export.urdf");
      } catch (const modyn::Error&) {
        // Screw joints cannot occur in a URDF import; any refusal here is still an Error.
      }
    } catch (const modyn::Error&) {
    }
  }
  return 0;
}
