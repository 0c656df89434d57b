// The model the JSON fuzz targets (states, IK targets) parse against: a
// floating base (7 q entries, 6 v entries), a revolute, a prismatic and a
// continuous joint, so that the joint-order mapping meets joints of one and of
// several coordinates. Loaded once per process.
#pragma once

#include <memory>

#include "modyn/io/urdf.hpp"

namespace modyn::fuzz {

inline const Model& fuzzArmModel() {
  static const std::unique_ptr<Manipulator> robot =
      loadUrdfString(R"(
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

}  // namespace modyn::fuzz
