#pragma once
// JSON of the vision summaries, the fields the `fgc` commands print (keys are a contract:
// scripts and tests read them). Each is next to the summary's BriefReport() in spirit: the
// same numbers, machine-readable; the commands add their own paths (tracks_csv, video, ...).

#include <nlohmann/json.hpp>

#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/calibration.h"
#include "fgc/vision/point_tracker.h"
#include "fgc/vision/scale.h"
#include "fgc/vision/synth.h"
#include "fgc/vision/tag_groups.h"

namespace fgc::vision {

// frames, observations, frames_without_tags, full_frame_searches, roi_searches, frames_per_s,
// frames_per_tag {"id": frames} (only when some tag was seen).
nlohmann::json ToJson(const TrackSummary& summary);
// group_poses, relative_poses (row counts).
nlohmann::json ToJson(const GroupTrackResult& result);
// video, ground_truth_csv, codec, frames, tag_rows, tags_out_of_view, seconds.
nlohmann::json ToJson(const SynthSummary& summary);
// rms_px, views, frames_read, frames_without_board, fx_px, fy_px, cx_px, cy_px,
// std_px {fx, fy, cx, cy}, distortion, per_view [{frame, points, rms_px}] (when any view).
nlohmann::json ToJson(const CameraCalibrationSummary& summary);
// method, mm_per_px, px_per_mm, length_px, length_mm; tag method: edges_averaged,
// edge_spread_px.
nlohmann::json ToJson(const PlanarScale& scale);
// first_frame, last_frame, points, valid_frames, anchored, flow_only, losses, reacquisitions,
// fb_rejections, report (BriefReport()).
nlohmann::json ToJson(const PointTrackSummary& summary);

}  // namespace fgc::vision
