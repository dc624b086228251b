# ros2_control parameters for skid_steer.urdf (written for chassis's importer
# tests): diff_drive_controller drives a skid-steer base with two wheels a side.
diff_drive_controller:
  ros__parameters:
    left_wheel_names: [front_left_wheel_joint, rear_left_wheel_joint]
    right_wheel_names: [front_right_wheel_joint, rear_right_wheel_joint]
    wheel_separation: 0.36
    wheel_radius: 0.06
