<?xml version="1.0"?>
<!-- a is the root; b -> c -> d -> b is a cycle that the root does not reach. -->
<robot name="cycle">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="d"/>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="cd" type="continuous"><parent link="c"/><child link="d"/></joint>
  <joint name="db" type="fixed"><parent link="d"/><child link="b"/></joint>
</robot>
