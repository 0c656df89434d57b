<?xml version="1.0"?>
<!-- Valid edge cases: joints before the links they name, a link called "world"
     that is not the root, default origin and axis, continuous, prismatic and
     floating joints, a mimic, a rotated inertial, unknown elements. -->
<robot name="edge_cases">
  <material name="grey"/>
  <joint name="z_slide" type="prismatic">
    <parent link="world"/>
    <child link="slider"/>
    <axis xyz="0 0 2"/>
    <limit lower="-0.5" upper="+0.5"/>
    <mimic joint="a_spin" multiplier="-2" offset="0.25"/>
  </joint>
  <joint name="a_spin" type="continuous">
    <parent link="world"/>
    <child link="wheel"/>
    <origin xyz="1 0 0"/>
    <limit effort="3" velocity="4"/>
  </joint>
  <joint name="mount" type="fixed">
    <parent link="root"/>
    <child link="world"/>
    <origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="free" type="floating">
    <parent link="slider"/>
    <child link="drone"/>
  </joint>
  <link name="root"/>
  <link name="world"/>
  <link name="slider"><gazebo/></link>
  <link name="wheel">
    <inertial>
      <origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>
      <mass value="2"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="2.5"/>
    </inertial>
  </link>
  <link name="drone">
    <inertial>
      <mass value="1.5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
</robot>
