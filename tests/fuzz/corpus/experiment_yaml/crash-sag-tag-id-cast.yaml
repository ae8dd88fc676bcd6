format_version: 1
type: sag
cases:
  - {climbing_angle_deg: 90, stance_legs: [LF, RF], payload_kg: 0.1, video: {tracks: t.csv, unloaded_frames: [0, 1], loaded_frames: [2, 3], surface_tags: [5e9], body_tags: [1], tag_size_mm: 10}}
