<?xml version="1.0"?>
<robot name="two_parents">
  <link name="base"/>
  <link name="left"/>
  <link name="tool"/>
  <joint name="base_left" type="fixed"><parent link="base"/><child link="left"/></joint>
  <joint name="left_tool" type="fixed"><parent link="left"/><child link="tool"/></joint>
  <joint name="base_tool" type="fixed"><parent link="base"/><child link="tool"/></joint>
</robot>
