<?xml version="1.0"?>
<!-- A Unitree Go1 for the untangle robot files (docs/ROBOT_FILE.md): trunk, four
     legs, the rotors as fixed links, fixed feet with collision spheres.
     Written for this project; the numbers (origins, axes, masses, COMs, inertias,
     limits) are the public ones of unitreerobotics/unitree_ros,
     robots/go1_description/urdf/go1.urdf and xacro/const.xacro (BSD-3-Clause,
     Copyright (c) 2016-2022 HangZhou YuShu TECHNOLOGY CO.,LTD.). No file of it is copied.
     Differences from the published description, on purpose:
       - inertias: only the diagonal (ixx, iyy, izz in the link frame) is kept; the
         published products (thigh iyz 5.7e-4 against iyy 4.5e-3 kg m^2, the trunk's,
         the hip's, the calf's) are set to 0. The leg model needs principal axes parallel
         to the joint frame; the sagittal model uses only iyy, which is kept exactly.
       - no meshes, cameras, IMU, ultrasound or Gazebo tags (the IMU link is 1 g).
     Zero pose: every leg straight down; Go1 stands near hip 0.9, knee -1.8 rad. -->
<robot name="go1">
  <link name="trunk">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0223 0.002 -0.0005"/>
      <mass value="5.204"/>
      <inertia ixx="0.0168128557" ixy="0" ixz="0" iyy="0.063009565" iyz="0" izz="0.0716547275"/>
    </inertial>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><box size="0.3762 0.0935 0.114"/></geometry>
    </collision>
  </link>
  <!-- FL leg -->
  <joint name="FL_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0.1881 0.04675 0"/>
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" lower="-0.863" upper="0.863" velocity="30.1"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.005657 -0.008752 -0.000102"/>
      <mass value="0.591"/>
      <inertia ixx="0.000334008405" ixy="0" ixz="0" iyy="0.000619101213" iyz="0" izz="0.00040057614"/>
    </inertial>
    <collision>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0.08 0"/>
      <geometry><cylinder length="0.04" radius="0.046"/></geometry>
    </collision>
  </link>
  <joint name="FL_hip_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0.11215 0.04675 0"/>
    <parent link="trunk"/>
    <child link="FL_hip_rotor"/>
  </joint>
  <link name="FL_hip_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000111842" ixy="0" ixz="0" iyy="0.000059647" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0.08 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" lower="-0.686" upper="4.501" velocity="30.1"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.003342 -0.018054 -0.033451"/>
      <mass value="0.92"/>
      <inertia ixx="0.004431760472" ixy="0" ixz="0" iyy="0.004485671726" iyz="0" izz="0.000740309489"/>
    </inertial>
  </link>
  <joint name="FL_thigh_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 -0.00015 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh_rotor"/>
  </joint>
  <link name="FL_thigh_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit effort="35.55" lower="-2.818" upper="-0.888" velocity="20.06"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin rpy="0 0 0" xyz="0.006197 0.001408 -0.116695"/>
      <mass value="0.135862"/>
      <inertia ixx="0.001088793059" ixy="0" ixz="0" iyy="0.001100428748" iyz="0" izz="0.000024787446"/>
    </inertial>
  </link>
  <joint name="FL_calf_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 -0.03235 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf_rotor"/>
  </joint>
  <link name="FL_calf_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
  </joint>
  <link name="FL_foot">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <!-- FR leg -->
  <joint name="FR_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0.1881 -0.04675 0"/>
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" lower="-0.863" upper="0.863" velocity="30.1"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.005657 0.008752 -0.000102"/>
      <mass value="0.591"/>
      <inertia ixx="0.000334008405" ixy="0" ixz="0" iyy="0.000619101213" iyz="0" izz="0.00040057614"/>
    </inertial>
    <collision>
      <origin rpy="1.5707963267948966 0 0" xyz="0 -0.08 0"/>
      <geometry><cylinder length="0.04" radius="0.046"/></geometry>
    </collision>
  </link>
  <joint name="FR_hip_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0.11215 -0.04675 0"/>
    <parent link="trunk"/>
    <child link="FR_hip_rotor"/>
  </joint>
  <link name="FR_hip_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000111842" ixy="0" ixz="0" iyy="0.000059647" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.08 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" lower="-0.686" upper="4.501" velocity="30.1"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.003342 0.018054 -0.033451"/>
      <mass value="0.92"/>
      <inertia ixx="0.004431760472" ixy="0" ixz="0" iyy="0.004485671726" iyz="0" izz="0.000740309489"/>
    </inertial>
  </link>
  <joint name="FR_thigh_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0.00015 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh_rotor"/>
  </joint>
  <link name="FR_thigh_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit effort="35.55" lower="-2.818" upper="-0.888" velocity="20.06"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin rpy="0 0 0" xyz="0.006197 0.001408 -0.116695"/>
      <mass value="0.135862"/>
      <inertia ixx="0.001088793059" ixy="0" ixz="0" iyy="0.001100428748" iyz="0" izz="0.000024787446"/>
    </inertial>
  </link>
  <joint name="FR_calf_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0.03235 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf_rotor"/>
  </joint>
  <link name="FR_calf_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
  </joint>
  <link name="FR_foot">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <!-- RL leg -->
  <joint name="RL_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="-0.1881 0.04675 0"/>
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" lower="-0.863" upper="0.863" velocity="30.1"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin rpy="0 0 0" xyz="0.005657 -0.008752 -0.000102"/>
      <mass value="0.591"/>
      <inertia ixx="0.000334008405" ixy="0" ixz="0" iyy="0.000619101213" iyz="0" izz="0.00040057614"/>
    </inertial>
    <collision>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0.08 0"/>
      <geometry><cylinder length="0.04" radius="0.046"/></geometry>
    </collision>
  </link>
  <joint name="RL_hip_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="-0.11215 0.04675 0"/>
    <parent link="trunk"/>
    <child link="RL_hip_rotor"/>
  </joint>
  <link name="RL_hip_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000111842" ixy="0" ixz="0" iyy="0.000059647" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0.08 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" lower="-0.686" upper="4.501" velocity="30.1"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.003342 -0.018054 -0.033451"/>
      <mass value="0.92"/>
      <inertia ixx="0.004431760472" ixy="0" ixz="0" iyy="0.004485671726" iyz="0" izz="0.000740309489"/>
    </inertial>
  </link>
  <joint name="RL_thigh_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 -0.00015 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh_rotor"/>
  </joint>
  <link name="RL_thigh_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 1 0"/>
    <limit effort="35.55" lower="-2.818" upper="-0.888" velocity="20.06"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin rpy="0 0 0" xyz="0.006197 0.001408 -0.116695"/>
      <mass value="0.135862"/>
      <inertia ixx="0.001088793059" ixy="0" ixz="0" iyy="0.001100428748" iyz="0" izz="0.000024787446"/>
    </inertial>
  </link>
  <joint name="RL_calf_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 -0.03235 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf_rotor"/>
  </joint>
  <link name="RL_calf_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
  </joint>
  <link name="RL_foot">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <!-- RR leg -->
  <joint name="RR_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="-0.1881 -0.04675 0"/>
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" lower="-0.863" upper="0.863" velocity="30.1"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin rpy="0 0 0" xyz="0.005657 0.008752 -0.000102"/>
      <mass value="0.591"/>
      <inertia ixx="0.000334008405" ixy="0" ixz="0" iyy="0.000619101213" iyz="0" izz="0.00040057614"/>
    </inertial>
    <collision>
      <origin rpy="1.5707963267948966 0 0" xyz="0 -0.08 0"/>
      <geometry><cylinder length="0.04" radius="0.046"/></geometry>
    </collision>
  </link>
  <joint name="RR_hip_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="-0.11215 -0.04675 0"/>
    <parent link="trunk"/>
    <child link="RR_hip_rotor"/>
  </joint>
  <link name="RR_hip_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000111842" ixy="0" ixz="0" iyy="0.000059647" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.08 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" lower="-0.686" upper="4.501" velocity="30.1"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.003342 0.018054 -0.033451"/>
      <mass value="0.92"/>
      <inertia ixx="0.004431760472" ixy="0" ixz="0" iyy="0.004485671726" iyz="0" izz="0.000740309489"/>
    </inertial>
  </link>
  <joint name="RR_thigh_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0.00015 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh_rotor"/>
  </joint>
  <link name="RR_thigh_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 1 0"/>
    <limit effort="35.55" lower="-2.818" upper="-0.888" velocity="20.06"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin rpy="0 0 0" xyz="0.006197 0.001408 -0.116695"/>
      <mass value="0.135862"/>
      <inertia ixx="0.001088793059" ixy="0" ixz="0" iyy="0.001100428748" iyz="0" izz="0.000024787446"/>
    </inertial>
  </link>
  <joint name="RR_calf_rotor_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0.03235 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf_rotor"/>
  </joint>
  <link name="RR_calf_rotor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
  </joint>
  <link name="RR_foot">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
</robot>
