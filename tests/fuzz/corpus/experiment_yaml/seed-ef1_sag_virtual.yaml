# Virtual whole-robot sag test of EF-I (format: docs/calibration.md, "Sag test").
# Provenance: SIMULATED, not measured. Each case's measured pose change is
#   fgc sag --json (payload_kg) - fgc sag --json (reference_payload_kg)
# on the true robot data/robots/ef1.yaml (nominal_p_body_m -> translation_mm,
# roll/pitch/yaw_deg -> rotation_deg), rounded to 1e-6 mm / 1e-6 deg, no noise.
# Commands (build-sag/bin/fgc, 2026-12-13): --nominal or --q-cmd CSV with the
# angles below, --angle-deg, --stance, --payload-kg.
format_version: 1
name: "EF-I whole-robot sag (virtual, from ef1.yaml truth)"
type: sag
robot: ../robots/ef1.yaml
truth_robot: ../robots/ef1.yaml
default_sigma_mm: 0.01     # assumed tag-pose noise of the body vs surface tag groups
default_sigma_deg: 0.005
cases:
  - name: ceil_nominal
    climbing_angle_deg: 180
    stance_legs: [LF, RF, LH, RH]
    q_cmd_rad: nominal
    payload_kg: 0.2
    measured: {translation_mm: [0.0, 0.0, 3.061607], rotation_deg: [0.0, 0.0, 0.076855]}
  - name: ceil_crouch
    climbing_angle_deg: 180
    stance_legs: [LF, RF, LH, RH]
    q_cmd_rad: {LF: [0.2, 0.3, -0.4], RF: [-0.2, 0.3, -0.4], LH: [0.2, 0.3, -0.4], RH: [-0.2, 0.3, -0.4]}
    reference_payload_kg: 0.1
    payload_kg: 0.3
    measured: {translation_mm: [0.459536, 0.410050, 2.530006], rotation_deg: [-0.042709, -0.038677, -0.034284]}
  - name: wall_nominal
    climbing_angle_deg: 90
    stance_legs: [LF, RF, LH, RH]
    payload_kg: 0.2
    measured: {translation_mm: [-2.868653, -1.975106, -0.044665], rotation_deg: [-0.003233, -0.041183, -0.057451]}
  - name: wall_spread
    climbing_angle_deg: 90
    stance_legs: [LF, RF, LH, RH]
    q_cmd_deg: {LF: [25, -15, 20], RF: [-25, -15, 20], LH: [-25, -15, 20], RH: [25, -15, 20]}
    payload_kg: 0.25
    measured: {translation_mm: [-2.679836, -1.150957, -0.050864], rotation_deg: [-0.078654, 0.251781, -0.020528]}
  - name: ceil_tripod
    climbing_angle_deg: 180
    stance_legs: [LF, RF, LH]
    payload_kg: 0.15
    measured: {translation_mm: [0.505576, 0.283438, 4.171305], rotation_deg: [-1.203573, 1.097228, 0.078214]}
