format_version: 1
cases:
  - {leg: LF, q_cmd_deg: [0, 0, 0], load: {mass_kg: 0.1, direction_body: [0, 0, -1]}, video: {tracks: t.csv, unloaded_frames: [0, 1e20], loaded_frames: [2, 3]}}
