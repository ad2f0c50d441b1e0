<?xml version="1.0"?>
<!--
  NAO H25 (V4/V5 kinematics, V5 masses) for the IS-MPC gait stack: our own simplified model,
  written from published figures (models/README.md, Sources: Aldebaran's
  H25 link/joint/mass documentation, the V5 parameter set published by ros-naoqi, B-Human's
  robot dimensions). No third-party model file was copied; geometry is our own set of boxes,
  cylinders and spheres. See models/README.md.

  Movable joints: the two legs only (left leg first), NAO names, axes, origins and limits.
  Head and arms are real links attached with fixed joints at the walking posture (head 0,
  ShoulderPitch 90 deg, ShoulderRoll +-8 deg, ElbowYaw 0, ElbowRoll -+2 deg = the limit closest
  to 0, WristYaw 0): a loader that merges fixed joints lumps them into the torso body.
  l_sole / r_sole: the centre of the sole box's bottom face (x forward, z up).
  SI units: m, kg, kg m^2, rad, N m, rad/s. Inertias are about the link CoM, in link axes.
-->
<robot name="nao">
  <material name="nao_white"><color rgba="0.92 0.92 0.9 1"/></material>
  <material name="nao_grey"><color rgba="0.45 0.47 0.52 1"/></material>
  <material name="nao_orange"><color rgba="0.95 0.55 0.12 1"/></material>
  <material name="nao_sole"><color rgba="0.2 0.2 0.22 1"/></material>

  <!-- root: trunk (battery, board); box from 40 mm above the hip line to the neck -->
  <link name="torso">
    <inertial>
      <origin xyz="-0.00413 0 0.04342" rpy="0 0 0"/>
      <mass value="1.04956"/>
      <inertia ixx="0.0030836" ixy="1.43e-05" ixz="-3.3e-05" iyy="0.0028835" iyz="-2.71e-05" izz="0.0015924"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.085 0.11 0.16"/></geometry>
      <material name="nao_white"/>
    </visual>
    <collision>
      <origin xyz="-0.01 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.085 0.11 0.16"/></geometry>
    </collision>
  </link>

  <!-- =============== left leg =============== -->
  <!-- axis tilted 45 deg (yaw and pitch of the thigh) -->
  <joint name="LHipYawPitch" type="revolute">
    <parent link="torso"/>
    <child link="LPelvis"/>
    <origin xyz="0 0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0 0.7071 -0.7071"/>
    <limit lower="-1.14529" upper="0.74072" effort="3.348" velocity="4.1617"/>
  </joint>
  <link name="LPelvis">
    <inertial>
      <origin xyz="-0.00781 -0.01114 0.02661" rpy="0 0 0"/>
      <mass value="0.06981"/>
      <inertia ixx="2.3407e-05" ixy="1.08e-06" ixz="-1.76e-06" iyy="4.7636e-05" iyz="2.76e-06" izz="4.9702e-05"/>
    </inertial>
  </link>
  <joint name="LHipRoll" type="revolute">
    <parent link="LPelvis"/>
    <child link="LHip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.37944" upper="0.79046" effort="3.348" velocity="4.1617"/>
  </joint>
  <link name="LHip">
    <inertial>
      <origin xyz="-0.01549 0.00029 -0.00515" rpy="0 0 0"/>
      <mass value="0.14053"/>
      <inertia ixx="2.3844e-05" ixy="-6.54e-07" ixz="7.13e-06" iyy="6.0825e-05" iyz="-2.14e-07" izz="5.4369e-05"/>
    </inertial>
  </link>
  <joint name="LHipPitch" type="revolute">
    <parent link="LHip"/>
    <child link="LThigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" effort="3.023" velocity="6.4024"/>
  </joint>
  <link name="LThigh">
    <inertial>
      <origin xyz="0.00138 0.00221 -0.05373" rpy="0 0 0"/>
      <mass value="0.38968"/>
      <inertia ixx="0.00050984" ixy="2.11e-06" ixz="5.64e-05" iyy="0.00046536" iyz="-7.91e-06" izz="0.0003011"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
      <material name="nao_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="LKneePitch" type="revolute">
    <parent link="LThigh"/>
    <child link="LTibia"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.09233" upper="2.11255" effort="3.023" velocity="6.4024"/>
  </joint>
  <link name="LTibia">
    <inertial>
      <origin xyz="0.00453 0.00225 -0.04936" rpy="0 0 0"/>
      <mass value="0.30142"/>
      <inertia ixx="0.00044617" ixy="3.71e-06" ixz="-3.09e-05" iyy="0.00038808" iyz="6.02e-06" izz="0.00018552"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.07"/></geometry>
      <material name="nao_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="LAnklePitch" type="revolute">
    <parent link="LTibia"/>
    <child link="LAnklePitch"/>
    <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.18944" upper="0.92258" effort="3.023" velocity="6.4024"/>
  </joint>
  <link name="LAnklePitch">
    <inertial>
      <origin xyz="0.00045 0.00029 0.00685" rpy="0 0 0"/>
      <mass value="0.13416"/>
      <inertia ixx="3.2203e-05" ixy="-8.83e-09" ixz="4.28e-06" iyy="6.7943e-05" iyz="2.85e-07" izz="5.4827e-05"/>
    </inertial>
  </link>
  <joint name="LAnkleRoll" type="revolute">
    <parent link="LAnklePitch"/>
    <child link="l_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.39776" upper="0.76899" effort="3.348" velocity="4.1617"/>
  </joint>
  <!-- foot; sole box 0.160 x 0.088 x 0.010, bottom face 45.19 mm below the ankle axes, centre 30 mm forward and 5.6 mm outward of the ankle -->
  <link name="l_ankle">
    <inertial>
      <origin xyz="0.02542 0.0033 -0.03239" rpy="0 0 0"/>
      <mass value="0.17184"/>
      <inertia ixx="8.7291e-05" ixy="8.72e-06" ixz="-2.11e-06" iyy="0.00035302" iyz="3.73e-07" izz="0.00041285"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0.0056 -0.04019" rpy="0 0 0"/>
      <geometry><box size="0.16 0.088 0.01"/></geometry>
      <material name="nao_sole"/>
    </visual>
    <collision>
      <origin xyz="0.03 0.0056 -0.04019" rpy="0 0 0"/>
      <geometry><box size="0.16 0.088 0.01"/></geometry>
    </collision>
  </link>
  <!-- sole frame: centre of the sole box's bottom face, x forward, z up -->
  <joint name="LSoleFixed" type="fixed">
    <parent link="l_ankle"/>
    <child link="l_sole"/>
    <origin xyz="0.03 0.0056 -0.04519" rpy="0 0 0"/>
  </joint>
  <link name="l_sole"/>

  <!-- =============== right leg =============== -->
  <!-- one motor drives both HipYawPitch joints: RHipYawPitch mimics LHipYawPitch -->
  <joint name="RHipYawPitch" type="revolute">
    <parent link="torso"/>
    <child link="RPelvis"/>
    <origin xyz="0 -0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0 0.7071 0.7071"/>
    <limit lower="-1.14529" upper="0.74072" effort="3.348" velocity="4.1617"/>
    <mimic joint="LHipYawPitch" multiplier="1" offset="0"/>
  </joint>
  <link name="RPelvis">
    <inertial>
      <origin xyz="-0.00781 0.01114 0.02661" rpy="0 0 0"/>
      <mass value="0.06981"/>
      <inertia ixx="3.1877e-05" ixy="-1.07e-06" ixz="-1.77e-06" iyy="5.1836e-05" iyz="-7.01e-06" izz="5.3966e-05"/>
    </inertial>
  </link>
  <joint name="RHipRoll" type="revolute">
    <parent link="RPelvis"/>
    <child link="RHip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.79046" upper="0.37944" effort="3.348" velocity="4.1617"/>
  </joint>
  <link name="RHip">
    <inertial>
      <origin xyz="-0.01549 -0.00029 -0.00515" rpy="0 0 0"/>
      <mass value="0.14053"/>
      <inertia ixx="2.3848e-05" ixy="6.12e-07" ixz="7.1e-06" iyy="6.0824e-05" iyz="2.12e-07" izz="5.4373e-05"/>
    </inertial>
  </link>
  <joint name="RHipPitch" type="revolute">
    <parent link="RHip"/>
    <child link="RThigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" effort="3.0226" velocity="6.4024"/>
  </joint>
  <link name="RThigh">
    <inertial>
      <origin xyz="0.00138 -0.00221 -0.05373" rpy="0 0 0"/>
      <mass value="0.38968"/>
      <inertia ixx="0.00051061" ixy="-2.03e-06" ixz="5.7e-05" iyy="0.0004665" iyz="7.1e-06" izz="0.00030133"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
      <material name="nao_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="RKneePitch" type="revolute">
    <parent link="RThigh"/>
    <child link="RTibia"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.09233" upper="2.11255" effort="3.0226" velocity="6.4024"/>
  </joint>
  <link name="RTibia">
    <inertial>
      <origin xyz="0.00453 -0.00225 -0.04936" rpy="0 0 0"/>
      <mass value="0.30142"/>
      <inertia ixx="0.00044692" ixy="-3.97e-06" ixz="-3.94e-05" iyy="0.00038771" iyz="-5e-06" izz="0.00018374"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.07"/></geometry>
      <material name="nao_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="RAnklePitch" type="revolute">
    <parent link="RTibia"/>
    <child link="RAnklePitch"/>
    <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.18630" upper="0.93201" effort="3.0226" velocity="6.4024"/>
  </joint>
  <link name="RAnklePitch">
    <inertial>
      <origin xyz="0.00045 -0.00029 0.00685" rpy="0 0 0"/>
      <mass value="0.13416"/>
      <inertia ixx="3.2202e-05" ixy="4.68e-08" ixz="4.29e-06" iyy="6.7988e-05" iyz="-2.71e-07" izz="5.4875e-05"/>
    </inertial>
  </link>
  <joint name="RAnkleRoll" type="revolute">
    <parent link="RAnklePitch"/>
    <child link="r_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.76899" upper="0.39776" effort="3.348" velocity="4.1617"/>
  </joint>
  <!-- foot; sole box 0.160 x 0.088 x 0.010, bottom face 45.19 mm below the ankle axes, centre 30 mm forward and 5.6 mm outward of the ankle -->
  <link name="r_ankle">
    <inertial>
      <origin xyz="0.02542 -0.0033 -0.03239" rpy="0 0 0"/>
      <mass value="0.17184"/>
      <inertia ixx="8.7151e-05" ixy="-8.54e-06" ixz="-2.35e-06" iyy="0.00035216" iyz="-4.82e-07" izz="0.00041213"/>
    </inertial>
    <visual>
      <origin xyz="0.03 -0.0056 -0.04019" rpy="0 0 0"/>
      <geometry><box size="0.16 0.088 0.01"/></geometry>
      <material name="nao_sole"/>
    </visual>
    <collision>
      <origin xyz="0.03 -0.0056 -0.04019" rpy="0 0 0"/>
      <geometry><box size="0.16 0.088 0.01"/></geometry>
    </collision>
  </link>
  <!-- sole frame: centre of the sole box's bottom face, x forward, z up -->
  <joint name="RSoleFixed" type="fixed">
    <parent link="r_ankle"/>
    <child link="r_sole"/>
    <origin xyz="0.03 -0.0056 -0.04519" rpy="0 0 0"/>
  </joint>
  <link name="r_sole"/>

  <!-- =============== head (fixed at HeadYaw = HeadPitch = 0) =============== -->
  <!-- real joint: revolute z, -2.08567..2.08567 rad, 1.547 N m, 8.2680 rad/s -->
  <joint name="HeadYaw" type="fixed">
    <parent link="torso"/>
    <child link="Neck"/>
    <origin xyz="0 0 0.1265" rpy="0 0 0"/>
  </joint>
  <link name="Neck">
    <inertial>
      <origin xyz="-1e-05 0 -0.02742" rpy="0 0 0"/>
      <mass value="0.07842"/>
      <inertia ixx="1.6032e-05" ixy="1.57e-09" ixz="3.16e-09" iyy="1.7039e-05" iyz="-5.3e-08" izz="5.5337e-06"/>
    </inertial>
  </link>
  <!-- real joint: revolute y, -0.67195..0.51487 rad, 1.532 N m, 7.1941 rad/s -->
  <joint name="HeadPitch" type="fixed">
    <parent link="Neck"/>
    <child link="Head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="Head">
    <inertial>
      <origin xyz="-0.00112 0 0.05258" rpy="0 0 0"/>
      <mass value="0.60533"/>
      <inertia ixx="0.00095777" ixy="8.79e-06" ixz="5.34e-06" iyy="0.00081684" iyz="-3e-05" izz="0.00098498"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="nao_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>

  <!-- =============== left arm, hanging (fixed) =============== -->
  <!-- fixed at 90 deg (arm down); real joint: revolute y, -2.08567..2.08567 rad, 1.329 N m, 8.2680 rad/s -->
  <joint name="LShoulderPitch" type="fixed">
    <parent link="torso"/>
    <child link="LShoulder"/>
    <origin xyz="0 0.098 0.1" rpy="0 1.570796327 0"/>
  </joint>
  <link name="LShoulder">
    <inertial>
      <origin xyz="-0.00165 -0.02663 0.00014" rpy="0 0 0"/>
      <mass value="0.09304"/>
      <inertia ixx="1.8302e-05" ixy="2.06e-06" ixz="1.89e-09" iyy="1.3901e-05" iyz="-3.67e-07" izz="2.0186e-05"/>
    </inertial>
  </link>
  <!-- fixed at +8 deg (arm 8 deg outward); real joint: revolute z, -0.31416..1.32645 rad, 1.7835 N m, 7.1941 rad/s -->
  <joint name="LShoulderRoll" type="fixed">
    <parent link="LShoulder"/>
    <child link="LBicep"/>
    <origin xyz="0 0 0" rpy="0 0 0.1396263402"/>
  </joint>
  <link name="LBicep">
    <inertial>
      <origin xyz="0.02455 0.00563 0.0033" rpy="0 0 0"/>
      <mass value="0.15777"/>
      <inertia ixx="8.7181e-05" ixy="-2.53e-05" ixz="-1.42e-05" iyy="0.00027471" iyz="4.71e-07" izz="0.00024181"/>
    </inertial>
    <visual>
      <origin xyz="0.055 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.025" length="0.085"/></geometry>
      <material name="nao_white"/>
    </visual>
    <collision>
      <origin xyz="0.055 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.025" length="0.085"/></geometry>
    </collision>
  </link>
  <!-- fixed at 0; real joint: revolute x, -2.08567..2.08567 rad, 1.547 N m, 8.2680 rad/s -->
  <joint name="LElbowYaw" type="fixed">
    <parent link="LBicep"/>
    <child link="LElbow"/>
    <origin xyz="0.105 0.015 0" rpy="0 0 0"/>
  </joint>
  <link name="LElbow">
    <inertial>
      <origin xyz="-0.02744 0 -0.00014" rpy="0 0 0"/>
      <mass value="0.06483"/>
      <inertia ixx="5.5959e-06" ixy="4.21e-09" ixz="2.92e-07" iyy="2.6618e-05" iyz="-1.84e-09" izz="2.7629e-05"/>
    </inertial>
  </link>
  <!-- fixed at -2 deg (the limit nearest to a straight arm); real joint: revolute z, -1.54462..-0.03491 rad, 1.532 N m, 7.1941 rad/s -->
  <joint name="LElbowRoll" type="fixed">
    <parent link="LElbow"/>
    <child link="LForeArm"/>
    <origin xyz="0 0 0" rpy="0 0 -0.03490658504"/>
  </joint>
  <link name="LForeArm">
    <inertial>
      <origin xyz="0.02556 0.00281 0.00076" rpy="0 0 0"/>
      <mass value="0.07761"/>
      <inertia ixx="2.4675e-05" ixy="3.23e-06" ixz="1.58e-06" iyy="3.8384e-05" iyz="1.39e-07" izz="3.5971e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.0675 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.022" length="0.125"/></geometry>
      <material name="nao_grey"/>
    </visual>
    <collision>
      <origin xyz="0.0675 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.022" length="0.125"/></geometry>
    </collision>
  </link>
  <!-- fixed at 0; real joint: revolute x, -1.82387..1.82387 rad, 0.4075 N m, 24.6229 rad/s -->
  <joint name="LWristYaw" type="fixed">
    <parent link="LForeArm"/>
    <child link="l_wrist"/>
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
  </joint>
  <!-- wrist and hand (hand mass included) -->
  <link name="l_wrist">
    <inertial>
      <origin xyz="0.03434 -0.00088 0.00308" rpy="0 0 0"/>
      <mass value="0.18533"/>
      <inertia ixx="6.8648e-05" ixy="1.15e-07" ixz="-2.87e-06" iyy="0.00013576" iyz="2.68e-06" izz="0.00013323"/>
    </inertial>
  </link>

  <!-- =============== right arm, hanging (fixed) =============== -->
  <!-- fixed at 90 deg (arm down); real joint: revolute y, -2.08567..2.08567 rad, 1.329 N m, 8.2680 rad/s -->
  <joint name="RShoulderPitch" type="fixed">
    <parent link="torso"/>
    <child link="RShoulder"/>
    <origin xyz="0 -0.098 0.1" rpy="0 1.570796327 0"/>
  </joint>
  <link name="RShoulder">
    <inertial>
      <origin xyz="-0.00165 0.02663 0.00014" rpy="0 0 0"/>
      <mass value="0.09304"/>
      <inertia ixx="1.8302e-05" ixy="-2.06e-06" ixz="1.89e-09" iyy="1.3901e-05" iyz="3.67e-07" izz="2.0186e-05"/>
    </inertial>
  </link>
  <!-- fixed at -8 deg (arm 8 deg outward); real joint: revolute z, -1.32645..0.31416 rad, 1.783 N m, 7.1941 rad/s -->
  <joint name="RShoulderRoll" type="fixed">
    <parent link="RShoulder"/>
    <child link="RBicep"/>
    <origin xyz="0 0 0" rpy="0 0 -0.1396263402"/>
  </joint>
  <link name="RBicep">
    <inertial>
      <origin xyz="0.02455 -0.00563 0.0033" rpy="0 0 0"/>
      <mass value="0.15777"/>
      <inertia ixx="8.7181e-05" ixy="2.53e-05" ixz="-1.42e-05" iyy="0.00027471" iyz="-4.71e-07" izz="0.00024181"/>
    </inertial>
    <visual>
      <origin xyz="0.055 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.025" length="0.085"/></geometry>
      <material name="nao_white"/>
    </visual>
    <collision>
      <origin xyz="0.055 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.025" length="0.085"/></geometry>
    </collision>
  </link>
  <!-- fixed at 0; real joint: revolute x, -2.08567..2.08567 rad, 1.547 N m, 8.2680 rad/s -->
  <joint name="RElbowYaw" type="fixed">
    <parent link="RBicep"/>
    <child link="RElbow"/>
    <origin xyz="0.105 -0.015 0" rpy="0 0 0"/>
  </joint>
  <link name="RElbow">
    <inertial>
      <origin xyz="-0.02744 0 -0.00014" rpy="0 0 0"/>
      <mass value="0.06483"/>
      <inertia ixx="5.5959e-06" ixy="-4.21e-09" ixz="2.92e-07" iyy="2.6618e-05" iyz="1.84e-09" izz="2.7629e-05"/>
    </inertial>
  </link>
  <!-- fixed at +2 deg (the limit nearest to a straight arm); real joint: revolute z, 0.03491..1.54462 rad, 1.532 N m, 7.1941 rad/s -->
  <joint name="RElbowRoll" type="fixed">
    <parent link="RElbow"/>
    <child link="RForeArm"/>
    <origin xyz="0 0 0" rpy="0 0 0.03490658504"/>
  </joint>
  <link name="RForeArm">
    <inertial>
      <origin xyz="0.02556 -0.00281 0.00076" rpy="0 0 0"/>
      <mass value="0.07761"/>
      <inertia ixx="2.4675e-05" ixy="-3.23e-06" ixz="1.58e-06" iyy="3.8384e-05" iyz="-1.39e-07" izz="3.5971e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.0675 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.022" length="0.125"/></geometry>
      <material name="nao_grey"/>
    </visual>
    <collision>
      <origin xyz="0.0675 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.022" length="0.125"/></geometry>
    </collision>
  </link>
  <!-- fixed at 0; real joint: revolute x, -1.82387..1.82387 rad, 0.4075 N m, 24.6229 rad/s -->
  <joint name="RWristYaw" type="fixed">
    <parent link="RForeArm"/>
    <child link="r_wrist"/>
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
  </joint>
  <!-- wrist and hand (hand mass included) -->
  <link name="r_wrist">
    <inertial>
      <origin xyz="0.03434 0.00088 0.00308" rpy="0 0 0"/>
      <mass value="0.18533"/>
      <inertia ixx="6.8648e-05" ixy="-1.15e-07" ixz="-2.87e-06" iyy="0.00013576" iyz="-2.68e-06" izz="0.00013323"/>
    </inertial>
  </link>
</robot>
