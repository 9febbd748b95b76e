<?xml version="1.0"?>
<!-- The paper's planar two-link arm (Table 1), as TwoLinkParameters::Paper():
     link masses 2.0 and 0.85 kg, lengths 0.35 and 0.31 m, centres of mass at mid-length,
     inertia about the centre of mass m l^2 / 4 about the joint axis (z). Angles are measured
     from the horizontal (x): the arm config sets gravity [0, -9.81, 0]. The inertia about
     the link's own axis (ixx) does not enter planar motion; it is small and positive so
     that the tensor is a real body's. -->
<robot name="two_link">
  <link name="base_link"/>
  <joint name="joint1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.175 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.06125" iyz="0" izz="0.06125"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.155 0 0" rpy="0 0 0"/>
      <mass value="0.85"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.02042125" iyz="0" izz="0.02042125"/>
    </inertial>
  </link>
  <!-- The tip: the end of link 2, where TwoLinkArm's payload sits. -->
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.31 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
