<?xml version="1.0"?>
<!-- A car-like robot written for chassis's importer tests: base_link at the
     rear axle's midpoint, a driven rear axle, two front wheels each steered
     by a revolute joint about a vertical axis through the wheel's centre
     (Ackermann steering). Wheelbase 0.33 m, tracks 0.28 m. -->
<robot name="ackermann_car">
  <link name="base_link">
    <inertial>
      <origin xyz="0.17 0 0.05"/>
      <mass value="3.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <link name="rear_left_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.000151667" ixy="0" ixz="0" iyy="0.000151667" iyz="0" izz="0.00025"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
    </collision>
  </link>
  <link name="rear_right_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.000151667" ixy="0" ixz="0" iyy="0.000151667" iyz="0" izz="0.00025"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
    </collision>
  </link>
  <link name="front_left_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.000151667" ixy="0" ixz="0" iyy="0.000151667" iyz="0" izz="0.00025"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
    </collision>
  </link>
  <link name="front_right_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.000151667" ixy="0" ixz="0" iyy="0.000151667" iyz="0" izz="0.00025"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
    </collision>
  </link>
  <link name="front_left_hub"/>
  <link name="front_right_hub"/>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_wheel"/>
    <origin xyz="0 0.14 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_wheel"/>
    <origin xyz="0 -0.14 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <joint name="front_left_steering_joint" type="revolute">
    <parent link="base_link"/>
    <child link="front_left_hub"/>
    <origin xyz="0.33 0.14 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="5" velocity="2"/>
  </joint>
  <joint name="front_right_steering_joint" type="revolute">
    <parent link="base_link"/>
    <child link="front_right_hub"/>
    <origin xyz="0.33 -0.14 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="5" velocity="2"/>
  </joint>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="front_left_hub"/>
    <child link="front_left_wheel"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="front_right_hub"/>
    <child link="front_right_wheel"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <ros2_control name="system" type="system">
    <hardware><plugin>mock_components/GenericSystem</plugin></hardware>
    <joint name="rear_left_wheel_joint">
      <command_interface name="velocity"/>
      <state_interface name="position"/>
    </joint>
    <joint name="rear_right_wheel_joint">
      <command_interface name="velocity"/>
      <state_interface name="position"/>
    </joint>
    <joint name="front_left_steering_joint">
      <command_interface name="position"/>
      <state_interface name="position"/>
    </joint>
    <joint name="front_right_steering_joint">
      <command_interface name="position"/>
      <state_interface name="position"/>
    </joint>
  </ros2_control>
</robot>
