// libFuzzer target of `modyn ik`'s targets file parser (tools/modyn/ik_targets.cpp):
// any bytes either parse into targets with a rigid, finite pose within the
// accepted distance and a q0 of nq finite entries, or throw cli::InputError;
// anything else (another exception, a crash, a sanitizer report, a hang) is a bug.
//   ninja -C build-fuzz fuzz_ik_targets_json
//   build-fuzz/fuzz/fuzz_ik_targets_json -max_total_time=300 corpus/
//   fuzz/corpus/fuzz_ik_targets_json
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "cli_common.hpp"
#include "fuzz_arm_model.hpp"
#include "ik_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const modyn::Model& model = modyn::fuzz::fuzzArmModel();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const modyn::cli::IkTargetEntry& t :
         modyn::cli::parseIkTargets(text, "fuzz.json", model)) {
      if (!t.pose.R.allFinite() || !t.pose.p.allFinite()) __builtin_trap();
      if ((t.pose.R.transpose() * t.pose.R - modyn::Matrix3::Identity()).cwiseAbs().maxCoeff() >
          1e-9)
        __builtin_trap();
      if (!(t.pose.p.norm() <= modyn::cli::kMaxTargetDistance)) __builtin_trap();
      if (t.has_q0 && (t.q0.size() != model.nq || !t.q0.allFinite())) __builtin_trap();
    }
  } catch (const modyn::cli::InputError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
