<?xml version="1.0"?>
<!--
  Hexplorer: six-legged axi-symmetric walking robot (S. J. Cutler, U. Waterloo, 2006).
  The one robot description: kinematics, simulation and rendering all load this file
  through hexplorer::description::load_robot_model (src/description/robot_description.cpp).
  Format and every number explained in docs/robot-description.md.

  Masses: every link's <inertial> is complete. The lead screws (0.12 kg each: motor,
  screw and nut) are point masses in the hip links and shanks, half at each end; those
  links' numbers are the sums (parallel-axis theorem) in shortest round-trip form, hence
  the long decimals. 8.94 kg in all (docs/robot-description.md, "Masses").

  Axes: URDF is z-up. Thesis axes (x radial, y up, z = x × y) map to URDF as
  X = x, Y = -z, Z = y; a rotation about thesis +y by θ is a URDF yaw +θ.
  Units: SI (m, kg, rad, s, N, N m).

  The standard part below is the serial modelling chain of each leg
  (hip θ3 → θ1 → θ2 − θ1 → foot spring). The parallel closure URDF cannot express
  (lead screws L1, L2 and their pivots f, h; thesis Fig. 4.4) lives in the
  <hexplorer:mechanism> element at the end, which is the source of truth for R1..R7
  and the screw limits. Joint origins that repeat R1, R2, R6, R7 are checked against it
  at load; a file where they disagree is rejected.
  δ_i (the leg's angle about the body axis) lives in one place per leg: the yaw of the
  origin of joint leg{i}_hip; its xyz must be ρ (cos δ_i, sin δ_i, 0).
-->
<robot name="hexplorer">
  <material name="aluminium">
    <color rgba="0.75 0.76 0.78 1"/>
  </material>
  <material name="steel">
    <color rgba="0.45 0.47 0.50 1"/>
  </material>
  <material name="rubber">
    <color rgba="0.10 0.10 0.10 1"/>
  </material>
  <!-- Body: two aluminium rings (annuli 0.15-0.20 m, 0.8 kg each) at Z = ±0.045 m, six
       hip motors with gearboxes (0.15 kg each, at 0.8 ρ) and the electronics (0.5 kg box
       0.12 x 0.12 x 0.05 m) at the centre: 3.0 kg. The origin is the body frame {B}, at
       the height of the leg frames (the screws' fixed ends f, h). Visual/collision
       geometry is cosmetic: ρ and the ring dimensions the code uses are in the extension. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0392" ixy="0" ixz="0" iyy="0.0392" iyz="0" izz="0.0646"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.2" length="0.006"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.2" length="0.006"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.2" length="0.096"/>
      </geometry>
    </collision>
  </link>
  <!-- ============================== leg 1 ============================== -->
  <!-- Hip θ3 (thesis §2.1): leg frame {L1} on the hip axis, δ_1 = 0. -->
  <joint name="leg1_hip" type="revolute">
    <parent link="base_link"/>
    <child link="leg1_hip_link"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.5235987756" effort="15" velocity="0.8"/>
  </joint>
  <!-- Hip axle, leg bracket carrying the screw pivots f, h and the R1 pivot (R7, R6)
       (0.25 kg), and half of each lead screw: 0.06 kg at f = (R3, 0, 0), 0.06 kg at h = (R4, 0, 0). -->
  <link name="leg1_hip_link">
    <inertial>
      <origin xyz="0.06475675675675677 0 0.013175675675675673" rpy="0 0 0"/>
      <mass value="0.37"/>
      <inertia ixx="0.00025863108108108103" ixy="0" ixz="0.0003947091891891892" iyy="0.002767905589189189" iyz="0" izz="0.002518074508108108"/>
    </inertial>
    <visual>
      <origin xyz="0.085 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.01" length="0.31"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.006" length="0.11"/>
      </geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- θ1: the fixed-length R1 link about the pivot (v, w) = (R7, R6); positive turns v toward w. -->
  <joint name="leg1_theta1" type="revolute">
    <parent link="leg1_hip_link"/>
    <child link="leg1_thigh"/>
    <origin xyz="-0.109 0 0.053" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.2" effort="0" velocity="10"/>
  </joint>
  <link name="leg1_thigh">
    <inertial>
      <origin xyz="0.086 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="4.8e-06" ixy="0" ixz="0" iyy="0.0003722" iyz="0" izz="0.0003722"/>
    </inertial>
    <visual>
      <origin xyz="0.086 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.172"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Coupler midpoint m, R1 from the pivot. Joint value = θ2 − θ1 (θ2 is absolute). -->
  <joint name="leg1_theta2" type="revolute">
    <parent link="leg1_thigh"/>
    <child link="leg1_shank"/>
    <origin xyz="0.222 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.8" effort="0" velocity="10"/>
  </joint>
  <!-- Coupler c-e (R5, along X) and the foot strut (R2, along -Z) (0.30 kg), and the other
       half of each lead screw: 0.06 kg at c = (-R5/2, 0, 0), 0.06 kg at e = (R5/2, 0, 0). -->
  <link name="leg1_shank">
    <inertial>
      <origin xyz="0 0 -0.06021428571428571" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.0032221277142857148" ixy="0" ixz="-5.421010862427522e-20" iyy="0.004708797714285715" iyz="0" izz="0.00149787"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.22"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1405" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.009" length="0.281"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Spring-loaded foot (Fig. 2.5): q = 0 fully compressed (the kinematic foot point,
       R2 below m), q = travel fully extended (unloaded). -->
  <joint name="leg1_foot_spring" type="prismatic">
    <parent link="leg1_shank"/>
    <child link="leg1_foot"/>
    <origin xyz="0 0 -0.276" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.01" effort="0" velocity="1"/>
    <dynamics damping="20"/>
  </joint>
  <link name="leg1_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
      <material name="rubber"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
    </collision>
  </link>
  <!-- ============================== leg 2 ============================== -->
  <!-- Hip θ3 (thesis §2.1): leg frame {L2} on the hip axis, δ_2 = -1π/3. -->
  <joint name="leg2_hip" type="revolute">
    <parent link="base_link"/>
    <child link="leg2_hip_link"/>
    <origin xyz="0.09 -0.155884572681 0" rpy="0 0 -1.0471975512"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.5235987756" effort="15" velocity="0.8"/>
  </joint>
  <!-- Hip axle, leg bracket carrying the screw pivots f, h and the R1 pivot (R7, R6)
       (0.25 kg), and half of each lead screw: 0.06 kg at f = (R3, 0, 0), 0.06 kg at h = (R4, 0, 0). -->
  <link name="leg2_hip_link">
    <inertial>
      <origin xyz="0.06475675675675677 0 0.013175675675675673" rpy="0 0 0"/>
      <mass value="0.37"/>
      <inertia ixx="0.00025863108108108103" ixy="0" ixz="0.0003947091891891892" iyy="0.002767905589189189" iyz="0" izz="0.002518074508108108"/>
    </inertial>
    <visual>
      <origin xyz="0.085 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.01" length="0.31"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.006" length="0.11"/>
      </geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- θ1: the fixed-length R1 link about the pivot (v, w) = (R7, R6); positive turns v toward w. -->
  <joint name="leg2_theta1" type="revolute">
    <parent link="leg2_hip_link"/>
    <child link="leg2_thigh"/>
    <origin xyz="-0.109 0 0.053" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.2" effort="0" velocity="10"/>
  </joint>
  <link name="leg2_thigh">
    <inertial>
      <origin xyz="0.086 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="4.8e-06" ixy="0" ixz="0" iyy="0.0003722" iyz="0" izz="0.0003722"/>
    </inertial>
    <visual>
      <origin xyz="0.086 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.172"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Coupler midpoint m, R1 from the pivot. Joint value = θ2 − θ1 (θ2 is absolute). -->
  <joint name="leg2_theta2" type="revolute">
    <parent link="leg2_thigh"/>
    <child link="leg2_shank"/>
    <origin xyz="0.222 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.8" effort="0" velocity="10"/>
  </joint>
  <!-- Coupler c-e (R5, along X) and the foot strut (R2, along -Z) (0.30 kg), and the other
       half of each lead screw: 0.06 kg at c = (-R5/2, 0, 0), 0.06 kg at e = (R5/2, 0, 0). -->
  <link name="leg2_shank">
    <inertial>
      <origin xyz="0 0 -0.06021428571428571" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.0032221277142857148" ixy="0" ixz="-5.421010862427522e-20" iyy="0.004708797714285715" iyz="0" izz="0.00149787"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.22"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1405" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.009" length="0.281"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Spring-loaded foot (Fig. 2.5): q = 0 fully compressed (the kinematic foot point,
       R2 below m), q = travel fully extended (unloaded). -->
  <joint name="leg2_foot_spring" type="prismatic">
    <parent link="leg2_shank"/>
    <child link="leg2_foot"/>
    <origin xyz="0 0 -0.276" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.01" effort="0" velocity="1"/>
    <dynamics damping="20"/>
  </joint>
  <link name="leg2_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
      <material name="rubber"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
    </collision>
  </link>
  <!-- ============================== leg 3 ============================== -->
  <!-- Hip θ3 (thesis §2.1): leg frame {L3} on the hip axis, δ_3 = -2π/3. -->
  <joint name="leg3_hip" type="revolute">
    <parent link="base_link"/>
    <child link="leg3_hip_link"/>
    <origin xyz="-0.09 -0.155884572681 0" rpy="0 0 -2.09439510239"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.5235987756" effort="15" velocity="0.8"/>
  </joint>
  <!-- Hip axle, leg bracket carrying the screw pivots f, h and the R1 pivot (R7, R6)
       (0.25 kg), and half of each lead screw: 0.06 kg at f = (R3, 0, 0), 0.06 kg at h = (R4, 0, 0). -->
  <link name="leg3_hip_link">
    <inertial>
      <origin xyz="0.06475675675675677 0 0.013175675675675673" rpy="0 0 0"/>
      <mass value="0.37"/>
      <inertia ixx="0.00025863108108108103" ixy="0" ixz="0.0003947091891891892" iyy="0.002767905589189189" iyz="0" izz="0.002518074508108108"/>
    </inertial>
    <visual>
      <origin xyz="0.085 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.01" length="0.31"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.006" length="0.11"/>
      </geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- θ1: the fixed-length R1 link about the pivot (v, w) = (R7, R6); positive turns v toward w. -->
  <joint name="leg3_theta1" type="revolute">
    <parent link="leg3_hip_link"/>
    <child link="leg3_thigh"/>
    <origin xyz="-0.109 0 0.053" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.2" effort="0" velocity="10"/>
  </joint>
  <link name="leg3_thigh">
    <inertial>
      <origin xyz="0.086 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="4.8e-06" ixy="0" ixz="0" iyy="0.0003722" iyz="0" izz="0.0003722"/>
    </inertial>
    <visual>
      <origin xyz="0.086 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.172"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Coupler midpoint m, R1 from the pivot. Joint value = θ2 − θ1 (θ2 is absolute). -->
  <joint name="leg3_theta2" type="revolute">
    <parent link="leg3_thigh"/>
    <child link="leg3_shank"/>
    <origin xyz="0.222 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.8" effort="0" velocity="10"/>
  </joint>
  <!-- Coupler c-e (R5, along X) and the foot strut (R2, along -Z) (0.30 kg), and the other
       half of each lead screw: 0.06 kg at c = (-R5/2, 0, 0), 0.06 kg at e = (R5/2, 0, 0). -->
  <link name="leg3_shank">
    <inertial>
      <origin xyz="0 0 -0.06021428571428571" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.0032221277142857148" ixy="0" ixz="-5.421010862427522e-20" iyy="0.004708797714285715" iyz="0" izz="0.00149787"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.22"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1405" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.009" length="0.281"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Spring-loaded foot (Fig. 2.5): q = 0 fully compressed (the kinematic foot point,
       R2 below m), q = travel fully extended (unloaded). -->
  <joint name="leg3_foot_spring" type="prismatic">
    <parent link="leg3_shank"/>
    <child link="leg3_foot"/>
    <origin xyz="0 0 -0.276" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.01" effort="0" velocity="1"/>
    <dynamics damping="20"/>
  </joint>
  <link name="leg3_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
      <material name="rubber"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
    </collision>
  </link>
  <!-- ============================== leg 4 ============================== -->
  <!-- Hip θ3 (thesis §2.1): leg frame {L4} on the hip axis, δ_4 = -3π/3. -->
  <joint name="leg4_hip" type="revolute">
    <parent link="base_link"/>
    <child link="leg4_hip_link"/>
    <origin xyz="-0.18 0 0" rpy="0 0 -3.14159265359"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.5235987756" effort="15" velocity="0.8"/>
  </joint>
  <!-- Hip axle, leg bracket carrying the screw pivots f, h and the R1 pivot (R7, R6)
       (0.25 kg), and half of each lead screw: 0.06 kg at f = (R3, 0, 0), 0.06 kg at h = (R4, 0, 0). -->
  <link name="leg4_hip_link">
    <inertial>
      <origin xyz="0.06475675675675677 0 0.013175675675675673" rpy="0 0 0"/>
      <mass value="0.37"/>
      <inertia ixx="0.00025863108108108103" ixy="0" ixz="0.0003947091891891892" iyy="0.002767905589189189" iyz="0" izz="0.002518074508108108"/>
    </inertial>
    <visual>
      <origin xyz="0.085 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.01" length="0.31"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.006" length="0.11"/>
      </geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- θ1: the fixed-length R1 link about the pivot (v, w) = (R7, R6); positive turns v toward w. -->
  <joint name="leg4_theta1" type="revolute">
    <parent link="leg4_hip_link"/>
    <child link="leg4_thigh"/>
    <origin xyz="-0.109 0 0.053" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.2" effort="0" velocity="10"/>
  </joint>
  <link name="leg4_thigh">
    <inertial>
      <origin xyz="0.086 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="4.8e-06" ixy="0" ixz="0" iyy="0.0003722" iyz="0" izz="0.0003722"/>
    </inertial>
    <visual>
      <origin xyz="0.086 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.172"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Coupler midpoint m, R1 from the pivot. Joint value = θ2 − θ1 (θ2 is absolute). -->
  <joint name="leg4_theta2" type="revolute">
    <parent link="leg4_thigh"/>
    <child link="leg4_shank"/>
    <origin xyz="0.222 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.8" effort="0" velocity="10"/>
  </joint>
  <!-- Coupler c-e (R5, along X) and the foot strut (R2, along -Z) (0.30 kg), and the other
       half of each lead screw: 0.06 kg at c = (-R5/2, 0, 0), 0.06 kg at e = (R5/2, 0, 0). -->
  <link name="leg4_shank">
    <inertial>
      <origin xyz="0 0 -0.06021428571428571" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.0032221277142857148" ixy="0" ixz="-5.421010862427522e-20" iyy="0.004708797714285715" iyz="0" izz="0.00149787"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.22"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1405" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.009" length="0.281"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Spring-loaded foot (Fig. 2.5): q = 0 fully compressed (the kinematic foot point,
       R2 below m), q = travel fully extended (unloaded). -->
  <joint name="leg4_foot_spring" type="prismatic">
    <parent link="leg4_shank"/>
    <child link="leg4_foot"/>
    <origin xyz="0 0 -0.276" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.01" effort="0" velocity="1"/>
    <dynamics damping="20"/>
  </joint>
  <link name="leg4_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
      <material name="rubber"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
    </collision>
  </link>
  <!-- ============================== leg 5 ============================== -->
  <!-- Hip θ3 (thesis §2.1): leg frame {L5} on the hip axis, δ_5 = -4π/3. -->
  <joint name="leg5_hip" type="revolute">
    <parent link="base_link"/>
    <child link="leg5_hip_link"/>
    <origin xyz="-0.09 0.155884572681 0" rpy="0 0 -4.18879020479"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.5235987756" effort="15" velocity="0.8"/>
  </joint>
  <!-- Hip axle, leg bracket carrying the screw pivots f, h and the R1 pivot (R7, R6)
       (0.25 kg), and half of each lead screw: 0.06 kg at f = (R3, 0, 0), 0.06 kg at h = (R4, 0, 0). -->
  <link name="leg5_hip_link">
    <inertial>
      <origin xyz="0.06475675675675677 0 0.013175675675675673" rpy="0 0 0"/>
      <mass value="0.37"/>
      <inertia ixx="0.00025863108108108103" ixy="0" ixz="0.0003947091891891892" iyy="0.002767905589189189" iyz="0" izz="0.002518074508108108"/>
    </inertial>
    <visual>
      <origin xyz="0.085 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.01" length="0.31"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.006" length="0.11"/>
      </geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- θ1: the fixed-length R1 link about the pivot (v, w) = (R7, R6); positive turns v toward w. -->
  <joint name="leg5_theta1" type="revolute">
    <parent link="leg5_hip_link"/>
    <child link="leg5_thigh"/>
    <origin xyz="-0.109 0 0.053" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.2" effort="0" velocity="10"/>
  </joint>
  <link name="leg5_thigh">
    <inertial>
      <origin xyz="0.086 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="4.8e-06" ixy="0" ixz="0" iyy="0.0003722" iyz="0" izz="0.0003722"/>
    </inertial>
    <visual>
      <origin xyz="0.086 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.172"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Coupler midpoint m, R1 from the pivot. Joint value = θ2 − θ1 (θ2 is absolute). -->
  <joint name="leg5_theta2" type="revolute">
    <parent link="leg5_thigh"/>
    <child link="leg5_shank"/>
    <origin xyz="0.222 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.8" effort="0" velocity="10"/>
  </joint>
  <!-- Coupler c-e (R5, along X) and the foot strut (R2, along -Z) (0.30 kg), and the other
       half of each lead screw: 0.06 kg at c = (-R5/2, 0, 0), 0.06 kg at e = (R5/2, 0, 0). -->
  <link name="leg5_shank">
    <inertial>
      <origin xyz="0 0 -0.06021428571428571" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.0032221277142857148" ixy="0" ixz="-5.421010862427522e-20" iyy="0.004708797714285715" iyz="0" izz="0.00149787"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.22"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1405" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.009" length="0.281"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Spring-loaded foot (Fig. 2.5): q = 0 fully compressed (the kinematic foot point,
       R2 below m), q = travel fully extended (unloaded). -->
  <joint name="leg5_foot_spring" type="prismatic">
    <parent link="leg5_shank"/>
    <child link="leg5_foot"/>
    <origin xyz="0 0 -0.276" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.01" effort="0" velocity="1"/>
    <dynamics damping="20"/>
  </joint>
  <link name="leg5_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
      <material name="rubber"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
    </collision>
  </link>
  <!-- ============================== leg 6 ============================== -->
  <!-- Hip θ3 (thesis §2.1): leg frame {L6} on the hip axis, δ_6 = -5π/3. -->
  <joint name="leg6_hip" type="revolute">
    <parent link="base_link"/>
    <child link="leg6_hip_link"/>
    <origin xyz="0.09 0.155884572681 0" rpy="0 0 -5.23598775598"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.5235987756" effort="15" velocity="0.8"/>
  </joint>
  <!-- Hip axle, leg bracket carrying the screw pivots f, h and the R1 pivot (R7, R6)
       (0.25 kg), and half of each lead screw: 0.06 kg at f = (R3, 0, 0), 0.06 kg at h = (R4, 0, 0). -->
  <link name="leg6_hip_link">
    <inertial>
      <origin xyz="0.06475675675675677 0 0.013175675675675673" rpy="0 0 0"/>
      <mass value="0.37"/>
      <inertia ixx="0.00025863108108108103" ixy="0" ixz="0.0003947091891891892" iyy="0.002767905589189189" iyz="0" izz="0.002518074508108108"/>
    </inertial>
    <visual>
      <origin xyz="0.085 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.01" length="0.31"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.006" length="0.11"/>
      </geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- θ1: the fixed-length R1 link about the pivot (v, w) = (R7, R6); positive turns v toward w. -->
  <joint name="leg6_theta1" type="revolute">
    <parent link="leg6_hip_link"/>
    <child link="leg6_thigh"/>
    <origin xyz="-0.109 0 0.053" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.2" effort="0" velocity="10"/>
  </joint>
  <link name="leg6_thigh">
    <inertial>
      <origin xyz="0.086 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="4.8e-06" ixy="0" ixz="0" iyy="0.0003722" iyz="0" izz="0.0003722"/>
    </inertial>
    <visual>
      <origin xyz="0.086 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.172"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Coupler midpoint m, R1 from the pivot. Joint value = θ2 − θ1 (θ2 is absolute). -->
  <joint name="leg6_theta2" type="revolute">
    <parent link="leg6_thigh"/>
    <child link="leg6_shank"/>
    <origin xyz="0.222 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="0.8" effort="0" velocity="10"/>
  </joint>
  <!-- Coupler c-e (R5, along X) and the foot strut (R2, along -Z) (0.30 kg), and the other
       half of each lead screw: 0.06 kg at c = (-R5/2, 0, 0), 0.06 kg at e = (R5/2, 0, 0). -->
  <link name="leg6_shank">
    <inertial>
      <origin xyz="0 0 -0.06021428571428571" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.0032221277142857148" ixy="0" ixz="-5.421010862427522e-20" iyy="0.004708797714285715" iyz="0" izz="0.00149787"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
      <geometry>
        <cylinder radius="0.008" length="0.22"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1405" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.009" length="0.281"/>
      </geometry>
      <material name="aluminium"/>
    </visual>
  </link>
  <!-- Spring-loaded foot (Fig. 2.5): q = 0 fully compressed (the kinematic foot point,
       R2 below m), q = travel fully extended (unloaded). -->
  <joint name="leg6_foot_spring" type="prismatic">
    <parent link="leg6_shank"/>
    <child link="leg6_foot"/>
    <origin xyz="0 0 -0.276" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.01" effort="0" velocity="1"/>
    <dynamics damping="20"/>
  </joint>
  <link name="leg6_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
      <material name="rubber"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.015"/>
      </geometry>
    </collision>
  </link>
  <!-- ==================================================================================
       The parallel closure (thesis §2.1, §4.1, Fig. 4.4) and the drives: see
       docs/robot-description.md. <leg_defaults> applies to every leg; a <leg> may
       override any attribute of any child element (calibration writes per-leg values).
       ================================================================================== -->
  <hexplorer:mechanism xmlns:hexplorer="https://hexplorer.dev/urdf" version="1">
    <body rho="0.18" ring_radius="0.2" ring_separation="0.09"/>
    <gait u_max="0.05"/>
    <leg_defaults>
      <rpr R1="0.222" R2="0.276" R3="0.075" R4="0.157" R5="0.183" R6="0.053" R7="-0.109"/>
      <screw name="L1" min="0.059" max="0.102" mm_per_count="0.0011" max_speed="0.08" max_force="400" backlash="0" back_drivable="false"/>
      <screw name="L2" min="0.048" max="0.091" mm_per_count="0.0011" max_speed="0.08" max_force="400" backlash="0" back_drivable="false"/>
      <hip rad_per_count="0.0031" backlash="0.01" back_drivable="false"/>
      <encoder counts_per_rev="2048"/>
      <foot stiffness="2500" preload="5"/>
    </leg_defaults>
    <leg index="1" hip_joint="leg1_hip"/>
    <leg index="2" hip_joint="leg2_hip"/>
    <leg index="3" hip_joint="leg3_hip"/>
    <leg index="4" hip_joint="leg4_hip"/>
    <leg index="5" hip_joint="leg5_hip"/>
    <leg index="6" hip_joint="leg6_hip"/>
  </hexplorer:mechanism>
</robot>
