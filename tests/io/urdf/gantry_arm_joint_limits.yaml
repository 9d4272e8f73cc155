# ros2_control joint limits of tests/io/urdf/gantry_arm.urdf (accelerations: URDF has none).
joint_limits:
  rail:
    has_velocity_limits: true
    max_velocity: 0.8
    has_acceleration_limits: true
    max_acceleration: 1.5
  shoulder_pan:
    has_acceleration_limits: true
    max_acceleration: 8.0
  shoulder_lift:
    has_acceleration_limits: true
    max_acceleration: 8.0
  elbow:
    has_acceleration_limits: true
    max_acceleration: 10.0
  wrist_1:
    has_acceleration_limits: true
    max_acceleration: 12.5
  wrist_2:
    has_acceleration_limits: true
    max_acceleration: 12.5
  wrist_3:
    has_acceleration_limits: true
    max_acceleration: 12.5
  camera_pan:
    has_acceleration_limits: false
