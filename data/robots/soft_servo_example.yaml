# Example robot with soft hobby servos (the case of most small climbing robots):
# EF-I's geometry, DH chain, mass and closed-form IK (data/robots/ef1.yaml, see its
# provenance), with servo stiffness q1 3.1, q2 4.6, q3 2.4 N m/rad (hobby servos are
# 1-10 N m/rad; EF-I's are 3e4) and every link's tip stiffness 1.5x EF-I's.
# Used by `fgc demo --robot data/robots/soft_servo_example.yaml` as the TRUE robot of
# a virtual bench test whose fit starts from data/robots/ef1.yaml; the numbers are
# chosen for that test, not measured on hardware.
format_version: 1
name: EF-I-soft-servo
mass_kg: 0.487
gravity_mps2: 9.8
body_p_com_m: [0.0, 0.0, 0.0]
bending_model: paper_atan   # or euler_bernoulli
body_size_m: [0.110, 0.060, 0.020]   # length, width, height (figures only)
legs:
  - name: LF
    body_p_shoulder_m: [0.055, 0.03, 0.0]
    q_nominal_rad: [0.0, 0.0, 0.0]
    closed_form_ik: [-1, 1, 1, 1, -1, 1]   # (fx, fy, fz, f1, f2, f0), docs/ef1-facts.md §2
    links:
      - {name: link1, length_m: 0.060, k_x_N_per_m: 327.9, k_z_N_per_m: 602.7}
      - {name: link2, length_m: 0.060, k_x_N_per_m: 454.1, k_z_N_per_m: 774.3}
      - {name: link3, length_m: 0.030, k_x_N_per_m: 1322.1, k_z_N_per_m: 1460.3}
    joints:
      - {name: q1, stiffness_Nm_per_rad: 3.1}
      - {name: q2, stiffness_Nm_per_rad: 4.6}
      - {name: q3, stiffness_Nm_per_rad: 2.4}
    ankle_stiffness_Nm_per_rad: [0.001, 0.001, 0.0]
    chain:   # modified DH: RotX(alpha) TransX(a) RotZ(theta + q) TransZ(d)
      - {type: fixed, theta_rad: 1.5707963267948966}                 # o1
      - {type: joint, joint: 0, alpha_rad: 1.5707963267948966}       # q1
      - {type: joint, joint: 1, alpha_rad: -1.5707963267948966}      # q2
      - {type: fixed, a_m: 0.060, theta_rad: -1.5707963267948966}     # link 1, o4
      - {type: deflection, link: 0}                    # link-1 bending
      - {type: joint, joint: 2}                        # q3 (knee)
      - {type: fixed, alpha_rad: -1.5707963267948966, a_m: 0.060, theta_rad: 1.5707963267948966}  # link 2
      - {type: deflection, link: 1}                    # link-2 bending
      - {type: fixed, alpha_rad: -1.5707963267948966, a_m: 0.030}    # link 3
      - {type: deflection, link: 2}                    # link-3 bending (foot)
  - name: RF
    body_p_shoulder_m: [0.055, -0.03, 0.0]
    q_nominal_rad: [0.0, 0.0, 0.0]
    closed_form_ik: [1, -1, 1, 1, 1, -1]   # docs/ef1-facts.md §2 with q1 = -q1_cpp (see top)
    links:
      - {name: link1, length_m: 0.060, k_x_N_per_m: 327.9, k_z_N_per_m: 602.7}
      - {name: link2, length_m: 0.060, k_x_N_per_m: 454.1, k_z_N_per_m: 774.3}
      - {name: link3, length_m: 0.030, k_x_N_per_m: 1322.1, k_z_N_per_m: 1460.3}
    joints:
      - {name: q1, stiffness_Nm_per_rad: 3.1}
      - {name: q2, stiffness_Nm_per_rad: 4.6}
      - {name: q3, stiffness_Nm_per_rad: 2.4}
    ankle_stiffness_Nm_per_rad: [0.001, 0.001, 0.0]
    chain:   # modified DH: RotX(alpha) TransX(a) RotZ(theta + q) TransZ(d)
      - {type: fixed, theta_rad: -1.5707963267948966}                 # o1
      - {type: joint, joint: 0, alpha_rad: 1.5707963267948966}       # q1
      - {type: joint, joint: 1, alpha_rad: -1.5707963267948966}      # q2
      - {type: fixed, a_m: 0.060, theta_rad: 1.5707963267948966}     # link 1, o4
      - {type: deflection, link: 0}                    # link-1 bending
      - {type: joint, joint: 2}                        # q3 (knee)
      - {type: fixed, alpha_rad: -1.5707963267948966, a_m: 0.060, theta_rad: 1.5707963267948966}  # link 2
      - {type: deflection, link: 1}                    # link-2 bending
      - {type: fixed, alpha_rad: -1.5707963267948966, a_m: 0.030}    # link 3
      - {type: deflection, link: 2}                    # link-3 bending (foot)
  - name: LH
    body_p_shoulder_m: [-0.055, 0.03, 0.0]
    q_nominal_rad: [0.0, 0.0, 0.0]
    closed_form_ik: [-1, 1, 1, 1, 1, -1]   # (fx, fy, fz, f1, f2, f0), docs/ef1-facts.md §2
    links:
      - {name: link1, length_m: 0.060, k_x_N_per_m: 327.9, k_z_N_per_m: 602.7}
      - {name: link2, length_m: 0.060, k_x_N_per_m: 454.1, k_z_N_per_m: 774.3}
      - {name: link3, length_m: 0.030, k_x_N_per_m: 1322.1, k_z_N_per_m: 1460.3}
    joints:
      - {name: q1, stiffness_Nm_per_rad: 3.1}
      - {name: q2, stiffness_Nm_per_rad: 4.6}
      - {name: q3, stiffness_Nm_per_rad: 2.4}
    ankle_stiffness_Nm_per_rad: [0.001, 0.001, 0.0]
    chain:   # modified DH: RotX(alpha) TransX(a) RotZ(theta + q) TransZ(d)
      - {type: fixed, theta_rad: 1.5707963267948966}                 # o1
      - {type: joint, joint: 0, alpha_rad: 1.5707963267948966}       # q1
      - {type: joint, joint: 1, alpha_rad: -1.5707963267948966}      # q2
      - {type: fixed, a_m: 0.060, theta_rad: 1.5707963267948966}     # link 1, o4
      - {type: deflection, link: 0}                    # link-1 bending
      - {type: joint, joint: 2}                        # q3 (knee)
      - {type: fixed, alpha_rad: -1.5707963267948966, a_m: 0.060, theta_rad: 1.5707963267948966}  # link 2
      - {type: deflection, link: 1}                    # link-2 bending
      - {type: fixed, alpha_rad: -1.5707963267948966, a_m: 0.030}    # link 3
      - {type: deflection, link: 2}                    # link-3 bending (foot)
  - name: RH
    body_p_shoulder_m: [-0.055, -0.03, 0.0]
    q_nominal_rad: [0.0, 0.0, 0.0]
    closed_form_ik: [1, -1, 1, 1, -1, 1]   # docs/ef1-facts.md §2 with q1 = -q1_cpp (see top)
    links:
      - {name: link1, length_m: 0.060, k_x_N_per_m: 327.9, k_z_N_per_m: 602.7}
      - {name: link2, length_m: 0.060, k_x_N_per_m: 454.1, k_z_N_per_m: 774.3}
      - {name: link3, length_m: 0.030, k_x_N_per_m: 1322.1, k_z_N_per_m: 1460.3}
    joints:
      - {name: q1, stiffness_Nm_per_rad: 3.1}
      - {name: q2, stiffness_Nm_per_rad: 4.6}
      - {name: q3, stiffness_Nm_per_rad: 2.4}
    ankle_stiffness_Nm_per_rad: [0.001, 0.001, 0.0]
    chain:   # modified DH: RotX(alpha) TransX(a) RotZ(theta + q) TransZ(d)
      - {type: fixed, theta_rad: -1.5707963267948966}                 # o1
      - {type: joint, joint: 0, alpha_rad: 1.5707963267948966}       # q1
      - {type: joint, joint: 1, alpha_rad: -1.5707963267948966}      # q2
      - {type: fixed, a_m: 0.060, theta_rad: -1.5707963267948966}     # link 1, o4
      - {type: deflection, link: 0}                    # link-1 bending
      - {type: joint, joint: 2}                        # q3 (knee)
      - {type: fixed, alpha_rad: -1.5707963267948966, a_m: 0.060, theta_rad: 1.5707963267948966}  # link 2
      - {type: deflection, link: 1}                    # link-2 bending
      - {type: fixed, alpha_rad: -1.5707963267948966, a_m: 0.030}    # link 3
      - {type: deflection, link: 2}                    # link-3 bending (foot)
