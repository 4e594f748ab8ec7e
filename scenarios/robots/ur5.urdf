<?xml version="1.0"?>
<!-- camx's built-in UR5: the published UR5 kinematics (joint origins and axes of SPEC section 5)
     with URDF primitive collision geometry: boxes that enclose each link's collision mesh of the
     common UR5 description. The long links are cut into 8 slabs along their axis and every slab
     gets the exact bounding box of the mesh triangles clipped to it, the other links one
     bounding box; 1 mm is added on every side. A contact of the meshes is therefore always a
     contact of these boxes. wrist_3 is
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
        <box size="0.1492 0.1856 0.0260"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0000 -0.0182 0.0090" rpy="0 0 0"/>
      <geometry>
        <box size="0.1492 0.1856 0.0260"/>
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
      <origin xyz="0.0000 0.0054 0.0016" rpy="0 0 0"/>
      <geometry>
        <box size="0.1209 0.1322 0.1357"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0054 0.0016" rpy="0 0 0"/>
      <geometry>
        <box size="0.1209 0.1322 0.1357"/>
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
      <origin xyz="-0.0002 -0.0013 -0.0257" rpy="0 0 0"/>
      <geometry>
        <box size="0.1214 0.1298 0.0701"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <visual>
      <origin xyz="-0.0000 0.0017 0.0424" rpy="0 0 0"/>
      <geometry>
        <box size="0.1196 0.1358 0.0701"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <visual>
      <origin xyz="-0.0001 0.0001 0.1105" rpy="0 0 0"/>
      <geometry>
        <box size="0.1141 0.1138 0.0701"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <visual>
      <origin xyz="-0.0000 -0.0002 0.1785" rpy="0 0 0"/>
      <geometry>
        <box size="0.1027 0.1027 0.0701"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <visual>
      <origin xyz="-0.0001 -0.0002 0.2466" rpy="0 0 0"/>
      <geometry>
        <box size="0.1027 0.1027 0.0701"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <visual>
      <origin xyz="0.0001 0.0001 0.3147" rpy="0 0 0"/>
      <geometry>
        <box size="0.1143 0.1145 0.0701"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <visual>
      <origin xyz="0.0001 0.0017 0.3828" rpy="0 0 0"/>
      <geometry>
        <box size="0.1200 0.1357 0.0701"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <visual>
      <origin xyz="-0.0000 -0.0013 0.4509" rpy="0 0 0"/>
      <geometry>
        <box size="0.1210 0.1298 0.0701"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <origin xyz="-0.0002 -0.0013 -0.0257" rpy="0 0 0"/>
      <geometry>
        <box size="0.1214 0.1298 0.0701"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.0000 0.0017 0.0424" rpy="0 0 0"/>
      <geometry>
        <box size="0.1196 0.1358 0.0701"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.0001 0.0001 0.1105" rpy="0 0 0"/>
      <geometry>
        <box size="0.1141 0.1138 0.0701"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.0000 -0.0002 0.1785" rpy="0 0 0"/>
      <geometry>
        <box size="0.1027 0.1027 0.0701"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.0001 -0.0002 0.2466" rpy="0 0 0"/>
      <geometry>
        <box size="0.1027 0.1027 0.0701"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0001 0.0001 0.3147" rpy="0 0 0"/>
      <geometry>
        <box size="0.1143 0.1145 0.0701"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0001 0.0017 0.3828" rpy="0 0 0"/>
      <geometry>
        <box size="0.1200 0.1357 0.0701"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.0000 -0.0013 0.4509" rpy="0 0 0"/>
      <geometry>
        <box size="0.1210 0.1298 0.0701"/>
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
      <origin xyz="0.0003 0.0121 -0.0274" rpy="0 0 0"/>
      <geometry>
        <box size="0.1184 0.0868 0.0632"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <visual>
      <origin xyz="0.0003 0.0074 0.0338" rpy="0 0 0"/>
      <geometry>
        <box size="0.1184 0.0962 0.0632"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <visual>
      <origin xyz="0.0000 0.0001 0.0949" rpy="0 0 0"/>
      <geometry>
        <box size="0.0809 0.0806 0.0632"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <visual>
      <origin xyz="0.0002 0.0001 0.1561" rpy="0 0 0"/>
      <geometry>
        <box size="0.0769 0.0775 0.0632"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <visual>
      <origin xyz="0.0003 0.0001 0.2172" rpy="0 0 0"/>
      <geometry>
        <box size="0.0767 0.0774 0.0632"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <visual>
      <origin xyz="0.0004 0.0001 0.2784" rpy="0 0 0"/>
      <geometry>
        <box size="0.0764 0.0774 0.0632"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <visual>
      <origin xyz="-0.0000 -0.0048 0.3395" rpy="0 0 0"/>
      <geometry>
        <box size="0.0773 0.1067 0.0632"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <visual>
      <origin xyz="-0.0000 -0.0048 0.4007" rpy="0 0 0"/>
      <geometry>
        <box size="0.0798 0.1067 0.0632"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0003 0.0121 -0.0274" rpy="0 0 0"/>
      <geometry>
        <box size="0.1184 0.0868 0.0632"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0003 0.0074 0.0338" rpy="0 0 0"/>
      <geometry>
        <box size="0.1184 0.0962 0.0632"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0000 0.0001 0.0949" rpy="0 0 0"/>
      <geometry>
        <box size="0.0809 0.0806 0.0632"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0002 0.0001 0.1561" rpy="0 0 0"/>
      <geometry>
        <box size="0.0769 0.0775 0.0632"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0003 0.0001 0.2172" rpy="0 0 0"/>
      <geometry>
        <box size="0.0767 0.0774 0.0632"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0004 0.0001 0.2784" rpy="0 0 0"/>
      <geometry>
        <box size="0.0764 0.0774 0.0632"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.0000 -0.0048 0.3395" rpy="0 0 0"/>
      <geometry>
        <box size="0.0773 0.1067 0.0632"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.0000 -0.0048 0.4007" rpy="0 0 0"/>
      <geometry>
        <box size="0.0798 0.1067 0.0632"/>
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
      <origin xyz="0.0001 0.0900 -0.0048" rpy="0 0 0"/>
      <geometry>
        <box size="0.0795 0.0870 0.1067"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0001 0.0900 -0.0048" rpy="0 0 0"/>
      <geometry>
        <box size="0.0795 0.0870 0.1067"/>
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
      <origin xyz="-0.0001 -0.0048 0.0913" rpy="0 0 0"/>
      <geometry>
        <box size="0.0796 0.1067 0.0862"/>
      </geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin xyz="-0.0001 -0.0048 0.0913" rpy="0 0 0"/>
      <geometry>
        <box size="0.0796 0.1067 0.0862"/>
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
      <origin xyz="0.0000 0.0646 0.0027" rpy="0 0 0"/>
      <geometry>
        <box size="0.0770 0.0365 0.0825"/>
      </geometry>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0646 0.0027" rpy="0 0 0"/>
      <geometry>
        <box size="0.0770 0.0365 0.0825"/>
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
