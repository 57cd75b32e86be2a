<?xml version="1.0"?>
<!-- abb-irb2400-10: kinematics from the published OPW parameter set; link geometry from the
     vendor's real meshes (see abb-irb2400-10/SOURCES.md): visual meshes as published,
     collision = convex pieces fitted to them by takt fit-collision (assets/robots/fit.sh). -->
<robot name="abb-irb2400-10">
  <material name="abb_orange"><color rgba="0.95 0.45 0.1 1"/></material>
  <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="silver"><color rgba="0.7 0.7 0.72 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/base_link.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/base_link-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/base_link-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/base_link-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/base_link-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/base_link-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/base_link-5.obj"/></geometry></collision>
  </link>
  <link name="link_1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_1.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_1-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_1-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_1-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_1-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_1-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_1-5.obj"/></geometry></collision>
  </link>
  <link name="link_2">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_2.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_2-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_2-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_2-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_2-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_2-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_2-5.obj"/></geometry></collision>
  </link>
  <link name="link_3">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_3.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_3-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_3-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_3-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_3-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_3-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_3-5.obj"/></geometry></collision>
  </link>
  <link name="link_4">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_4.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_4-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_4-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_4-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_4-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_4-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_4-5.obj"/></geometry></collision>
  </link>
  <link name="link_5">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_5.dae"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_5-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_5-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_5-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_5-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_5-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_5-5.obj"/></geometry></collision>
  </link>
  <link name="link_6">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/visual/link_6.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_6-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_6-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="abb-irb2400-10/collision/link_6-2.obj"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.1 0 0.615" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7453292519943295" upper="1.9198621771937625" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.705" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="1.1344640137963142" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.258 0 0.135" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.490658503988659" upper="3.490658503988659" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.497 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.085 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.981317007977318" upper="6.981317007977318" effort="0" velocity="7.853981633974483"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
