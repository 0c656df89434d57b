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
#include <memory>
#include <string>

#include "cli_common.hpp"
#include "ik_targets.hpp"
#include "modyn/io/urdf.hpp"

// The model parsed against: a floating base (7 q entries, 6 v entries), a
// revolute, a prismatic and a continuous joint, so that the joint-order
// mapping meets joints of one and of several coordinates.
namespace {
const modyn::Model& fuzzModel() {
  static const std::unique_ptr<modyn::Manipulator> robot =
      modyn::loadUrdfString(R"(
<robot name="fuzz_arm">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"><inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0.2 0 0"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="10" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="b"/><child link="tip"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/></joint>
</robot>)",
                            {.floating_base = true}, "fuzz_arm.urdf");
  return robot->model();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const modyn::Model& model = fuzzModel();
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
