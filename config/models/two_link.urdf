<?xml version="1.0"?>
<!-- Example D's arm as a robot description: the arm of models.two_link (and of two_link.xml),
     links of 1 m and 1 kg, centres of mass at mid-length, thin-rod inertia 1/12 kg m^2 about
     the joint axes, viscous friction 0.5 N m s/rad at each joint, in the vertical x-z plane:
     q1 from the horizontal, q2 relative to link 1, positive up (the axes point along -y).
     tests/test_arm.py holds the arm structure built from this file to the package's own
     two-link model. -->
<robot name="two_link">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="80" lower="-3.2" upper="3.2" velocity="10"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="40" lower="-3.2" upper="3.2" velocity="10"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
</robot>
