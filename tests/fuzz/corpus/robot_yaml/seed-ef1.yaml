# EF-I gecko-inspired quadruped climbing robot (FGC paper), 487 g.
# Format: docs/robot-format.md. SI units: m, N, rad, kg.
# Provenance (docs/ef1-facts.md): geometry, DH chain and offsets of section 2
# (the authors' dataGenerator.m, verified against their closed-form FK/IK);
# stiffness of section 3 with physical (positive) signs: links (tip, N/m)
# link1 z 401.8 x 218.6, link2 z 516.2 x 302.7, link3 z 973.5 x 881.4; joints
# 3e4 N m/rad; passive ankle (0.001, 0.001, 0) N m/rad. Mass 0.487 kg, g = 9.8.
# closed_form_ik: the facts' sign sets (fx, fy, fz, f1, f2, f0) invert the authors'
# C++ FK, which uses q1_cpp = -q1_DH on RF and RH. In the DH convention of this
# file q1 = -q1_cpp there, i.e. fz and f1 flip: RF (1,-1,-1,-1,1,-1) -> (1,-1,1,1,1,-1),
# RH (1,-1,-1,-1,-1,1) -> (1,-1,1,1,-1,1). The loader checks every set against the chain.
format_version: 1
name: EF-I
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
      - {name: link1, length_m: 0.060, k_x_N_per_m: 218.6, k_z_N_per_m: 401.8}
      - {name: link2, length_m: 0.060, k_x_N_per_m: 302.7, k_z_N_per_m: 516.2}
      - {name: link3, length_m: 0.030, k_x_N_per_m: 881.4, k_z_N_per_m: 973.5}
    joints:
      - {name: q1, stiffness_Nm_per_rad: 3.0e4}
      - {name: q2, stiffness_Nm_per_rad: 3.0e4}
      - {name: q3, stiffness_Nm_per_rad: 3.0e4}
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
      - {name: link1, length_m: 0.060, k_x_N_per_m: 218.6, k_z_N_per_m: 401.8}
      - {name: link2, length_m: 0.060, k_x_N_per_m: 302.7, k_z_N_per_m: 516.2}
      - {name: link3, length_m: 0.030, k_x_N_per_m: 881.4, k_z_N_per_m: 973.5}
    joints:
      - {name: q1, stiffness_Nm_per_rad: 3.0e4}
      - {name: q2, stiffness_Nm_per_rad: 3.0e4}
      - {name: q3, stiffness_Nm_per_rad: 3.0e4}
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
      - {name: link1, length_m: 0.060, k_x_N_per_m: 218.6, k_z_N_per_m: 401.8}
      - {name: link2, length_m: 0.060, k_x_N_per_m: 302.7, k_z_N_per_m: 516.2}
      - {name: link3, length_m: 0.030, k_x_N_per_m: 881.4, k_z_N_per_m: 973.5}
    joints:
      - {name: q1, stiffness_Nm_per_rad: 3.0e4}
      - {name: q2, stiffness_Nm_per_rad: 3.0e4}
      - {name: q3, stiffness_Nm_per_rad: 3.0e4}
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
      - {name: link1, length_m: 0.060, k_x_N_per_m: 218.6, k_z_N_per_m: 401.8}
      - {name: link2, length_m: 0.060, k_x_N_per_m: 302.7, k_z_N_per_m: 516.2}
      - {name: link3, length_m: 0.030, k_x_N_per_m: 881.4, k_z_N_per_m: 973.5}
    joints:
      - {name: q1, stiffness_Nm_per_rad: 3.0e4}
      - {name: q2, stiffness_Nm_per_rad: 3.0e4}
      - {name: q3, stiffness_Nm_per_rad: 3.0e4}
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
