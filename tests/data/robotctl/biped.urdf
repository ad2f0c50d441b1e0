<?xml version="1.0"?>
<!-- IK fixture (test_robotctl.c): a small NAO-like biped, 0.5 m tall. Each leg: hip yaw-pitch (axis
     at 45 deg in the y-z plane; r_hip_yaw_pitch mimics l_hip_yaw_pitch as on NAO), hip roll, hip
     pitch, knee, ankle pitch, ankle roll; soles are frames 4 cm below the ankles. The knees cannot
     straighten (lower limit 0.2 rad), so that a CoM raised too high meets a joint limit before
     the straight-leg singularity. Arms: shoulder pitch and roll; head: yaw. -->
<robot name="biped">
  <link name="pelvis">
    <inertial><origin xyz="0 0 0.02"/><mass value="2.0"/><inertia ixx="0.01" iyy="0.008" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.08 0.14 0.06"/></geometry></collision>
  </link>
  <joint name="torso_fixed" type="fixed">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.06"/>
  </joint>
  <link name="torso">
    <inertial><origin xyz="0 0 0.06"/><mass value="3.0"/><inertia ixx="0.03" iyy="0.025" izz="0.015" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.06"/><geometry><box size="0.1 0.16 0.14"/></geometry></collision>
  </link>
  <joint name="head_yaw" type="revolute">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0 0 0.16"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="20" velocity="6.0"/>
  </joint>
  <link name="head">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="l_shoulder"/>
    <origin xyz="0 0.1 0.12"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="20" velocity="6.0"/>
  </joint>
  <link name="l_shoulder">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder"/>
    <child link="l_arm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="1.3" effort="20" velocity="6.0"/>
  </joint>
  <link name="l_arm">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.001" iyy="0.001" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="r_shoulder"/>
    <origin xyz="0 -0.1 0.12"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="20" velocity="6.0"/>
  </joint>
  <link name="r_shoulder">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder"/>
    <child link="r_arm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.3" upper="0.3" effort="20" velocity="6.0"/>
  </joint>
  <link name="r_arm">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.001" iyy="0.001" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>
  <joint name="l_hip_yaw_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="l_pelvis"/>
    <origin xyz="0 0.05 -0.03"/>
    <axis xyz="0 1 -1"/>
    <limit lower="-1.1" upper="0.7" effort="20" velocity="6.0"/>
  </joint>
  <link name="l_pelvis">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_pelvis"/>
    <child link="l_hip"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.8" effort="20" velocity="6.0"/>
  </joint>
  <link name="l_hip">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="0.5" effort="20" velocity="6.0"/>
  </joint>
  <link name="l_thigh">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.4"/><inertia ixx="0.002" iyy="0.002" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <joint name="l_knee_pitch" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shin"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.2" upper="2.1" effort="20" velocity="6.0"/>
  </joint>
  <link name="l_shin">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.0015" iyy="0.0015" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.025" length="0.2"/></geometry></collision>
  </link>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shin"/>
    <child link="l_ankle"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.9" effort="20" velocity="6.0"/>
  </joint>
  <link name="l_ankle">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="20" velocity="6.0"/>
  </joint>
  <link name="l_foot">
    <inertial><origin xyz="0.01 0 -0.03"/><mass value="0.2"/><inertia ixx="0.0002" iyy="0.0004" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.01 0 -0.03"/><geometry><box size="0.14 0.07 0.02"/></geometry></collision>
  </link>
  <joint name="l_sole_fixed" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.04"/>
  </joint>
  <link name="l_sole"/>
  <joint name="r_hip_yaw_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="r_pelvis"/>
    <origin xyz="0 -0.05 -0.03"/>
    <axis xyz="0 1 1"/>
    <limit lower="-1.1" upper="0.7" effort="20" velocity="6.0"/>
    <mimic joint="l_hip_yaw_pitch" multiplier="1" offset="0"/>
  </joint>
  <link name="r_pelvis">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_pelvis"/>
    <child link="r_hip"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.4" effort="20" velocity="6.0"/>
  </joint>
  <link name="r_hip">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="0.5" effort="20" velocity="6.0"/>
  </joint>
  <link name="r_thigh">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.4"/><inertia ixx="0.002" iyy="0.002" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <joint name="r_knee_pitch" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shin"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.2" upper="2.1" effort="20" velocity="6.0"/>
  </joint>
  <link name="r_shin">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.0015" iyy="0.0015" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.025" length="0.2"/></geometry></collision>
  </link>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shin"/>
    <child link="r_ankle"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.9" effort="20" velocity="6.0"/>
  </joint>
  <link name="r_ankle">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="20" velocity="6.0"/>
  </joint>
  <link name="r_foot">
    <inertial><origin xyz="0.01 0 -0.03"/><mass value="0.2"/><inertia ixx="0.0002" iyy="0.0004" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.01 0 -0.03"/><geometry><box size="0.14 0.07 0.02"/></geometry></collision>
  </link>
  <joint name="r_sole_fixed" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.04"/>
  </joint>
  <link name="r_sole"/>
</robot>
