# Load-test experiment (format: docs/calibration.md). SI units unless a key says mm/deg.
format_version: 1
name: "planned bench test of EF-I leg LF"
type: bench
robot: ../robots/ef1.yaml
gravity_mps2: 9.81
default_sigma_mm: 0.05
cases:
  - name: p01
    leg: LF
    q_cmd_rad: [-0.6108652382, 0.6108652382, 0]
    load: {mass_kg: 0.1, direction_body: [0, -1, 0]}
  - name: p02
    leg: LF
    q_cmd_rad: [0, 0, 0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 1, 0]}
  - name: p03
    leg: LF
    q_cmd_rad: [-0.6108652382, -0.6108652382, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 1, 0]}
  - name: p04
    leg: LF
    q_cmd_rad: [0, -0.3054326191, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p05
    leg: LF
    q_cmd_rad: [0.3054326191, -0.6108652382, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p06
    leg: LF
    q_cmd_rad: [0, -0.6108652382, 0.6108652382]
    load: {mass_kg: 0.1, direction_body: [1, 0, 0]}
  - name: p07
    leg: LF
    q_cmd_rad: [0.6108652382, -0.6108652382, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p08
    leg: LF
    q_cmd_rad: [-0.3054326191, -0.6108652382, 0.3054326191]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p09
    leg: LF
    q_cmd_rad: [-0.3054326191, 0.6108652382, 0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p10
    leg: LF
    q_cmd_rad: [-0.6108652382, -0.6108652382, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, -1, 0]}
  - name: p11
    leg: LF
    q_cmd_rad: [-0.3054326191, -0.3054326191, 0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p12
    leg: LF
    q_cmd_rad: [-0.6108652382, -0.3054326191, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 1, 0]}
  - name: p13
    leg: LF
    q_cmd_rad: [0, -0.6108652382, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p14
    leg: LF
    q_cmd_rad: [0.3054326191, -0.6108652382, 0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p15
    leg: LF
    q_cmd_rad: [-0.6108652382, -0.6108652382, -0.3054326191]
    load: {mass_kg: 0.1, direction_body: [0, 1, 0]}
  - name: p16
    leg: LF
    q_cmd_rad: [0, 0, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p17
    leg: LF
    q_cmd_rad: [0.3054326191, 0.6108652382, 0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, -1, 0]}
  - name: p18
    leg: LF
    q_cmd_rad: [-0.3054326191, -0.6108652382, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 1, 0]}
  - name: p19
    leg: LF
    q_cmd_rad: [0.3054326191, -0.3054326191, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p20
    leg: LF
    q_cmd_rad: [0, 0.3054326191, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p21
    leg: LF
    q_cmd_rad: [0.6108652382, -0.3054326191, -0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p22
    leg: LF
    q_cmd_rad: [0.3054326191, 0.6108652382, 0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
  - name: p23
    leg: LF
    q_cmd_rad: [0.3054326191, 0.6108652382, 0.6108652382]
    load: {mass_kg: 0.1, direction_body: [0, 1, 0]}
  - name: p24
    leg: LF
    q_cmd_rad: [0.6108652382, -0.6108652382, -0.3054326191]
    load: {mass_kg: 0.1, direction_body: [0, 0, 1]}
