<?xml version="1.0"?>
<!-- camx's built-in UR5: the published UR5 kinematics (joint origins and axes of SPEC section 5)
     with URDF primitive collision geometry. Every link is one box that encloses the link's
     collision mesh of the common UR5 description (its bounding box in the link frame plus 5 mm
     on every side), so a contact of the meshes is always a contact of these boxes. wrist_3 is
     fixed, as camx controls the first five joints. As in the reference description, the arm's
     root frame "world" holds base_link turned by pi about z. -->
<robot name="ur5">
  <material name="LightGrey">
    <color rgba="0.8 0.8 0.8 1.0"/>
  </material>
  <material name="DarkGrey">
    <color rgba="0.3 0.3 0.3 1.0"/>
  </material>
  <link name="world"/>
  <joint name="world-base_link_fixed_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="base_link">
    <visual>
      <origin xyz="0.0000 -0.0182 0.0090" rpy="0 0 0"/>
      <geometry>
        <box size="0.1572 0.1936 0.0340"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0000 -0.0182 0.0090" rpy="0 0 0"/>
      <geometry>
        <box size="0.1572 0.1936 0.0340"/>
      </geometry>
    </collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="150.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <visual>
      <origin xyz="0.0000 0.0054 0.0017" rpy="0 0 0"/>
      <geometry>
        <box size="0.1289 0.1402 0.1437"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0054 0.0017" rpy="0 0 0"/>
      <geometry>
        <box size="0.1289 0.1402 0.1437"/>
      </geometry>
    </collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.57079632679 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <visual>
      <origin xyz="-0.0002 0.0017 0.2126" rpy="0 0 0"/>
      <geometry>
        <box size="0.1294 0.1438 0.5546"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <origin xyz="-0.0002 0.0017 0.2126" rpy="0 0 0"/>
      <geometry>
        <box size="0.1294 0.1438 0.5546"/>
      </geometry>
    </collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" lower="-3.14159265359" upper="3.14159265359" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <visual>
      <origin xyz="0.0003 -0.0014 0.1867" rpy="0 0 0"/>
      <geometry>
        <box size="0.1264 0.1217 0.4993"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0003 -0.0014 0.1867" rpy="0 0 0"/>
      <geometry>
        <box size="0.1264 0.1217 0.4993"/>
      </geometry>
    </collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.57079632679 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.15"/>
  </joint>
  <link name="wrist_1_link">
    <visual>
      <origin xyz="0.0001 0.0900 -0.0049" rpy="0 0 0"/>
      <geometry>
        <box size="0.0875 0.0950 0.1147"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0001 0.0900 -0.0049" rpy="0 0 0"/>
      <geometry>
        <box size="0.0875 0.0950 0.1147"/>
      </geometry>
    </collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="150.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.15"/>
  </joint>
  <link name="wrist_2_link">
    <visual>
      <origin xyz="-0.0001 -0.0049 0.0912" rpy="0 0 0"/>
      <geometry>
        <box size="0.0876 0.1147 0.0943"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin xyz="-0.0001 -0.0049 0.0912" rpy="0 0 0"/>
      <geometry>
        <box size="0.0876 0.1147 0.0943"/>
      </geometry>
    </collision>
  </link>
  <joint name="wrist_3_joint" type="fixed">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
  </joint>
  <link name="wrist_3_link">
    <visual>
      <origin xyz="0.0000 0.0645 0.0027" rpy="0 0 0"/>
      <geometry>
        <box size="0.0850 0.0445 0.0905"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0645 0.0027" rpy="0 0 0"/>
      <geometry>
        <box size="0.0850 0.0445 0.0905"/>
      </geometry>
    </collision>
  </link>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <origin xyz="0 0.0823 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="ee_link"/>
</robot>
