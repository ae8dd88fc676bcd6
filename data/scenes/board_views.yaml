# Synthetic camera-calibration film for the CLI examples and docs/tutorial.md:
# the 6x6 AprilGrid of `fgc tag-sheet --grid 6x6 --tag-size-mm 24` (its board
# YAML is board_6x6_24mm.yaml) seen from 12 poses by a camera with KNOWN
# intrinsics and distortion, so `fgc calibrate-camera` can be checked against
# them. Format: docs/vision.md ("fgc synth and the scene file", board:).
camera:
  width: 960
  height: 540
  fx: 830.0
  fy: 828.0
  cx: 482.0
  cy: 268.0
  distortion: [-0.12, 0.05, 0.0, 0.0, 0.0]
fps: 2
board:
  file: board_6x6_24mm.yaml
  views: 12
  distance_mm: 420
  tilt_deg: 30
