<?xml version="1.0"?>
<!-- Cassie biped, romrl description. Frames, masses, inertias, limits and damping are
     the published Cassie figures (see docs/robot.md). Springs, achilles rods, reflected
     motor inertia, actuators and contact points are added in code from named constants. -->
<robot name="cassie">
  <link name="pelvis">
    <inertial>
      <origin xyz=".05066 .000346 .02841" rpy="0 0 0"/>
      <mass value="10.33"/>
      <inertia ixx="0.094158" iyy="0.084066" izz="0.11277" ixy="0.0001685" ixz="0.015026" iyz="0.0005156"/>
    </inertial>
  </link>
  <link name="yaw_left">
    <inertial>
      <origin xyz=".0257 0.0001 .0179" rpy="0 -1.5707963267949 0"/>
      <mass value="1.82"/>
      <inertia ixx="0.002722" iyy="0.005586" izz="0.004638" ixy="7.03e-07" ixz="1.53e-06" iyz="2.61e-06"/>
    </inertial>
  </link>
  <link name="hip_left">
    <inertial>
      <origin xyz="-.05572 0 1e-05" rpy="-1.5707963267949 1.5707963267949 0"/>
      <mass value="1.171"/>
      <inertia ixx="0.000842" iyy="0.006076" izz="0.006436" ixy="2.462e-07" ixz="-6.251e-07" iyz="-4e-08"/>
    </inertial>
  </link>
  <link name="thigh_left">
    <inertial>
      <origin xyz=".05946 .00005 -0.03581" rpy="0 0 0"/>
      <mass value="5.52"/>
      <inertia ixx="0.017969" iyy="0.056284" izz="0.049756" ixy="0.0002836" ixz="-0.011685" iyz="-1.926e-05"/>
    </inertial>
  </link>
  <link name="knee_left">
    <inertial>
      <origin xyz=".023 .03207 -0.002181" rpy="0 0 0"/>
      <mass value="0.7578"/>
      <inertia ixx="0.002159" iyy="0.001438" izz="0.003344" ixy="0.0009564" ixz="2.837e-06" iyz="7.39e-07"/>
    </inertial>
  </link>
  <link name="shin_left">
    <inertial>
      <origin xyz=".18338 .001169 0.0002123" rpy="0 0 0"/>
      <mass value="0.5771"/>
      <inertia ixx="0.0003602" iyy="0.034132" izz="0.034111" ixy="0.0003335" ixz="-1.941e-07" iyz="2.652e-07"/>
    </inertial>
  </link>
  <link name="knee_spring_left">
    <inertial>
      <origin xyz=".08364 .003427 0" rpy="0 0 0"/>
      <mass value="0.1864"/>
      <inertia ixx="5.43e-05" iyy="0.001712" izz="0.001669" ixy="4.601e-05" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="tarsus_left">
    <inertial>
      <origin xyz=".11046 -.03058 -.00131" rpy="0 0 0"/>
      <mass value="0.782"/>
      <inertia ixx="0.001125" iyy="0.023138" izz="0.023947" ixy="-0.002878" ixz="-6.329e-05" iyz="3.615e-05"/>
    </inertial>
  </link>
  <link name="heel_spring_left">
    <inertial>
      <origin xyz=".08097 .00223 -3.85e-5" rpy="0 0 0"/>
      <mass value="0.1259"/>
      <inertia ixx="3.016e-05" iyy="0.001049" izz="0.001028" ixy="1.528e-05" ixz="5.75e-07" iyz="-5.57e-08"/>
    </inertial>
  </link>
  <link name="foot_crank_mass_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.129"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="plantar_rod_mass_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1186"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="toe_left">
    <inertial>
      <origin xyz=".00474 .02748 -0.00014" rpy="0 0 0"/>
      <mass value="0.1498"/>
      <inertia ixx="0.000287" iyy="0.0001713" izz="0.0004491" ixy="-9.863e-05" ixz="-1.456e-06" iyz="1.716e-07"/>
    </inertial>
  </link>
  <link name="yaw_right">
    <inertial>
      <origin xyz=".0257 -0.0001 .0179" rpy="0 -1.5707963267949 0"/>
      <mass value="1.82"/>
      <inertia ixx="0.002722" iyy="0.005586" izz="0.004638" ixy="-7.03e-07" ixz="1.53e-06" iyz="-2.61e-06"/>
    </inertial>
  </link>
  <link name="hip_right">
    <inertial>
      <origin xyz="-.05572 0 -1e-05" rpy="-1.5707963267949 1.5707963267949 0"/>
      <mass value="1.171"/>
      <inertia ixx="0.000842" iyy="0.006076" izz="0.006436" ixy="2.462e-07" ixz="6.251e-07" iyz="4e-08"/>
    </inertial>
  </link>
  <link name="thigh_right">
    <inertial>
      <origin xyz=".05946 .00005 0.03581" rpy="0 0 0"/>
      <mass value="5.52"/>
      <inertia ixx="0.017969" iyy="0.056284" izz="0.049756" ixy="0.0002836" ixz="0.011685" iyz="1.926e-05"/>
    </inertial>
  </link>
  <link name="knee_right">
    <inertial>
      <origin xyz=".023 .03207 0.002181" rpy="0 0 0"/>
      <mass value="0.7578"/>
      <inertia ixx="0.002159" iyy="0.001438" izz="0.003344" ixy="0.0009564" ixz="2.837e-06" iyz="-7.39e-07"/>
    </inertial>
  </link>
  <link name="shin_right">
    <inertial>
      <origin xyz=".18338 .001169 -0.0002123" rpy="0 0 0"/>
      <mass value="0.5771"/>
      <inertia ixx="0.0003602" iyy="0.034132" izz="0.034111" ixy="0.000334" ixz="1.941e-07" iyz="-2.652e-07"/>
    </inertial>
  </link>
  <link name="knee_spring_right">
    <inertial>
      <origin xyz=".08364 .003427 0" rpy="0 0 0"/>
      <mass value="0.1864"/>
      <inertia ixx="5.43e-05" iyy="0.001712" izz="0.001669" ixy="4.601e-05" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="tarsus_right">
    <inertial>
      <origin xyz=".11046 -.03058 -.00131" rpy="0 0 0"/>
      <mass value="0.782"/>
      <inertia ixx="0.001125" iyy="0.023138" izz="0.023947" ixy="-0.002878" ixz="6.329e-05" iyz="-3.615e-05"/>
    </inertial>
  </link>
  <link name="heel_spring_right">
    <inertial>
      <origin xyz=".08097 .00223 -3.85e-5" rpy="0 0 0"/>
      <mass value="0.1259"/>
      <inertia ixx="3.016e-05" iyy="0.001049" izz="0.001028" ixy="1.528e-05" ixz="5.75e-07" iyz="-5.57e-08"/>
    </inertial>
  </link>
  <link name="foot_crank_mass_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.129"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="plantar_rod_mass_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1186"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="toe_right">
    <inertial>
      <origin xyz=".00474 .02748 0.00014" rpy="0 0 0"/>
      <mass value="0.1498"/>
      <inertia ixx="0.000287" iyy="0.0001713" izz="0.0004491" ixy="-9.863e-05" ixz="1.456e-06" iyz="-1.716e-07"/>
    </inertial>
  </link>
  <joint name="hip_roll_left" type="revolute">
    <origin xyz=".021 0.135 0" rpy="0 1.5707963267949 0"/>
    <parent link="pelvis"/>
    <child link="yaw_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.393" upper="-0.262" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="hip_yaw_left" type="revolute">
    <origin xyz="0 0 -0.07" rpy="0 -1.5707963267949 0"/>
    <parent link="yaw_left"/>
    <child link="hip_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.393" upper="0.393" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="hip_pitch_left" type="revolute">
    <origin xyz="0 0 -0.09" rpy="1.5707963267949 1.5707963267949 0"/>
    <parent link="hip_left"/>
    <child link="thigh_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.873" upper="1.396" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="knee_left" type="revolute">
    <origin xyz=".12 0 0.0045" rpy="0 0 0"/>
    <parent link="thigh_left"/>
    <child link="knee_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.862" upper="-0.646" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="knee_joint_left" type="revolute">
    <origin xyz=".06068 .04741 0" rpy="0 0 0"/>
    <parent link="knee_left"/>
    <child link="shin_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.075" effort="0" velocity="1000"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="knee_spring_left_fixed" type="fixed">
    <origin xyz=".06068 .08241 0" rpy="0 0 0"/>
    <parent link="knee_left"/>
    <child link="knee_spring_left"/>
  </joint>
  <joint name="ankle_joint_left" type="revolute">
    <origin xyz=".43476 .02 0" rpy="0 0 0"/>
    <parent link="shin_left"/>
    <child link="tarsus_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.8" upper="3" effort="0" velocity="1000"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="ankle_spring_joint_left" type="revolute">
    <origin xyz="-.01269 -.03059 0.00092" rpy="0.078 0.00549 2.7192"/>
    <parent link="tarsus_left"/>
    <child link="heel_spring_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="0" velocity="1000"/>
    <dynamics damping="10"/>
  </joint>
  <joint name="toe_left" type="revolute">
    <origin xyz=".408 -.040 0" rpy="0 0 0"/>
    <parent link="tarsus_left"/>
    <child link="toe_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="0" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="foot_crank_mass_left" type="fixed">
    <origin xyz=".055 0 0.00776" rpy="0 0 0"/>
    <parent link="toe_left"/>
    <child link="foot_crank_mass_left"/>
  </joint>
  <joint name="plantar_rod_mass_left" type="fixed">
    <origin xyz=".055 0 0.00776" rpy="0 0 0"/>
    <parent link="toe_left"/>
    <child link="plantar_rod_mass_left"/>
  </joint>
  <joint name="hip_roll_right" type="revolute">
    <origin xyz=".021 -0.135 0" rpy="0 1.5707963267949 0"/>
    <parent link="pelvis"/>
    <child link="yaw_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.393" upper="0.262" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="hip_yaw_right" type="revolute">
    <origin xyz="0 0 -0.07" rpy="0 -1.5707963267949 0"/>
    <parent link="yaw_right"/>
    <child link="hip_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.393" upper="0.393" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="hip_pitch_right" type="revolute">
    <origin xyz="0 0 -0.09" rpy="1.5707963267949 1.5707963267949 0"/>
    <parent link="hip_right"/>
    <child link="thigh_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.873" upper="1.396" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="knee_right" type="revolute">
    <origin xyz=".12 0 -0.0045" rpy="0 0 0"/>
    <parent link="thigh_right"/>
    <child link="knee_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.862" upper="-0.646" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="knee_joint_right" type="revolute">
    <origin xyz=".06068 .04741 0" rpy="0 0 0"/>
    <parent link="knee_right"/>
    <child link="shin_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.075" effort="0" velocity="1000"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="knee_spring_right_fixed" type="fixed">
    <origin xyz=".06068 .08241 0" rpy="0 0 0"/>
    <parent link="knee_right"/>
    <child link="knee_spring_right"/>
  </joint>
  <joint name="ankle_joint_right" type="revolute">
    <origin xyz=".43476 .02 0" rpy="0 0 0"/>
    <parent link="shin_right"/>
    <child link="tarsus_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.8" upper="3" effort="0" velocity="1000"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="ankle_spring_joint_right" type="revolute">
    <origin xyz="-.01269 -.03059 -0.00092" rpy="-0.078 -0.00549 2.7192"/>
    <parent link="tarsus_right"/>
    <child link="heel_spring_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="0" velocity="1000"/>
    <dynamics damping="10"/>
  </joint>
  <joint name="toe_right" type="revolute">
    <origin xyz=".408 -.040 0" rpy="0 0 0"/>
    <parent link="tarsus_right"/>
    <child link="toe_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="0" effort="300" velocity="1000"/>
    <dynamics damping="1"/>
  </joint>
  <joint name="foot_crank_mass_right" type="fixed">
    <origin xyz=".055 0 -0.00776" rpy="0 0 0"/>
    <parent link="toe_right"/>
    <child link="foot_crank_mass_right"/>
  </joint>
  <joint name="plantar_rod_mass_right" type="fixed">
    <origin xyz=".055 0 -0.00776" rpy="0 0 0"/>
    <parent link="toe_right"/>
    <child link="plantar_rod_mass_right"/>
  </joint>
</robot>
