<?xml version="1.0"?>
<robot name="anmrehab_right_arm">
  <link name="base">
    <visual name="torso">
      <origin xyz="-0.08 0 -0.215" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.09" length="0.47" />
      </geometry>
    </visual>
    <collision name="torso">
      <origin xyz="-0.08 0 -0.215" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.09" length="0.47" />
      </geometry>
    </collision>
  </link>
  <link name="girdle">
    <visual name="girdle">
      <origin xyz="0 -0.09 0" rpy="1.57079632679 -0 0" />
      <geometry>
        <cylinder radius="0.03" length="0.18" />
      </geometry>
    </visual>
    <collision name="girdle">
      <origin xyz="0 -0.09 0" rpy="1.57079632679 -0 0" />
      <geometry>
        <cylinder radius="0.03" length="0.18" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.09 0" rpy="-1.57079632679 0 0" />
      <mass value="0.622035345411" />
      <inertia ixx="0.00267446924193" iyy="0.00267446924193" izz="0.000269737145237" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="shrug" type="revolute">
    <parent link="base" />
    <child link="girdle" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-1 0 0" />
    <limit lower="-0.0872664625997" upper="0.610865238198" effort="50" velocity="0.523598775598" />
  </joint>
  <link name="upper_arm__swing">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.001" />
      <inertia ixx="1e-07" iyy="1e-07" izz="1e-07" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="swing" type="revolute">
    <parent link="girdle" />
    <child link="upper_arm__swing" />
    <origin xyz="0 -0.18 0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.436332312999" upper="1.4835298642" effort="50" velocity="0.523598775598" />
  </joint>
  <link name="upper_arm__side_lift">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.001" />
      <inertia ixx="1e-07" iyy="1e-07" izz="1e-07" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="side_lift" type="revolute">
    <parent link="upper_arm__swing" />
    <child link="upper_arm__side_lift" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-1 0 0" />
    <limit lower="-0.0872664625997" upper="1.4835298642" effort="50" velocity="0.523598775598" />
  </joint>
  <link name="upper_arm">
    <visual name="upper_arm">
      <origin xyz="0 0 -0.15" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.045" length="0.3" />
      </geometry>
    </visual>
    <collision name="upper_arm">
      <origin xyz="0 0 -0.15" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.045" length="0.3" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 -0 0" />
      <mass value="2.29022104447" />
      <inertia ixx="0.0261099512951" iyy="0.0261099512951" izz="0.00224155384727" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="up_lift" type="revolute">
    <parent link="upper_arm__side_lift" />
    <child link="upper_arm" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="-0.436332312999" upper="1.4835298642" effort="50" velocity="0.523598775598" />
  </joint>
  <link name="forearm">
    <visual name="forearm">
      <origin xyz="0 0 -0.13" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.035" length="0.26" />
      </geometry>
    </visual>
    <collision name="forearm">
      <origin xyz="0 0 -0.13" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.035" length="0.26" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 -0 0" />
      <mass value="1.1801916402" />
      <inertia ixx="0.00967914290045" iyy="0.00967914290045" izz="0.000700867068068" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm" />
    <child link="forearm" />
    <origin xyz="0 0 -0.3" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="0.0872664625997" upper="2.35619449019" effort="50" velocity="0.523598775598" />
  </joint>
  <link name="hand">
    <visual name="hand">
      <origin xyz="0 0 -0.05" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.03" length="0.1" />
      </geometry>
    </visual>
    <collision name="hand">
      <origin xyz="0 0 -0.05" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.03" length="0.1" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 -0 0" />
      <mass value="0.395840674352" />
      <inertia ixx="0.000749929582338" iyy="0.000749929582338" izz="0.000167949543261" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="forearm" />
    <child link="hand" />
    <origin xyz="0 0 -0.26" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-1.2217304764" upper="1.3962634016" effort="50" velocity="0.523598775598" />
  </joint>
  <link name="fingers">
    <visual name="fingers">
      <origin xyz="0 0 -0.04" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.012" length="0.08" />
      </geometry>
    </visual>
    <collision name="fingers">
      <origin xyz="0 0 -0.04" rpy="3.14159265359 -0 0" />
      <geometry>
        <cylinder radius="0.012" length="0.08" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 -0 0" />
      <mass value="0.0434293768432" />
      <inertia ixx="3.52086783554e-05" iyy="3.52086783554e-05" izz="3.02268462829e-06" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="fingers" type="revolute">
    <parent link="hand" />
    <child link="fingers" />
    <origin xyz="0 0 -0.1" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079632679" effort="50" velocity="0.523598775598" />
  </joint>
  <link name="fingertip" />
  <joint name="fingertip_site" type="fixed">
    <parent link="fingers" />
    <child link="fingertip" />
    <origin xyz="0 0 -0.08" rpy="0 0 0" />
  </joint>
</robot>
