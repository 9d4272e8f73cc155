<?xml version="1.0"?>
<!-- A six-axis arm written for this example (not a real product): a vertical pan joint, a
     shoulder, an elbow and a roll-pitch-roll wrist, 0.4 m upper arm and 0.35 m forearm.
     Lengths in m, angles in rad, speeds in rad/s. The accelerations, which URDF does not
     carry, are in joint_limits.yaml. -->
<robot name="six_axis_arm">
  <link name="base_link"/>
  <link name="shoulder_link"/>
  <link name="upper_arm_link"/>
  <link name="forearm_link"/>
  <link name="wrist_1_link"/>
  <link name="wrist_2_link"/>
  <link name="wrist_3_link"/>
  <link name="flange"/>
  <!-- A camera bracket on the forearm: a branch off the base-to-flange path, ignored. -->
  <link name="camera_link"/>

  <joint name="pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="2.0" effort="150"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="2.0" effort="150"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" velocity="2.5" effort="100"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="forearm_link"/>
    <child link="camera_link"/>
    <origin xyz="0.05 0 0.2" rpy="0 -1.5708 0"/>
  </joint>
  <joint name="wrist_roll_1" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="3.0" effort="40"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="3.0" effort="40"/>
  </joint>
  <joint name="wrist_roll_2" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" velocity="3.0" effort="20"/>
  </joint>
  <joint name="flange_mount" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
</robot>
