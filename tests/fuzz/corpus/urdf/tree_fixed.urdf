<?xml version="1.0"?>
<robot name="t">
  <link name="b"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="m"/>
  <link name="l1"><inertial><origin xyz="0.5 0 0" rpy="0 0.3 0"/><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="fix" type="fixed"><parent link="b"/><child link="m"/><origin xyz="0 0 1" rpy="0 0 1.57"/></joint>
  <joint name="j2" type="continuous"><parent link="m"/><child link="l2"/><axis xyz="1 0 0"/></joint>
  <joint name="j1" type="revolute"><parent link="m"/><child link="l1"/><axis xyz="0 1 1"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
</robot>
