<?xml version="1.0"?>
<!-- A tricycle written for chassis's importer tests: base_link at the rear
     axle's midpoint, two passive rear wheels 0.2 m apart, and a front wheel
     0.3 m ahead that a vertical revolute joint steers about an axis through
     its centre and whose own joint is driven. -->
<robot name="tricycle_bot">
  <link name="base_link">
    <inertial>
      <origin xyz="0.15 0 0.04"/>
      <mass value="1.2"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.012"/>
    </inertial>
  </link>
  <link name="front_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.000151667" ixy="0" ixz="0" iyy="0.000151667" iyz="0" izz="0.00025"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
    </collision>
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
  <link name="steering_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>
    </inertial>
  </link>
  <joint name="steering_joint" type="revolute">
    <parent link="base_link"/>
    <child link="steering_link"/>
    <origin xyz="0.3 0 0.04"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="5" velocity="2"/>
  </joint>
  <joint name="front_wheel_joint" type="continuous">
    <parent link="steering_link"/>
    <child link="front_wheel"/>
    <origin xyz="0 0 -0.04"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_wheel"/>
    <origin xyz="0 0.1 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_wheel"/>
    <origin xyz="0 -0.1 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <ros2_control name="system" type="system">
    <hardware><plugin>mock_components/GenericSystem</plugin></hardware>
    <joint name="front_wheel_joint">
      <command_interface name="velocity"/>
      <state_interface name="position"/>
    </joint>
    <joint name="steering_joint">
      <command_interface name="position"/>
      <state_interface name="position"/>
    </joint>
  </ros2_control>
</robot>
