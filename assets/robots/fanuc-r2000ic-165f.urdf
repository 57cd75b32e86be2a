<?xml version="1.0"?>
<!-- fanuc-r2000ic-165f: kinematics from the published OPW parameter set; link geometry from the
     vendor's real meshes (see fanuc-r2000ic-165f/SOURCES.md): visual meshes as published,
     collision = convex pieces fitted to them by takt fit-collision (assets/robots/fit.sh). -->
<robot name="fanuc-r2000ic-165f">
  <material name="fanuc_yellow"><color rgba="0.96 0.8 0 1"/></material>
  <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="silver"><color rgba="0.7 0.7 0.72 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/base.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/base_link-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/base_link-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/base_link-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/base_link-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/base_link-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/base_link-5.obj"/></geometry></collision>
  </link>
  <link name="link_1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j1.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J1_link-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J1_link-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J1_link-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J1_link-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J1_link-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J1_link-5.obj"/></geometry></collision>
  </link>
  <link name="link_2">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j2.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J2_link-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J2_link-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J2_link-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J2_link-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J2_link-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J2_link-5.obj"/></geometry></collision>
  </link>
  <link name="link_3">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j3.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J3_link-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J3_link-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J3_link-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J3_link-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J3_link-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J3_link-5.obj"/></geometry></collision>
  </link>
  <link name="link_4">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j4.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J4_link-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J4_link-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J4_link-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J4_link-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J4_link-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J4_link-5.obj"/></geometry></collision>
  </link>
  <link name="link_5">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j5.dae"/></geometry><material name="fanuc_yellow"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J5_link-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J5_link-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J5_link-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J5_link-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J5_link-4.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J5_link-5.obj"/></geometry></collision>
  </link>
  <link name="link_6">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/visual/j6.dae"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J6_link-0.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J6_link-1.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="fanuc-r2000ic-165f/collision/J6_link-2.obj"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.67" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2288591161895095" upper="3.2288591161895095" effort="0" velocity="2.2689280275926285"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.312 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="1.3264502315156905" effort="0" velocity="2.007128639793479"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 1.075" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.3788101090755203" upper="3.141592653589793" effort="0" velocity="2.181661564992912"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.225" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="1.28 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.181661564992912" upper="2.181661564992912" effort="0" velocity="3.141592653589793"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.215 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="4.537856055185257"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 -1.5707963267948966 0"/>
  </joint>
</robot>
