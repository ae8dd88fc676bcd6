# Small synthetic scene for the CLI examples (`fgc synth --help`): a static
# reference tag and a tag swaying 2 mm left-right at 1 Hz, 300 mm from a
# 640x480 camera. Format: docs/vision.md ("fgc synth and the scene file").
camera:
  width: 640
  height: 480
  hfov_deg: 60
fps: 30
frames: 45
family: tag36h11
tags:
  - id: 0
    size_mm: 30
    pose: {t_mm: [-45, 0, 300], r_rad: [0, 0, 0]}
  - id: 1
    size_mm: 30
    pose: {t_mm: [45, 0, 300], r_rad: [0, 0.2, 0]}
    sine: {amplitude_mm: [2, 0, 0], period_s: 1.0}
