# Acceleration limits of six_axis_arm.urdf in the ros2_control joint_limits.yaml form (rad/s^2).
# Positions and velocities are the URDF's.
joint_limits:
  pan:
    has_acceleration_limits: true
    max_acceleration: 10.0
  shoulder:
    has_acceleration_limits: true
    max_acceleration: 10.0
  elbow:
    has_acceleration_limits: true
    max_acceleration: 10.0
  wrist_roll_1:
    has_acceleration_limits: true
    max_acceleration: 15.0
  wrist_pitch:
    has_acceleration_limits: true
    max_acceleration: 15.0
  wrist_roll_2:
    has_acceleration_limits: true
    max_acceleration: 15.0
