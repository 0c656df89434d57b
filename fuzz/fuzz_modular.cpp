// libFuzzer target of the modular readers and the AIM validation: the input is
// a catalogue, or a catalogue and an assembly separated by a line "--- 8< ---";
// without the separator it is also read as an assembly of a fixed catalogue.
// Any input either assembles or throws a modyn::Error; anything else (another
// exception, a crash, a sanitizer report, a hang) is a bug.
//   cmake -DCMAKE_CXX_COMPILER=clang++ -DMODYN_BUILD_FUZZ=ON ... && ninja fuzz_modular
//   ./fuzz/fuzz_modular -max_total_time=120 corpus/
#include <cstddef>
#include <cstdint>
#include <string>

#include "modyn/errors.hpp"
#include "modyn/modular/closed_form_dynamics.hpp"
#include "modyn/modular/model_builder.hpp"

namespace {

const char* kCatalogue = R"(modules:
  B: {type: base, ports: [{}, {xyz: [0.1, 0, 0]}]}
  R: {type: revolute, axis: z, input: {rpy: [3.14159, 0, 0]}, output: {xyz: [0, 0, 0.1]},
      rotor: {mass: 0.1, inertia: [1e-4, 0, 0, 1e-4, 0, 1e-4]}}
  P: {type: prismatic, axis: x, input: {}, output: {}}
  L: {type: link, mass: 1, inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01},
      ports: [{rpy: [3.14159, 0, 0]}, {xyz: [0.3, 0, 0]}, {xyz: [0, 0.2, 0]}]}
  E: {type: end_effector, ports: [{}], tool: {xyz: [0, 0, 0.1]}}
)";

// Parsed once, not again for every input (it is the same each time).
const modyn::modular::Catalogue& fixedCatalogue() {
  static const modyn::modular::Catalogue cat =
      modyn::modular::loadCatalogueString(kCatalogue, "fuzz_catalog.yaml");
  return cat;
}

void tryAssemble(const modyn::modular::Catalogue& cat, const std::string& assembly) {
  using namespace modyn::modular;
  try {
    const AssemblySpec spec = loadAssemblyString(assembly, "fuzz_assembly.yaml");
    const KinematicGraph g = buildKinematicGraph(cat, spec);
    const ComponentPlan plan = planComponents(cat, spec, g);
    auto robot = buildManipulator(plan);
    const PoeModel poe = poeFromAssembly(cat, spec, g);
    if (poe.size() <= 16)  // dense 6n x 6n matrices: keep the fuzzer's memory small
      (void)closedFormDynamics(poe, modyn::VectorX::Zero(poe.size()),
                               modyn::VectorX::Ones(poe.size()));
    (void)toYaml(plan);
  } catch (const modyn::Error&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string cut = "\n--- 8< ---\n";
  const size_t at = text.find(cut);
  if (at != std::string::npos) {
    try {
      const auto cat = modyn::modular::loadCatalogueString(text.substr(0, at), "fuzz_catalog.yaml");
      tryAssemble(cat, text.substr(at + cut.size()));
    } catch (const modyn::Error&) {
    }
  } else {
    try {
      (void)modyn::modular::loadCatalogueString(text, "fuzz_catalog.yaml");
    } catch (const modyn::Error&) {
    }
    tryAssemble(fixedCatalogue(), text);
  }
  return 0;
}
