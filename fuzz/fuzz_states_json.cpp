// libFuzzer target of `modyn compute`'s states file parser (tools/modyn/states_file.cpp):
// any bytes either parse into states of the right sizes with finite entries, or
// throw cli::InputError with a message; anything else (another exception, a
// crash, a sanitizer report, a hang) is a bug.
//   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DMODYN_BUILD_FUZZ=ON ... &&
//   ninja -C build-fuzz fuzz_states_json
//   build-fuzz/fuzz/fuzz_states_json -max_total_time=300 corpus/ fuzz/corpus/fuzz_states_json
#include <cstddef>
#include <cstdint>
#include <string>

#include "cli_common.hpp"
#include "fuzz_arm_model.hpp"
#include "states_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const modyn::Model& model = modyn::fuzz::fuzzArmModel();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const modyn::cli::StatesFile file = modyn::cli::parseStates(text, "fuzz.json", model);
    if (file.order.nq() != model.nq || file.order.nv() != model.nv) __builtin_trap();
    for (const modyn::cli::State& s : file.states) {
      if (s.q.size() != model.nq || s.v.size() != model.nv || s.a.size() != model.nv)
        __builtin_trap();
      if (!s.q.allFinite() || !s.v.allFinite() || !s.a.allFinite()) __builtin_trap();
    }
  } catch (const modyn::cli::InputError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
