<?xml version="1.0"?>
<!-- Loader fixture (test_robotctl.c: merging, order, frames, FK, Jacobians). Hand-computed values
     are in the tests. Tree (file order of the joints: plate_fixed, z_yaw, slide, a_pitch,
     tip_fixed, weight_fixed, marker_fixed, mimic_yaw):

       base ─fixed─ plate ─fixed─ marker (no inertial)
        │             └─prismatic slide─ slider
        ├─revolute z_yaw─ link_a ─revolute a_pitch─ link_b ─fixed─ tip (no inertial) ─fixed─ weight
        └─revolute mimic_yaw (= -2 z_yaw + 0.1)─ link_m

     Bodies in DFS order: base, link_a, link_b, slider, link_m; joints z_yaw, a_pitch, slide,
     mimic_yaw. urdfdom alone would give base's children alphabetically (mimic_yaw, z_yaw). -->
<robot name="chain">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="2"/>
      <inertia ixx="0.02" iyy="0.03" izz="0.04" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1"/>
      <geometry><box size="0.2 0.3 0.2"/></geometry>
    </collision>
  </link>

  <joint name="plate_fixed" type="fixed">
    <parent link="base"/>
    <child link="plate"/>
    <origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="plate">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" iyy="0.004" izz="0.005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.1 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
    </visual>
    <visual>
      <!-- meshes are skipped -->
      <geometry><mesh filename="package://chain/plate.stl"/></geometry>
    </visual>
  </link>

  <joint name="z_yaw" type="revolute">
    <parent link="base"/>
    <child link="link_a"/>
    <origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
  <link name="link_a">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.0002" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.05" rpy="1.5707963267948966 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>

  <joint name="slide" type="prismatic">
    <parent link="plate"/>
    <child link="slider"/>
    <origin xyz="0 -0.1 0.02"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="50" velocity="0.5"/>
  </joint>

  <joint name="a_pitch" type="revolute">
    <parent link="link_a"/>
    <child link="link_b"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="10" velocity="5"/>
  </joint>
  <link name="link_b">
    <inertial>
      <origin xyz="0 0 0.125"/>
      <mass value="0.4"/>
      <inertia ixx="0.002" iyy="0.002" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.125"/>
      <geometry><cylinder radius="0.02" length="0.25"/></geometry>
    </collision>
  </link>

  <joint name="tip_fixed" type="fixed">
    <parent link="link_b"/>
    <child link="tip"/>
    <origin xyz="0 0 0.25"/>
  </joint>
  <link name="tip"/>

  <joint name="weight_fixed" type="fixed">
    <parent link="tip"/>
    <child link="weight"/>
  </joint>
  <link name="weight">
    <inertial>
      <origin rpy="1.5707963267948966 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" iyy="0.0002" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="marker_fixed" type="fixed">
    <parent link="plate"/>
    <child link="marker"/>
    <origin xyz="0 0.05 0"/>
  </joint>
  <link name="marker"/>

  <link name="slider">
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
    </collision>
  </link>

  <joint name="mimic_yaw" type="revolute">
    <parent link="base"/>
    <child link="link_m"/>
    <origin xyz="0 0.2 0" rpy="0.3 0 0"/>
    <axis xyz="0 1 1"/>
    <limit lower="-4" upper="4" effort="10" velocity="10"/>
    <mimic joint="z_yaw" multiplier="-2" offset="0.1"/>
  </joint>
  <link name="link_m">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" iyy="0.0002" izz="0.0002" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
