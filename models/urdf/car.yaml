# ros2_control parameters for car.urdf (written for chassis's importer tests).
controller_manager:
  ros__parameters:
    update_rate: 100
    ackermann_steering_controller:
      type: ackermann_steering_controller/AckermannSteeringController

ackermann_steering_controller:
  ros__parameters:
    reference_timeout: 2.0
    front_steering: true
    open_loop: false
    velocity_rolling_window_size: 10
    position_feedback: false
    traction_joints_names: [rear_right_wheel_joint, rear_left_wheel_joint]
    steering_joints_names: [front_right_steering_joint, front_left_steering_joint]
    wheelbase: 0.33
    front_wheel_track: 0.28
    rear_wheel_track: 0.28
    front_wheels_radius: 0.05
    rear_wheels_radius: 0.05
