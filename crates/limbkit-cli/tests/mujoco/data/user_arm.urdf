<?xml version="1.0"?>
<!-- A user's arm, written by hand for the MuJoCo tests (see PROVENANCE.md): tilted joint
     origins (rpy), joint axes that are not z, a fixed joint between moving links (its mass is
     merged), a prismatic joint, off-diagonal inertia tensors, a massless wrist link, a tool on
     a fixed joint. -->
<robot name="user_arm">
  <link name="base"/>
  <link name="mount">
    <inertial><origin xyz="0 0 0.05"/><mass value="3.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="mount_fixed" type="fixed">
    <parent link="base"/><child link="mount"/>
    <origin xyz="0.1 -0.05 0.2" rpy="0.1 0 0.3"/>
  </joint>
  <link name="shoulder">
    <inertial><origin xyz="0.02 0.01 0.12" rpy="0.2 -0.1 0.4"/><mass value="2.2"/>
      <inertia ixx="0.021" ixy="0.002" ixz="-0.001" iyy="0.018" iyz="0.0015" izz="0.009"/></inertial>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="mount"/><child link="shoulder"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="80" velocity="3"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.15 0 0.01" rpy="0 0 0"/><mass value="1.6"/>
      <inertia ixx="0.002" ixy="0.0004" ixz="0" iyy="0.014" iyz="-0.0002" izz="0.0135"/></inertial>
  </link>
  <joint name="pitch" type="revolute">
    <parent link="shoulder"/><child link="upper"/>
    <origin xyz="0 0.03 0.2" rpy="1.5707963267948966 0 0.25"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-1.8" upper="1.8" effort="60" velocity="3"/>
  </joint>
  <link name="elbow_cover">
    <inertial><origin xyz="0.01 0.02 0"/><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/></inertial>
  </link>
  <joint name="cover_fixed" type="fixed">
    <parent link="upper"/><child link="elbow_cover"/>
    <origin xyz="0.3 0 0" rpy="0 0.5 0"/>
  </joint>
  <link name="slider">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.9"/>
      <inertia ixx="0.0004" ixy="0" ixz="0.0001" iyy="0.002" iyz="0" izz="0.0021"/></inertial>
  </link>
  <joint name="extend" type="prismatic">
    <parent link="elbow_cover"/><child link="slider"/>
    <origin xyz="0.02 0 0" rpy="0 -0.5 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.15" effort="200" velocity="0.5"/>
  </joint>
  <link name="wrist"/>
  <joint name="wrist_roll" type="continuous">
    <parent link="slider"/><child link="wrist"/>
    <origin xyz="0.12 0 0" rpy="0 0.3 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="hand">
    <inertial><origin xyz="0.04 0 0.01"/><mass value="0.5"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="flex" type="revolute">
    <parent link="wrist"/><child link="hand"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="4"/>
  </joint>
  <link name="tool"/>
  <joint name="tool_fixed" type="fixed">
    <parent link="hand"/><child link="tool"/>
    <origin xyz="0.09 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
