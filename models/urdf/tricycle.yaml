# ros2_control parameters for tricycle.urdf (written for chassis's importer
# tests): ros2_controllers' tricycle_controller drives and steers the front wheel.
tricycle_controller:
  ros__parameters:
    traction_joint_name: front_wheel_joint
    steering_joint_name: steering_joint
    wheelbase: 0.3
    wheel_radius: 0.05
