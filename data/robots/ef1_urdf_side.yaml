# Side file of data/robots/ef1.urdf for `fgc import-urdf` (format: docs/robot-format.md,
# "Importing a URDF"): what a URDF cannot hold. Values are those of data/robots/ef1.yaml
# (provenance there: docs/ef1-facts.md §2, §3): link lengths and tip stiffness (N/m) of links
# 1-3, servo stiffness 3e4 N m/rad, passive ankle (0.001, 0.001, 0) N m/rad, the closed-form IK
# sign sets of ef1.yaml (DH convention), paper_atan bending, g = 9.8 m/s^2, the body box.
# `fgc import-urdf data/robots/ef1.urdf --stiffness data/robots/ef1_urdf_side.yaml --out X.yaml`
# gives a robot whose kinematics and FGC table equal ef1.yaml's to 1e-9
# (tests/model/test_urdf_import.cpp).
format_version: 1
name: EF-I
base_link: body
gravity_mps2: 9.8
bending_model: paper_atan
body_size_m: [0.110, 0.060, 0.020]
legs:
  - name: LF
    foot_link: LF_foot
    shoulder_link: LF_shoulder   # the chain's base frame (closed-form IK frame)
    q_nominal_rad: [0.0, 0.0, 0.0]
    closed_form_ik: [-1, 1, 1, 1, -1, 1]
    ankle_stiffness_Nm_per_rad: [0.001, 0.001, 0.0]
    joints:
      - {urdf_joint: LF_q1, name: q1, stiffness_Nm_per_rad: 3.0e4}
      - {urdf_joint: LF_q2, name: q2, stiffness_Nm_per_rad: 3.0e4}
      - {urdf_joint: LF_q3, name: q3, stiffness_Nm_per_rad: 3.0e4}
    links:   # bending at the origin of at_joint, before that joint's motion
      - {name: link1, at_joint: LF_q3, length_m: 0.060, k_x_N_per_m: 218.6, k_z_N_per_m: 401.8}
      - {name: link2, at_joint: LF_link2_tip_joint, length_m: 0.060, k_x_N_per_m: 302.7, k_z_N_per_m: 516.2}
      - {name: link3, at_joint: LF_foot_joint, length_m: 0.030, k_x_N_per_m: 881.4, k_z_N_per_m: 973.5}
  - name: RF
    foot_link: RF_foot
    shoulder_link: RF_shoulder   # the chain's base frame (closed-form IK frame)
    q_nominal_rad: [0.0, 0.0, 0.0]
    closed_form_ik: [1, -1, 1, 1, 1, -1]
    ankle_stiffness_Nm_per_rad: [0.001, 0.001, 0.0]
    joints:
      - {urdf_joint: RF_q1, name: q1, stiffness_Nm_per_rad: 3.0e4}
      - {urdf_joint: RF_q2, name: q2, stiffness_Nm_per_rad: 3.0e4}
      - {urdf_joint: RF_q3, name: q3, stiffness_Nm_per_rad: 3.0e4}
    links:   # bending at the origin of at_joint, before that joint's motion
      - {name: link1, at_joint: RF_q3, length_m: 0.060, k_x_N_per_m: 218.6, k_z_N_per_m: 401.8}
      - {name: link2, at_joint: RF_link2_tip_joint, length_m: 0.060, k_x_N_per_m: 302.7, k_z_N_per_m: 516.2}
      - {name: link3, at_joint: RF_foot_joint, length_m: 0.030, k_x_N_per_m: 881.4, k_z_N_per_m: 973.5}
  - name: LH
    foot_link: LH_foot
    shoulder_link: LH_shoulder   # the chain's base frame (closed-form IK frame)
    q_nominal_rad: [0.0, 0.0, 0.0]
    closed_form_ik: [-1, 1, 1, 1, 1, -1]
    ankle_stiffness_Nm_per_rad: [0.001, 0.001, 0.0]
    joints:
      - {urdf_joint: LH_q1, name: q1, stiffness_Nm_per_rad: 3.0e4}
      - {urdf_joint: LH_q2, name: q2, stiffness_Nm_per_rad: 3.0e4}
      - {urdf_joint: LH_q3, name: q3, stiffness_Nm_per_rad: 3.0e4}
    links:   # bending at the origin of at_joint, before that joint's motion
      - {name: link1, at_joint: LH_q3, length_m: 0.060, k_x_N_per_m: 218.6, k_z_N_per_m: 401.8}
      - {name: link2, at_joint: LH_link2_tip_joint, length_m: 0.060, k_x_N_per_m: 302.7, k_z_N_per_m: 516.2}
      - {name: link3, at_joint: LH_foot_joint, length_m: 0.030, k_x_N_per_m: 881.4, k_z_N_per_m: 973.5}
  - name: RH
    foot_link: RH_foot
    shoulder_link: RH_shoulder   # the chain's base frame (closed-form IK frame)
    q_nominal_rad: [0.0, 0.0, 0.0]
    closed_form_ik: [1, -1, 1, 1, -1, 1]
    ankle_stiffness_Nm_per_rad: [0.001, 0.001, 0.0]
    joints:
      - {urdf_joint: RH_q1, name: q1, stiffness_Nm_per_rad: 3.0e4}
      - {urdf_joint: RH_q2, name: q2, stiffness_Nm_per_rad: 3.0e4}
      - {urdf_joint: RH_q3, name: q3, stiffness_Nm_per_rad: 3.0e4}
    links:   # bending at the origin of at_joint, before that joint's motion
      - {name: link1, at_joint: RH_q3, length_m: 0.060, k_x_N_per_m: 218.6, k_z_N_per_m: 401.8}
      - {name: link2, at_joint: RH_link2_tip_joint, length_m: 0.060, k_x_N_per_m: 302.7, k_z_N_per_m: 516.2}
      - {name: link3, at_joint: RH_foot_joint, length_m: 0.030, k_x_N_per_m: 881.4, k_z_N_per_m: 973.5}
