<?xml version="1.0"?>
<!-- A four-wheel skid-steer base written for chassis's importer tests: two
     wheels a side, 0.25 m apart along the robot, a track of 0.36 m, every
     wheel joint turning about +y. -->
<robot name="skid_steer">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0 0 0.08"/>
      <mass value="8.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.12"/>
    </inertial>
  </link>
  <link name="front_left_wheel">
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.000443333" ixy="0" ixz="0" iyy="0.000443333" iyz="0" izz="0.00072"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.06" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="front_right_wheel">
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.000443333" ixy="0" ixz="0" iyy="0.000443333" iyz="0" izz="0.00072"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.06" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="rear_left_wheel">
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.000443333" ixy="0" ixz="0" iyy="0.000443333" iyz="0" izz="0.00072"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.06" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="rear_right_wheel">
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.000443333" ixy="0" ixz="0" iyy="0.000443333" iyz="0" izz="0.00072"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.06" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="front_left_wheel"/>
    <origin xyz="0.125 0.18 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="front_right_wheel"/>
    <origin xyz="0.125 -0.18 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_wheel"/>
    <origin xyz="-0.125 0.18 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_wheel"/>
    <origin xyz="-0.125 -0.18 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
