format_version: 1
tags: {foot_tag_size_mm: 10, foot_tag_id: 1e30, body_tag_ids: [1, 2]}
cases: [{leg: LF, foot_target_mm: [100, 50, -60], load: {force_N: [0, 0, 1]}}]
