<?xml version="1.0"?>
<!-- kuka-kr6-r700-sixx: kinematics from the published OPW parameter set; link geometry is the
     takt project's own primitive approximation (boxes, cylinders, spheres). -->
<robot name="kuka-kr6-r700-sixx">
  <material name="kuka_orange"><color rgba="1 0.4 0 1"/></material>
  <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="silver"><color rgba="0.7 0.7 0.72 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.11" length="0.2"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.115" length="0.21"/></geometry></collision>
  </link>
  <link name="link_1">
    <visual><origin xyz="0 0 -0.075" rpy="0 0 0"/><geometry><box size="0.22 0.2 0.25"/></geometry><material name="kuka_orange"/></visual>
    <visual><origin xyz="-0.06 -0.12 -0.03" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="0 0 -0.075" rpy="0 0 0"/><geometry><box size="0.23 0.21 0.26"/></geometry></collision>
    <collision><origin xyz="-0.06 -0.12 -0.03" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.045" length="0.09"/></geometry></collision>
  </link>
  <link name="link_2">
    <visual><origin xyz="0.1575 -0.08 0" rpy="0 0 0"/><geometry><box size="0.33 0.06 0.1"/></geometry><material name="kuka_orange"/></visual>
    <visual><origin xyz="0 -0.08 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.06"/></geometry><material name="kuka_orange"/></visual>
    <collision><origin xyz="0.1575 -0.08 0" rpy="0 0 0"/><geometry><box size="0.34 0.07 0.11"/></geometry></collision>
    <collision><origin xyz="0 -0.08 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.065" length="0.07"/></geometry></collision>
  </link>
  <link name="link_3">
    <visual><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><box size="0.14 0.11 0.13"/></geometry><material name="kuka_orange"/></visual>
    <visual><origin xyz="-0.09 0 0.035" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.035" length="0.05"/></geometry><material name="dark_grey"/></visual>
    <collision><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><box size="0.15 0.12 0.14"/></geometry></collision>
    <collision><origin xyz="-0.09 0 0.035" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry></collision>
  </link>
  <link name="link_4">
    <visual><origin xyz="0.1725 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.035" length="0.255"/></geometry><material name="kuka_orange"/></visual>
    <collision><origin xyz="0.1725 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.265"/></geometry></collision>
  </link>
  <link name="link_5">
    <visual><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.035" length="0.08"/></geometry><material name="kuka_orange"/></visual>
    <visual><origin xyz="0.038 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.06"/></geometry><material name="kuka_orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.09"/></geometry></collision>
    <collision><origin xyz="0.038 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.07 0.07"/></geometry></collision>
  </link>
  <link name="link_6">
    <visual><origin xyz="-0.006 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.025" length="0.012"/></geometry><material name="silver"/></visual>
    <collision><origin xyz="-0.006 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.022"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.025 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.3161255787892263" upper="0.7853981633974483" effort="0" velocity="5.235987755982989"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.315 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.722713633111154" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.2288591161895095" upper="3.2288591161895095" effort="0" velocity="6.649704450098396"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.365 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="0" velocity="6.771877497737998"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="0" velocity="10.733774899765127"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
