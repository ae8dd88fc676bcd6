format_version: 1
tags: {foot_tag_size_mm: 10, foot_tag_id: 1, body_tag_ids: [1, 3e9]}
cases: [{leg: LF, q_cmd_rad: [0, 0, 0], load: {force_N: [0, 0, 1]}}]
