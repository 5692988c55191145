<?xml version="1.0"?>
<!-- A one-joint arm on a pedestal in a world with a camera, for the tests of named frames
     above the base link (spec/CONVENTIONS.md section 6.7): base_link hangs from pedestal and
     world through fixed joints, and camera hangs from world. -->
<robot name="mounted">
  <link name="world"/><link name="pedestal"/><link name="camera"/><link name="base_link"/>
  <link name="link1"/><link name="flange"/>
  <joint name="world_pedestal" type="fixed"><parent link="world"/><child link="pedestal"/>
    <origin xyz="0.5 -0.2 0.1" rpy="0.1 0.2 0.3"/></joint>
  <joint name="pedestal_base" type="fixed"><parent link="pedestal"/><child link="base_link"/>
    <origin xyz="0 0 0.8" rpy="0 0 1.2"/></joint>
  <joint name="world_camera" type="fixed"><parent link="world"/><child link="camera"/>
    <origin xyz="1.5 0 2" rpy="3.0 0.4 0"/></joint>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="link1_flange" type="fixed"><parent link="link1"/><child link="flange"/>
    <origin xyz="0 0 0.4"/></joint>
</robot>
