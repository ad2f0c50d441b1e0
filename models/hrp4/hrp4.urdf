<?xml version="1.0"?>
<!--
  HRP-4 (Kawada/AIST) for the IS-MPC gait stack: our own simplified model, written from the
  published figures (models/README.md, Sources: link masses, CoMs, inertias, joint
  origins, axes and limits of the public HRP-4 parameter set; mc_rtc half-sitting posture;
  sole size from the LIPM walking controller configuration). No third-party model file was
  copied; geometry is our own set of boxes, cylinders and spheres. See models/README.md.

  Movable joints: the two legs only (left leg first), HRP-4 names, axes, origins and limits.
  Chest (CHEST_P, CHEST_Y = 0: upright chest), neck (0, 0) and arms (half-sitting: shoulder
  P -3 deg, R +-10 deg, Y 0, elbow -30 deg, wrists 0, hands 0) are real links on fixed joints: a
  loader that merges fixed joints lumps them into the waist body. Finger links (F22..F53,
  7.3 g each pair, 29 g per hand) are omitted.
  l_sole / r_sole: the centre of the sole box's bottom face, 93 mm below the ankle axes.
  SI units: m, kg, kg m^2, rad, N m, rad/s. Inertias are about the link CoM, in link axes.
-->
<robot name="hrp4">
  <material name="hrp4_silver"><color rgba="0.78 0.79 0.82 1"/></material>
  <material name="hrp4_blue"><color rgba="0.2 0.33 0.62 1"/></material>
  <material name="hrp4_dark"><color rgba="0.22 0.22 0.25 1"/></material>

  <!-- root: waist (pelvis); box from 30 mm above the hip axes up to the chest joint -->
  <link name="body">
    <inertial>
      <origin xyz="-0.02156 0.00146 0.14112" rpy="0 0 0"/>
      <mass value="6.93472"/>
      <inertia ixx="0.057761" ixy="7.33e-05" ixz="0.00149" iyy="0.028521" iyz="-0.000757" izz="0.055277"/>
    </inertial>
    <visual>
      <origin xyz="-0.02 0 0.11" rpy="0 0 0"/>
      <geometry><box size="0.18 0.24 0.16"/></geometry>
      <material name="hrp4_blue"/>
    </visual>
    <collision>
      <origin xyz="-0.02 0 0.11" rpy="0 0 0"/>
      <geometry><box size="0.18 0.24 0.16"/></geometry>
    </collision>
  </link>

  <!-- =============== left leg =============== -->
  <!-- hip yaw, roll and pitch axes intersect here -->
  <joint name="L_HIP_Y" type="revolute">
    <parent link="body"/>
    <child link="L_HIP_Y_LINK"/>
    <origin xyz="0 0.0875 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.78540" upper="0.78540" effort="41.65" velocity="5.0789"/>
  </joint>
  <link name="L_HIP_Y_LINK">
    <inertial>
      <origin xyz="-0.01668 0 0.04993" rpy="0 0 0"/>
      <mass value="1.1356"/>
      <inertia ixx="0.0015152" ixy="2.8e-07" ixz="-0.000486" iyy="0.0023128" iyz="0" izz="0.0014965"/>
    </inertial>
  </link>
  <joint name="L_HIP_R" type="revolute">
    <parent link="L_HIP_Y_LINK"/>
    <child link="L_HIP_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.43633" upper="0.43633" effort="224.91" velocity="2.8274"/>
  </joint>
  <link name="L_HIP_R_LINK">
    <inertial>
      <origin xyz="-0.00432 -0.00595 -0.00052" rpy="0 0 0"/>
      <mass value="0.58494"/>
      <inertia ixx="0.00046475" ixy="1.51e-05" ixz="-6.5e-07" iyy="0.00029804" iyz="-2.39e-06" izz="0.00061763"/>
    </inertial>
  </link>
  <joint name="L_HIP_P" type="revolute">
    <parent link="L_HIP_R_LINK"/>
    <child link="L_HIP_P_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.34390" upper="0.41888" effort="114.95" velocity="5.5187"/>
  </joint>
  <!-- thigh -->
  <link name="L_HIP_P_LINK">
    <inertial>
      <origin xyz="0.00401 -0.00542 -0.18828" rpy="0 0 0"/>
      <mass value="2.06366"/>
      <inertia ixx="0.031744" ixy="9.78e-05" ixz="0.000639" iyy="0.030686" iyz="-0.00254" izz="0.0029155"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.0095 -0.18" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.24"/></geometry>
      <material name="hrp4_silver"/>
    </visual>
    <collision>
      <origin xyz="0 -0.0095 -0.18" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.24"/></geometry>
    </collision>
  </link>
  <!-- knee 19.05 mm toward the midline -->
  <joint name="L_KNEE_P" type="revolute">
    <parent link="L_HIP_P_LINK"/>
    <child link="L_KNEE_P_LINK"/>
    <origin xyz="0 -0.01905 -0.358" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.01222" upper="2.17643" effort="242.76" velocity="2.6180"/>
  </joint>
  <!-- shank -->
  <link name="L_KNEE_P_LINK">
    <inertial>
      <origin xyz="-0.01122 0.00134 -0.15253" rpy="0 0 0"/>
      <mass value="2.08123"/>
      <inertia ixx="0.019004" ixy="4.75e-06" ixz="-0.00146" iyy="0.019441" iyz="-2.01e-05" izz="0.0018966"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.22"/></geometry>
      <material name="hrp4_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="L_ANKLE_P" type="revolute">
    <parent link="L_KNEE_P_LINK"/>
    <child link="L_ANKLE_P_LINK"/>
    <origin xyz="0 0 -0.34115" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.98960" upper="0.26704" effort="163.41" velocity="4.7124"/>
  </joint>
  <link name="L_ANKLE_P_LINK">
    <inertial>
      <origin xyz="-0.00369 0.00016 0.0013" rpy="0 0 0"/>
      <mass value="0.26785"/>
      <inertia ixx="8.094e-05" ixy="1.6e-07" ixz="-1.33e-06" iyy="0.00015522" iyz="7e-08" izz="0.00017313"/>
    </inertial>
  </link>
  <joint name="L_ANKLE_R" type="revolute">
    <parent link="L_ANKLE_P_LINK"/>
    <child link="L_ANKLE_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.59341" upper="0.59341" effort="42.07" velocity="5.0265"/>
  </joint>
  <link name="L_ANKLE_R_LINK">
    <inertial>
      <origin xyz="-0.00341 0 -0.04592" rpy="0 0 0"/>
      <mass value="0.72288"/>
      <inertia ixx="0.00092215" ixy="0" ixz="0.00012" iyy="0.0010229" iyz="0" izz="0.00089314"/>
    </inertial>
  </link>
  <!-- foot plate -->
  <joint name="L_FOOT" type="fixed">
    <parent link="L_ANKLE_R_LINK"/>
    <child link="l_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- foot; sole box 0.224 x 0.130 x 0.020, bottom face 93 mm below the ankle axes, centred under them (the real sole's lateral offset is not published) -->
  <link name="l_ankle">
    <inertial>
      <origin xyz="0.0113 0.0114 -0.07868" rpy="0 0 0"/>
      <mass value="0.57832"/>
      <inertia ixx="0.0012153" ixy="-8.51e-06" ixz="2.79e-05" iyy="0.002547" iyz="2.1e-06" izz="0.0036267"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.083" rpy="0 0 0"/>
      <geometry><box size="0.224 0.13 0.02"/></geometry>
      <material name="hrp4_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.083" rpy="0 0 0"/>
      <geometry><box size="0.224 0.13 0.02"/></geometry>
    </collision>
  </link>
  <!-- sole frame: centre of the sole box's bottom face, x forward, z up -->
  <joint name="L_SOLE" type="fixed">
    <parent link="l_ankle"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.093" rpy="0 0 0"/>
  </joint>
  <link name="l_sole"/>

  <!-- =============== right leg =============== -->
  <!-- hip yaw, roll and pitch axes intersect here -->
  <joint name="R_HIP_Y" type="revolute">
    <parent link="body"/>
    <child link="R_HIP_Y_LINK"/>
    <origin xyz="0 -0.0875 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.78540" upper="0.78540" effort="41.65" velocity="5.0789"/>
  </joint>
  <link name="R_HIP_Y_LINK">
    <inertial>
      <origin xyz="-0.01668 0 0.04993" rpy="0 0 0"/>
      <mass value="1.1356"/>
      <inertia ixx="0.0015152" ixy="-2.8e-07" ixz="-0.000486" iyy="0.0023128" iyz="0" izz="0.0014965"/>
    </inertial>
  </link>
  <joint name="R_HIP_R" type="revolute">
    <parent link="R_HIP_Y_LINK"/>
    <child link="R_HIP_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.43633" upper="0.43633" effort="224.91" velocity="2.8274"/>
  </joint>
  <link name="R_HIP_R_LINK">
    <inertial>
      <origin xyz="-0.00432 0.00595 -0.00052" rpy="0 0 0"/>
      <mass value="0.58494"/>
      <inertia ixx="0.00046475" ixy="-1.51e-05" ixz="-6.5e-07" iyy="0.00029804" iyz="2.39e-06" izz="0.00061763"/>
    </inertial>
  </link>
  <joint name="R_HIP_P" type="revolute">
    <parent link="R_HIP_R_LINK"/>
    <child link="R_HIP_P_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.34390" upper="0.41888" effort="114.95" velocity="5.5187"/>
  </joint>
  <!-- thigh -->
  <link name="R_HIP_P_LINK">
    <inertial>
      <origin xyz="0.00401 0.0153 -0.18852" rpy="0 0 0"/>
      <mass value="2.0648"/>
      <inertia ixx="0.031604" ixy="-3.38e-06" ixz="0.00064" iyy="0.030702" iyz="0.00134" izz="0.0027565"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0095 -0.18" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.24"/></geometry>
      <material name="hrp4_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0.0095 -0.18" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.24"/></geometry>
    </collision>
  </link>
  <!-- knee 19.05 mm toward the midline -->
  <joint name="R_KNEE_P" type="revolute">
    <parent link="R_HIP_P_LINK"/>
    <child link="R_KNEE_P_LINK"/>
    <origin xyz="0 0.01905 -0.358" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.01222" upper="2.17643" effort="242.76" velocity="2.6180"/>
  </joint>
  <!-- shank -->
  <link name="R_KNEE_P_LINK">
    <inertial>
      <origin xyz="-0.01122 -0.00134 -0.15253" rpy="0 0 0"/>
      <mass value="2.08123"/>
      <inertia ixx="0.019004" ixy="-4.75e-06" ixz="-0.00146" iyy="0.019441" iyz="2.01e-05" izz="0.0018966"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.22"/></geometry>
      <material name="hrp4_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="R_ANKLE_P" type="revolute">
    <parent link="R_KNEE_P_LINK"/>
    <child link="R_ANKLE_P_LINK"/>
    <origin xyz="0 0 -0.34115" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.98960" upper="0.26704" effort="163.41" velocity="4.7124"/>
  </joint>
  <link name="R_ANKLE_P_LINK">
    <inertial>
      <origin xyz="-0.00369 -0.00016 0.0013" rpy="0 0 0"/>
      <mass value="0.26785"/>
      <inertia ixx="8.094e-05" ixy="-1.6e-07" ixz="-1.33e-06" iyy="0.00015522" iyz="-7e-08" izz="0.00017313"/>
    </inertial>
  </link>
  <joint name="R_ANKLE_R" type="revolute">
    <parent link="R_ANKLE_P_LINK"/>
    <child link="R_ANKLE_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.59341" upper="0.59341" effort="42.07" velocity="5.0265"/>
  </joint>
  <link name="R_ANKLE_R_LINK">
    <inertial>
      <origin xyz="-0.00341 0 -0.04592" rpy="0 0 0"/>
      <mass value="0.72288"/>
      <inertia ixx="0.00092215" ixy="0" ixz="0.00012" iyy="0.0010229" iyz="0" izz="0.00089314"/>
    </inertial>
  </link>
  <!-- foot plate -->
  <joint name="R_FOOT" type="fixed">
    <parent link="R_ANKLE_R_LINK"/>
    <child link="r_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- foot; sole box 0.224 x 0.130 x 0.020, bottom face 93 mm below the ankle axes, centred under them (the real sole's lateral offset is not published) -->
  <link name="r_ankle">
    <inertial>
      <origin xyz="0.0113 -0.0114 -0.07868" rpy="0 0 0"/>
      <mass value="0.57832"/>
      <inertia ixx="0.0012153" ixy="8.51e-06" ixz="2.79e-05" iyy="0.002547" iyz="-2.1e-06" izz="0.0036267"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.083" rpy="0 0 0"/>
      <geometry><box size="0.224 0.13 0.02"/></geometry>
      <material name="hrp4_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.083" rpy="0 0 0"/>
      <geometry><box size="0.224 0.13 0.02"/></geometry>
    </collision>
  </link>
  <!-- sole frame: centre of the sole box's bottom face, x forward, z up -->
  <joint name="R_SOLE" type="fixed">
    <parent link="r_ankle"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.093" rpy="0 0 0"/>
  </joint>
  <link name="r_sole"/>

  <!-- =============== chest (fixed upright), torso, head =============== -->
  <!-- fixed at 0 (upright chest); real joint: revolute y, -0.20944..0.52360 rad, 114.95 N m, 5.5187 rad/s -->
  <joint name="CHEST_P" type="fixed">
    <parent link="body"/>
    <child link="CHEST_P_LINK"/>
    <origin xyz="0.01 0 0.197" rpy="0 0 0"/>
  </joint>
  <link name="CHEST_P_LINK">
    <inertial>
      <origin xyz="-0.00442 0.00281 0.03665" rpy="0 0 0"/>
      <mass value="1.24072"/>
      <inertia ixx="0.0025023" ixy="-1.57e-05" ixz="-1.99e-05" iyy="0.0026609" iyz="0.000132" izz="0.0015461"/>
    </inertial>
  </link>
  <!-- fixed at 0; real joint: revolute z, -0.61087..0.61087 rad, 107.1 N m, 5.9271 rad/s -->
  <joint name="CHEST_Y" type="fixed">
    <parent link="CHEST_P_LINK"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- trunk -->
  <link name="torso">
    <inertial>
      <origin xyz="-0.02869 -0.00246 0.20401" rpy="0 0 0"/>
      <mass value="6.67348"/>
      <inertia ixx="0.066563" ixy="-9.68e-05" ixz="0.00599" iyy="0.05509" iyz="-0.000176" izz="0.042627"/>
    </inertial>
    <visual>
      <origin xyz="-0.04 0 0.2" rpy="0 0 0"/>
      <geometry><box size="0.2 0.24 0.36"/></geometry>
      <material name="hrp4_silver"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 0.2" rpy="0 0 0"/>
      <geometry><box size="0.2 0.24 0.36"/></geometry>
    </collision>
  </link>
  <!-- fixed at 0; real joint: revolute z, -1.22173..1.22173 rad, 12.4 N m, 4.1155 rad/s -->
  <joint name="NECK_Y" type="fixed">
    <parent link="torso"/>
    <child link="NECK_Y_LINK"/>
    <origin xyz="-0.04 0 0.434" rpy="0 0 0"/>
  </joint>
  <link name="NECK_Y_LINK">
    <inertial>
      <origin xyz="-0.01142 0.00157 -0.02135" rpy="0 0 0"/>
      <mass value="0.41215"/>
      <inertia ixx="0.00061014" ixy="4.35e-06" ixz="7.33e-05" iyy="0.00068918" iyz="-1.38e-05" izz="0.00040587"/>
    </inertial>
  </link>
  <!-- fixed at 0; real joint: revolute y, -0.52360..0.43633 rad, 12.4 N m, 4.1155 rad/s -->
  <joint name="NECK_P" type="fixed">
    <parent link="NECK_Y_LINK"/>
    <child link="NECK_P_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- head -->
  <link name="NECK_P_LINK">
    <inertial>
      <origin xyz="0.00533 -0.00053 0.01769" rpy="0 0 0"/>
      <mass value="0.22298"/>
      <inertia ixx="0.00069884" ixy="-7e-07" ixz="3.33e-05" iyy="0.00093286" iyz="-1.51e-06" izz="0.0010034"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="hrp4_silver"/>
    </visual>
    <collision>
      <origin xyz="0.01 0 0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <!-- =============== left arm, half-sitting (fixed) =============== -->
  <!-- fixed at -3 deg; real joint: revolute y, -2.56563..1.04720 rad, 214.2 N m, 2.9636 rad/s -->
  <joint name="L_SHOULDER_P" type="fixed">
    <parent link="torso"/>
    <child link="L_SHOULDER_P_LINK"/>
    <origin xyz="-0.04 0.17 0.285" rpy="0 -0.05235987756 0"/>
  </joint>
  <link name="L_SHOULDER_P_LINK">
    <inertial>
      <origin xyz="0.00142 -0.04258 0.00032" rpy="0 0 0"/>
      <mass value="0.42049"/>
      <inertia ixx="0.00044203" ixy="4.93e-06" ixz="-6.1e-07" iyy="0.00014181" iyz="3.34e-06" izz="0.00044502"/>
    </inertial>
  </link>
  <!-- fixed at +10 deg (arm 10 deg outward); real joint: revolute x, -0.17453..1.55334 rad, 60.6 N m, 2.0525 rad/s -->
  <joint name="L_SHOULDER_R" type="fixed">
    <parent link="L_SHOULDER_P_LINK"/>
    <child link="L_SHOULDER_R_LINK"/>
    <origin xyz="0 0 0" rpy="0.1745329252 0 0"/>
  </joint>
  <link name="L_SHOULDER_R_LINK">
    <inertial>
      <origin xyz="0.0002 0.00273 -0.04191" rpy="0 0 0"/>
      <mass value="0.52071"/>
      <inertia ixx="0.00062647" ixy="7.3e-06" ixz="-6.48e-05" iyy="0.00071812" iyz="-1.82e-05" izz="0.00029856"/>
    </inertial>
  </link>
  <!-- fixed at 0; real joint: revolute z, -1.60570..1.60570 rad, 63.82 N m, 2.9426 rad/s -->
  <joint name="L_SHOULDER_Y" type="fixed">
    <parent link="L_SHOULDER_R_LINK"/>
    <child link="L_SHOULDER_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- upper arm -->
  <link name="L_SHOULDER_Y_LINK">
    <inertial>
      <origin xyz="-0.00274 0.00036 -0.17427" rpy="0 0 0"/>
      <mass value="1.0874"/>
      <inertia ixx="0.0055369" ixy="-1.18e-05" ixz="-4.3e-05" iyy="0.0055622" iyz="9.38e-05" izz="0.00071841"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.22"/></geometry>
      <material name="hrp4_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.22"/></geometry>
    </collision>
  </link>
  <!-- fixed at -30 deg; real joint: revolute y, -2.14675..0.03491 rad, 46.99 N m, 2.6494 rad/s -->
  <joint name="L_ELBOW_P" type="fixed">
    <parent link="L_SHOULDER_Y_LINK"/>
    <child link="L_ELBOW_P_LINK"/>
    <origin xyz="0 0 -0.283" rpy="0 -0.5235987756 0"/>
  </joint>
  <!-- forearm; its cylinder also covers the wrist and the hand (wrists fixed at 0) -->
  <link name="L_ELBOW_P_LINK">
    <inertial>
      <origin xyz="-0.01222 -0.00049 -0.07272" rpy="0 0 0"/>
      <mass value="0.6594"/>
      <inertia ixx="0.0012196" ixy="-3.9e-06" ixz="4.22e-05" iyy="0.0013556" iyz="1.5e-05" izz="0.00047041"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.34"/></geometry>
      <material name="hrp4_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.34"/></geometry>
    </collision>
  </link>
  <!-- fixed at 0; real joint: revolute z, -1.60570..1.60570 rad, 12.4 N m, 4.1155 rad/s -->
  <joint name="L_WRIST_Y" type="fixed">
    <parent link="L_ELBOW_P_LINK"/>
    <child link="L_WRIST_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="L_WRIST_Y_LINK">
    <inertial>
      <origin xyz="-0.00749 -9e-05 -0.17044" rpy="0 0 0"/>
      <mass value="0.38384"/>
      <inertia ixx="0.00027044" ixy="9.74e-06" ixz="1.07e-05" iyy="0.00027334" iyz="-1.75e-05" izz="0.00022347"/>
    </inertial>
  </link>
  <!-- fixed at 0; real joint: revolute y, -0.71558..0.71558 rad, 12.4 N m, 4.1155 rad/s -->
  <joint name="L_WRIST_P" type="fixed">
    <parent link="L_WRIST_Y_LINK"/>
    <child link="L_WRIST_P_LINK"/>
    <origin xyz="0 0 -0.234" rpy="0 0 0"/>
  </joint>
  <link name="L_WRIST_P_LINK">
    <inertial>
      <origin xyz="0.00255 -0.00162 0.01075" rpy="0 0 0"/>
      <mass value="0.25426"/>
      <inertia ixx="8.763e-05" ixy="-1.53e-06" ixz="-3.48e-06" iyy="9.159e-05" iyz="-4.48e-06" izz="5.571e-05"/>
    </inertial>
  </link>
  <!-- fixed at 0; real joint: revolute x, -1.60570..1.60570 rad, 12.4 N m, 4.1155 rad/s -->
  <joint name="L_WRIST_R" type="fixed">
    <parent link="L_WRIST_P_LINK"/>
    <child link="l_wrist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- hand palm -->
  <link name="l_wrist">
    <inertial>
      <origin xyz="-0.00357 0.00756 -0.07562" rpy="0 0 0"/>
      <mass value="0.38811"/>
      <inertia ixx="0.00041744" ixy="2.58e-06" ixz="-3.08e-05" iyy="0.00053272" iyz="4.18e-05" izz="0.00022506"/>
    </inertial>
  </link>
  <!-- thumb, fixed at 0; real joint: revolute z, -1.57080..0 rad, 1.06 N m, 16.9541 rad/s -->
  <joint name="L_HAND_J0" type="fixed">
    <parent link="l_wrist"/>
    <child link="L_HAND_J0_LINK"/>
    <origin xyz="0.03419 0 -0.039" rpy="0 0 0"/>
  </joint>
  <link name="L_HAND_J0_LINK">
    <inertial>
      <origin xyz="0.03905 -0.01034 -0.02583" rpy="0 0 0"/>
      <mass value="0.02982"/>
      <inertia ixx="1.307e-05" ixy="6.2e-06" ixz="1.25e-05" iyy="2.885e-05" iyz="-4.36e-06" izz="2.119e-05"/>
    </inertial>
  </link>
  <!-- fingers, fixed at 0 (finger links F22..F53 omitted); real joint: revolute x, -1.57080..0.17453 rad, 1.59 N m, 11.2993 rad/s -->
  <joint name="L_HAND_J1" type="fixed">
    <parent link="l_wrist"/>
    <child link="L_HAND_J1_LINK"/>
    <origin xyz="0 0 -0.111" rpy="0 0 0"/>
  </joint>
  <link name="L_HAND_J1_LINK">
    <inertial>
      <origin xyz="-0.00521 9e-05 -0.01902" rpy="0 0 0"/>
      <mass value="0.07696"/>
      <inertia ixx="2.17e-05" ixy="3e-08" ixz="-2.2e-07" iyy="5.741e-05" iyz="-1e-07" izz="3.728e-05"/>
    </inertial>
  </link>

  <!-- =============== right arm, half-sitting (fixed) =============== -->
  <!-- fixed at -3 deg; real joint: revolute y, -2.56563..1.04720 rad, 214.2 N m, 2.9636 rad/s -->
  <joint name="R_SHOULDER_P" type="fixed">
    <parent link="torso"/>
    <child link="R_SHOULDER_P_LINK"/>
    <origin xyz="-0.04 -0.17 0.285" rpy="0 -0.05235987756 0"/>
  </joint>
  <link name="R_SHOULDER_P_LINK">
    <inertial>
      <origin xyz="0.00142 0.04258 0.00032" rpy="0 0 0"/>
      <mass value="0.42049"/>
      <inertia ixx="0.00044203" ixy="-4.93e-06" ixz="-6.1e-07" iyy="0.00014181" iyz="-3.34e-06" izz="0.00044502"/>
    </inertial>
  </link>
  <!-- fixed at -10 deg (arm 10 deg outward); real joint: revolute x, -1.55334..0.17453 rad, 60.6 N m, 2.0525 rad/s -->
  <joint name="R_SHOULDER_R" type="fixed">
    <parent link="R_SHOULDER_P_LINK"/>
    <child link="R_SHOULDER_R_LINK"/>
    <origin xyz="0 0 0" rpy="-0.1745329252 0 0"/>
  </joint>
  <link name="R_SHOULDER_R_LINK">
    <inertial>
      <origin xyz="0.0002 -0.00273 -0.04191" rpy="0 0 0"/>
      <mass value="0.52071"/>
      <inertia ixx="0.00062647" ixy="-7.3e-06" ixz="-6.48e-05" iyy="0.00071812" iyz="1.82e-05" izz="0.00029856"/>
    </inertial>
  </link>
  <!-- fixed at 0; real joint: revolute z, -1.60570..1.60570 rad, 63.82 N m, 2.9426 rad/s -->
  <joint name="R_SHOULDER_Y" type="fixed">
    <parent link="R_SHOULDER_R_LINK"/>
    <child link="R_SHOULDER_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- upper arm -->
  <link name="R_SHOULDER_Y_LINK">
    <inertial>
      <origin xyz="-0.00274 -0.00036 -0.17427" rpy="0 0 0"/>
      <mass value="1.0874"/>
      <inertia ixx="0.0055369" ixy="1.18e-05" ixz="-4.3e-05" iyy="0.0055622" iyz="-9.38e-05" izz="0.00071841"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.22"/></geometry>
      <material name="hrp4_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.22"/></geometry>
    </collision>
  </link>
  <!-- fixed at -30 deg; real joint: revolute y, -2.14675..0.03491 rad, 46.99 N m, 2.6494 rad/s -->
  <joint name="R_ELBOW_P" type="fixed">
    <parent link="R_SHOULDER_Y_LINK"/>
    <child link="R_ELBOW_P_LINK"/>
    <origin xyz="0 0 -0.283" rpy="0 -0.5235987756 0"/>
  </joint>
  <!-- forearm; its cylinder also covers the wrist and the hand (wrists fixed at 0) -->
  <link name="R_ELBOW_P_LINK">
    <inertial>
      <origin xyz="-0.01222 0.00049 -0.07272" rpy="0 0 0"/>
      <mass value="0.6594"/>
      <inertia ixx="0.0012196" ixy="3.9e-06" ixz="4.22e-05" iyy="0.0013556" iyz="-1.5e-05" izz="0.00047041"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.34"/></geometry>
      <material name="hrp4_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.34"/></geometry>
    </collision>
  </link>
  <!-- fixed at 0; real joint: revolute z, -1.60570..1.60570 rad, 12.4 N m, 4.1155 rad/s -->
  <joint name="R_WRIST_Y" type="fixed">
    <parent link="R_ELBOW_P_LINK"/>
    <child link="R_WRIST_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="R_WRIST_Y_LINK">
    <inertial>
      <origin xyz="-0.00749 9e-05 -0.17044" rpy="0 0 0"/>
      <mass value="0.38384"/>
      <inertia ixx="0.00027044" ixy="-9.74e-06" ixz="1.07e-05" iyy="0.00027334" iyz="1.75e-05" izz="0.00022347"/>
    </inertial>
  </link>
  <!-- fixed at 0; real joint: revolute y, -0.71558..0.71558 rad, 12.4 N m, 4.1155 rad/s -->
  <joint name="R_WRIST_P" type="fixed">
    <parent link="R_WRIST_Y_LINK"/>
    <child link="R_WRIST_P_LINK"/>
    <origin xyz="0 0 -0.234" rpy="0 0 0"/>
  </joint>
  <link name="R_WRIST_P_LINK">
    <inertial>
      <origin xyz="0.00255 0.00162 0.01075" rpy="0 0 0"/>
      <mass value="0.25426"/>
      <inertia ixx="8.763e-05" ixy="1.53e-06" ixz="-3.48e-06" iyy="9.159e-05" iyz="4.48e-06" izz="5.571e-05"/>
    </inertial>
  </link>
  <!-- fixed at 0; real joint: revolute x, -1.60570..1.60570 rad, 12.4 N m, 4.1155 rad/s -->
  <joint name="R_WRIST_R" type="fixed">
    <parent link="R_WRIST_P_LINK"/>
    <child link="r_wrist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- hand palm -->
  <link name="r_wrist">
    <inertial>
      <origin xyz="-0.00357 -0.00756 -0.07562" rpy="0 0 0"/>
      <mass value="0.38811"/>
      <inertia ixx="0.00041744" ixy="-2.58e-06" ixz="-3.08e-05" iyy="0.00053272" iyz="-4.18e-05" izz="0.00022506"/>
    </inertial>
  </link>
  <!-- thumb, fixed at 0; real joint: revolute z, 0..1.57080 rad, 1.06 N m, 16.9541 rad/s -->
  <joint name="R_HAND_J0" type="fixed">
    <parent link="r_wrist"/>
    <child link="R_HAND_J0_LINK"/>
    <origin xyz="0.03419 0 -0.039" rpy="0 0 0"/>
  </joint>
  <link name="R_HAND_J0_LINK">
    <inertial>
      <origin xyz="0.03905 0.01034 -0.02583" rpy="0 0 0"/>
      <mass value="0.02982"/>
      <inertia ixx="1.307e-05" ixy="-6.2e-06" ixz="1.25e-05" iyy="2.885e-05" iyz="4.36e-06" izz="2.119e-05"/>
    </inertial>
  </link>
  <!-- fingers, fixed at 0 (finger links F22..F53 omitted); real joint: revolute x, -0.17453..1.57080 rad, 1.59 N m, 11.2993 rad/s -->
  <joint name="R_HAND_J1" type="fixed">
    <parent link="r_wrist"/>
    <child link="R_HAND_J1_LINK"/>
    <origin xyz="0 0 -0.111" rpy="0 0 0"/>
  </joint>
  <link name="R_HAND_J1_LINK">
    <inertial>
      <origin xyz="-0.00521 -9e-05 -0.01902" rpy="0 0 0"/>
      <mass value="0.07696"/>
      <inertia ixx="2.17e-05" ixy="-3e-08" ixz="-2.2e-07" iyy="5.741e-05" iyz="1e-07" izz="3.728e-05"/>
    </inertial>
  </link>
</robot>
