<?xml version="1.0"?>
<!-- A test robot for concerto-urdf --header (tests/io/CMakeLists.txt generates a header from it):
     a tilted linear rail carrying a 6-DoF arm whose last joint is continuous, non-trivial rpy
     on several joints, a fixed tool frame, and a camera link off the path (a branch). -->
<robot name="gantry_arm">
  <link name="world"/>
  <link name="carriage"/>
  <link name="mount"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="tool"/>
  <link name="camera"/>
  <joint name="rail" type="prismatic">
    <parent link="world"/><child link="carriage"/>
    <origin xyz="0.2 -0.1 0.8" rpy="0.05 -0.1 0.3"/>
    <axis xyz="1 0.25 -0.1"/>
    <limit lower="-0.5" upper="1.75" velocity="0.8" effort="100"/>
  </joint>
  <joint name="carriage_mount" type="fixed">
    <parent link="carriage"/><child link="mount"/>
    <origin xyz="0 0 -0.05" rpy="3.14159265358979 0 0.7"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="carriage"/><child link="camera"/>
    <origin xyz="0.1 0 0.1" rpy="0 0.5 0"/>
  </joint>
  <joint name="shoulder_pan" type="revolute">
    <parent link="mount"/><child link="link_1"/>
    <origin xyz="0 0 0.1625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" velocity="2.1" effort="150"/>
  </joint>
  <joint name="shoulder_lift" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0 0.138 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="1.9" velocity="2.1" effort="150"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0 -0.131 0.425" rpy="0.2 -0.3 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" velocity="3.15" effort="28"/>
  </joint>
  <joint name="wrist_1" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 0 0.3922" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" velocity="3.2" effort="28"/>
  </joint>
  <joint name="wrist_2" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0 0.127 0" rpy="-0.4 0 1.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" velocity="3.2" effort="28"/>
  </joint>
  <joint name="wrist_3" type="continuous">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit velocity="3.2" effort="28"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_6"/><child link="tool"/>
    <origin xyz="0 0.1 0.02" rpy="-1.5707963267948966 0 0"/>
  </joint>
</robot>
