<?xml version="1.0"?>
<!--
  EF-I (FGC paper) as a URDF, for `fgc import-urdf` with data/robots/ef1_urdf_side.yaml.
  Provenance: built from the modified-DH chains of data/robots/ef1.yaml (docs/ef1-facts.md §2),
  one URDF joint per DH motion, each origin the exact product of the DH elementary transforms
  between two motions (RotX(alpha) TransX(a) RotZ(theta) TransZ(d), Craig), written as
  xyz + rpy with R = Rz(yaw) Ry(pitch) Rx(roll):
    X_shoulder_joint (fixed) body -> X_shoulder: xyz = ef1.yaml body_p_shoulder_m
    X_q1 (revolute, z)  RotZ(o1) RotX(pi/2)          -> rpy (pi/2, 0, o1), o1 = +pi/2 (LF, LH), -pi/2 (RF, RH)
    X_q2 (revolute, z)  RotX(-pi/2)                  -> rpy (-pi/2, 0, 0)
    X_q3 (revolute, z)  TransX(0.060) RotZ(o4)       -> xyz (0.060, 0, 0), rpy (0, 0, o4),
                                                        o4 = -pi/2 (LF, RH), +pi/2 (RF, LH)
    X_link2_tip_joint (fixed) RotX(-pi/2) TransX(0.060) RotZ(pi/2) -> xyz (0.060, 0, 0), rpy (-pi/2, pi/2, 0)
    X_foot_joint (fixed) RotX(-pi/2) TransX(0.030)    -> xyz (0.030, 0, 0), rpy (-pi/2, 0, 0)
  The links' bending sits at the origins of X_q3 (link 1), X_link2_tip_joint (link 2) and X_foot_joint
  (link 3), where ef1.yaml's deflection elements are; the side file says so (at_joint).
  Mass: all 0.487 kg on the body at its centre (ef1.yaml: mass_kg, body_p_com_m = 0); the
  inertia is that of a uniform 110 x 60 x 20 mm box (URDF needs one; fgc does not use it).
  Joint limits +-pi as ef1.yaml's defaults; effort and velocity are not known (0, unused).
-->
<robot name="EF-I">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.487"/>
      <inertia ixx="0.000162333333" ixy="0" ixz="0" iyy="0.000507291667" iyz="0" izz="0.000637158333"/>
    </inertial>
  </link>
  <!-- LF -->
  <link name="LF_shoulder"/>
  <link name="LF_q1_link"/>
  <link name="LF_q2_link"/>
  <link name="LF_q3_link"/>
  <link name="LF_link2_tip"/>
  <link name="LF_foot"/>
  <joint name="LF_shoulder_joint" type="fixed">
    <parent link="body"/>
    <child link="LF_shoulder"/>
    <origin xyz="0.055 0.03 0" rpy="0 0 0"/>
  </joint>
  <joint name="LF_q1" type="revolute">
    <parent link="LF_shoulder"/>
    <child link="LF_q1_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="LF_q2" type="revolute">
    <parent link="LF_q1_link"/>
    <child link="LF_q2_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="LF_q3" type="revolute">
    <parent link="LF_q2_link"/>
    <child link="LF_q3_link"/>
    <origin xyz="0.060 0 0" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="LF_link2_tip_joint" type="fixed">
    <parent link="LF_q3_link"/>
    <child link="LF_link2_tip"/>
    <origin xyz="0.060 0 0" rpy="-1.5707963267948966 1.5707963267948966 0"/>
  </joint>
  <joint name="LF_foot_joint" type="fixed">
    <parent link="LF_link2_tip"/>
    <child link="LF_foot"/>
    <origin xyz="0.030 0 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <!-- RF -->
  <link name="RF_shoulder"/>
  <link name="RF_q1_link"/>
  <link name="RF_q2_link"/>
  <link name="RF_q3_link"/>
  <link name="RF_link2_tip"/>
  <link name="RF_foot"/>
  <joint name="RF_shoulder_joint" type="fixed">
    <parent link="body"/>
    <child link="RF_shoulder"/>
    <origin xyz="0.055 -0.03 0" rpy="0 0 0"/>
  </joint>
  <joint name="RF_q1" type="revolute">
    <parent link="RF_shoulder"/>
    <child link="RF_q1_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="RF_q2" type="revolute">
    <parent link="RF_q1_link"/>
    <child link="RF_q2_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="RF_q3" type="revolute">
    <parent link="RF_q2_link"/>
    <child link="RF_q3_link"/>
    <origin xyz="0.060 0 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="RF_link2_tip_joint" type="fixed">
    <parent link="RF_q3_link"/>
    <child link="RF_link2_tip"/>
    <origin xyz="0.060 0 0" rpy="-1.5707963267948966 1.5707963267948966 0"/>
  </joint>
  <joint name="RF_foot_joint" type="fixed">
    <parent link="RF_link2_tip"/>
    <child link="RF_foot"/>
    <origin xyz="0.030 0 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <!-- LH -->
  <link name="LH_shoulder"/>
  <link name="LH_q1_link"/>
  <link name="LH_q2_link"/>
  <link name="LH_q3_link"/>
  <link name="LH_link2_tip"/>
  <link name="LH_foot"/>
  <joint name="LH_shoulder_joint" type="fixed">
    <parent link="body"/>
    <child link="LH_shoulder"/>
    <origin xyz="-0.055 0.03 0" rpy="0 0 0"/>
  </joint>
  <joint name="LH_q1" type="revolute">
    <parent link="LH_shoulder"/>
    <child link="LH_q1_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="LH_q2" type="revolute">
    <parent link="LH_q1_link"/>
    <child link="LH_q2_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="LH_q3" type="revolute">
    <parent link="LH_q2_link"/>
    <child link="LH_q3_link"/>
    <origin xyz="0.060 0 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="LH_link2_tip_joint" type="fixed">
    <parent link="LH_q3_link"/>
    <child link="LH_link2_tip"/>
    <origin xyz="0.060 0 0" rpy="-1.5707963267948966 1.5707963267948966 0"/>
  </joint>
  <joint name="LH_foot_joint" type="fixed">
    <parent link="LH_link2_tip"/>
    <child link="LH_foot"/>
    <origin xyz="0.030 0 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <!-- RH -->
  <link name="RH_shoulder"/>
  <link name="RH_q1_link"/>
  <link name="RH_q2_link"/>
  <link name="RH_q3_link"/>
  <link name="RH_link2_tip"/>
  <link name="RH_foot"/>
  <joint name="RH_shoulder_joint" type="fixed">
    <parent link="body"/>
    <child link="RH_shoulder"/>
    <origin xyz="-0.055 -0.03 0" rpy="0 0 0"/>
  </joint>
  <joint name="RH_q1" type="revolute">
    <parent link="RH_shoulder"/>
    <child link="RH_q1_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="RH_q2" type="revolute">
    <parent link="RH_q1_link"/>
    <child link="RH_q2_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="RH_q3" type="revolute">
    <parent link="RH_q2_link"/>
    <child link="RH_q3_link"/>
    <origin xyz="0.060 0 0" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="0"/>
  </joint>
  <joint name="RH_link2_tip_joint" type="fixed">
    <parent link="RH_q3_link"/>
    <child link="RH_link2_tip"/>
    <origin xyz="0.060 0 0" rpy="-1.5707963267948966 1.5707963267948966 0"/>
  </joint>
  <joint name="RH_foot_joint" type="fixed">
    <parent link="RH_link2_tip"/>
    <child link="RH_foot"/>
    <origin xyz="0.030 0 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
</robot>
