#include "fgc/vision/summary_json.h"

#include <string>

namespace fgc::vision {

nlohmann::json ToJson(const TrackSummary& summary) {
  nlohmann::json j;
  j["frames"] = summary.stats.frames;
  j["observations"] = summary.stats.observations;
  j["frames_without_tags"] = summary.frames_without_tags;
  j["full_frame_searches"] = summary.stats.full_frame_detections;
  j["roi_searches"] = summary.stats.roi_detections;
  j["lost_tag_searches"] = summary.stats.lost_searches;
  j["frames_per_s"] = summary.fps();
  for (const auto& [id, n] : summary.frames_per_tag) j["frames_per_tag"][std::to_string(id)] = n;
  return j;
}

nlohmann::json ToJson(const GroupTrackResult& result) {
  return {{"group_poses", result.group_poses.size()},
          {"relative_poses", result.relative_poses.size()}};
}

nlohmann::json ToJson(const SynthSummary& summary) {
  return {{"video", summary.video_path},  {"ground_truth_csv", summary.ground_truth_path},
          {"codec", summary.codec},       {"frames", summary.frames},
          {"tag_rows", summary.tag_rows}, {"tags_out_of_view", summary.tags_out_of_view},
          {"seconds", summary.seconds}};
}

nlohmann::json ToJson(const CameraCalibrationSummary& summary) {
  const CameraModel& c = summary.camera;
  nlohmann::json j = {{"rms_px", summary.rms_px},
                      {"views", summary.views.size()},
                      {"frames_read", summary.frames_read},
                      {"frames_without_board", summary.frames_without_board},
                      {"fx_px", c.fx},
                      {"fy_px", c.fy},
                      {"cx_px", c.cx},
                      {"cy_px", c.cy},
                      {"std_px",
                       {{"fx", summary.std_fx},
                        {"fy", summary.std_fy},
                        {"cx", summary.std_cx},
                        {"cy", summary.std_cy}}},
                      {"distortion", c.distortion}};
  // Only for a fisheye, so a pinhole calibration's JSON keeps its keys.
  if (c.lens == LensModel::kFisheye) j["lens_model"] = LensModelName(c.lens);
  for (const CalibrationView& v : summary.views)
    j["per_view"].push_back({{"frame", v.frame}, {"points", v.points}, {"rms_px", v.rms_px}});
  return j;
}

nlohmann::json ToJson(const PlanarScale& scale) {
  nlohmann::json j = {{"method", scale.method},
                      {"mm_per_px", scale.mm_per_px},
                      {"px_per_mm", 1.0 / scale.mm_per_px},
                      {"length_px", scale.length_px},
                      {"length_mm", scale.length_mm}};
  if (scale.method == "tag") {
    j["edges_averaged"] = scale.samples;
    j["edge_spread_px"] = scale.spread_px;
  }
  return j;
}

nlohmann::json ToJson(const PointTrackSummary& summary) {
  return {{"first_frame", summary.first_frame},
          {"last_frame", summary.last_frame},
          {"points", summary.num_points},
          {"valid_frames", summary.valid_frames},
          {"anchored", summary.anchored},
          {"flow_only", summary.flow_only},
          {"losses", summary.losses},
          {"reacquisitions", summary.reacquisitions},
          {"fb_rejections", summary.fb_rejections},
          {"report", summary.BriefReport()}};
}

}  // namespace fgc::vision
