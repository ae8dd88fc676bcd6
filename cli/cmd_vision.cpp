// Subcommands of the vision module: track (AprilTags), synth (synthetic
// ground-truth videos), calibrate-camera, scale (planar mm/px).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/status.h"
#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/calibration.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/scale.h"
#include "fgc/vision/summary_json.h"
#include "fgc/vision/synth.h"
#include "fgc/vision/tag_groups.h"
#include "fgc/vision/video_source.h"

namespace fgc::cli {
namespace {
namespace fs = std::filesystem;
using util::ValueOrThrow;

// Path beside `path` with its extension replaced by `suffix` ("clip.mp4" -> "clip_truth.csv").
std::string Beside(const std::string& path, const std::string& suffix) {
  fs::path p(path);
  std::string s = p.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  p = s;
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

struct SourceArgs {
  double fps = 0;
  int64_t first = 0, last = -1;
};

void AddSourceFlags(CLI::App* sub, SourceArgs* a) {
  sub->add_option("--fps", a->fps,
                  "Frame rate [frames/s]; default: from the video, 30 for image folders")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--first-frame", a->first, "First frame to use (0-based, inclusive)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--last-frame", a->last,
                  "Last frame to use (0-based, inclusive; -1 = to the end)");
}

vision::VideoSource OpenSource(const std::string& path, const SourceArgs& a) {
  vision::VideoSourceOptions o;
  o.fps = a.fps;
  o.first_frame = a.first;
  o.last_frame = a.last;
  o.grey = true;
  ThrowIfInvalidOptions(
      o.Validate(),
      {{"fps", "--fps"}, {"first_frame", "--first-frame"}, {"last_frame", "--last-frame"}});
  if (a.fps != 0 && !(a.fps >= vision::kMinFps && a.fps <= vision::kMaxFps))
    throw UsageError("--fps: expected 0 (from the video) or 0.001..1e6 frames/s, got " +
                     util::FormatDouble(a.fps));
  return ValueOrThrow(vision::VideoSource::Open(path, o));
}

// ---- track -------------------------------------------------------------------

// Per tag seen at all: the frames of [first, last] it was not detected in, as "5-7,12".
std::map<int, std::string> LostFrames(const std::vector<vision::TagObservation>& rows,
                                      int64_t first, int64_t last) {
  std::map<int, std::set<int64_t>> seen;
  for (const auto& o : rows) seen[o.detection.id].insert(o.frame);
  std::map<int, std::string> out;
  for (const auto& [id, frames] : seen) {
    std::string text;
    for (int64_t f = first; f <= last; ++f) {
      if (frames.count(f)) continue;
      int64_t e = f;
      while (e + 1 <= last && !frames.count(e + 1)) ++e;
      text += (text.empty() ? "" : ",") + std::to_string(f) +
              (e > f ? "-" + std::to_string(e) : std::string());
      f = e;
    }
    if (!text.empty()) out[id] = text;
  }
  return out;
}

struct TrackArgs {
  std::string video, camera, out, groups_out, plot;
  double tag_size_mm = 0;
  std::vector<std::string> tag_sizes, groups;
  std::string ids;
  SourceArgs src;
  bool no_roi = false, no_subpixel = false, no_refine_edges = false;
  int layout_frames = 0;
  vision::TagTrackerOptions opt;
};

// --family, --tag-size, --ids, --no-* -> tracker options (--camera loaded here too).
vision::TagTrackerOptions TrackerOptions(const TrackArgs& a) {
  vision::TagTrackerOptions opt = a.opt;
  if (!vision::IsSupportedTagFamily(opt.detector.family))
    throw UsageError("--family: unknown tag family '" + opt.detector.family + "'");
  opt.tag_size_m = a.tag_size_mm * 1e-3;
  for (const std::string& s : a.tag_sizes) {
    auto eq = s.find('=');
    double id = -1, mm = 0;
    if (eq == std::string::npos || !util::ParseDouble(util::Trim(s.substr(0, eq)), &id) ||
        !util::ParseDouble(util::Trim(s.substr(eq + 1)), &mm) || id < 0 || id != std::floor(id) ||
        !(mm > 0))
      throw UsageError("--tag-size: expected ID=MM (e.g. 4=30), got '" + s + "'");
    opt.tag_size_by_id_m[static_cast<int>(id)] = mm * 1e-3;
  }
  if (!a.ids.empty()) opt.only_ids = ParseIdsFlag("--ids", a.ids);
  opt.roi_redetect = !a.no_roi;
  opt.detector.subpixel_refine = !a.no_subpixel;
  opt.detector.refine_edges = !a.no_refine_edges;
  ThrowIfInvalidOptions(opt.Validate(), {{"detector.family", "--family"},
                                         {"detector.quad_decimate", "--decimate"},
                                         {"detector.quad_sigma", "--quad-sigma"},
                                         {"detector.threads", "--threads"},
                                         {"detector.min_margin", "--min-margin"},
                                         {"tag_size_m", "--tag-size-mm"},
                                         {"tag_size_by_id_m", "--tag-size"},
                                         {"full_frame_interval", "--full-frame-every"},
                                         {"prefetch_frames", "--prefetch"}});
  return opt;
}

std::vector<vision::TagGroup> ParseGroupFlags(const TrackArgs& a) {
  std::vector<vision::TagGroup> groups;
  for (const std::string& g : a.groups) {
    auto parsed = vision::ParseTagGroup(g);
    if (!parsed.ok()) throw UsageError("--group: " + parsed.status().message());
    groups.push_back(*parsed);
  }
  return groups;
}

// Flags that need each other or a loaded camera; UsageError naming the flag.
void CheckTrackFlags(const TrackArgs& a, const vision::TagTrackerOptions& opt,
                     const std::vector<vision::TagGroup>& groups) {
  if (!a.camera.empty() && !(a.tag_size_mm > 0) && opt.tag_size_by_id_m.empty())
    throw UsageError("--tag-size-mm: needed with --camera (poses need the tag size)");
  if (!groups.empty() && a.camera.empty())
    throw UsageError("--group: needs --camera (group poses need intrinsics)");
}

// Warnings on stderr: tags lost in some frames (the JSON has every range; stderr the first ones)
// and a variable frame rate (phones: time_s is each frame's container timestamp; say so).
// Returns whether the frame rate varies.
bool WarnAboutTracking(const TrackArgs& a, const vision::VideoSource& src,
                       const vision::TrackSummary& sum, const std::map<int, std::string>& lost) {
  for (const auto& [id, ranges] : lost)
    Warn() << "warning: " << a.video << ": tag " << id << " not detected in frames "
           << (ranges.size() > 80 ? ranges.substr(0, ranges.find(',', 60)) + ",..." : ranges)
           << " (" << sum.stats.frames - sum.frames_per_tag.at(id) << " of " << sum.stats.frames
           << " frames)\n";
  const double mean_dt = sum.stats.frames > 1 ? 1.0 / src.fps() : 0.0;
  const bool variable_rate =
      mean_dt > 0 && src.max_frame_interval_s() - src.min_frame_interval_s() > 0.01 * mean_dt;
  if (variable_rate)
    Warn() << "warning: " << a.video << ": variable frame rate (frame intervals "
           << util::FormatDouble(src.min_frame_interval_s() * 1e3, 4) << "-"
           << util::FormatDouble(src.max_frame_interval_s() * 1e3, 4) << " ms, nominal "
           << util::FormatDouble(mean_dt * 1e3, 4) << " ms): time_s is "
           << (src.timestamps_from_container() ? "each frame's container timestamp"
                                               : "frame / fps (the timestamps were unusable)")
           << "\n";
  return variable_rate;
}

void CheckGroupTagSizes(const vision::TagTrackerOptions& opt,
                        const std::vector<vision::TagGroup>& groups) {
  for (const auto& g : groups)
    for (int id : g.tag_ids)
      if (!(opt.TagSize(id) > 0))
        throw UsageError("--group " + g.name + ": tag " + std::to_string(id) + " has no size");
}

// Tracks the whole source; util::Error when no tag was seen in any frame.
vision::TrackSummary TrackAtLeastOneTag(const TrackArgs& a, const vision::TagTrackerOptions& opt,
                                        vision::VideoSource* src,
                                        std::vector<vision::TagObservation>* rows) {
  vision::TrackSummary sum = ValueOrThrow(vision::TrackVideo(src, opt, rows, ShowProgress()));
  if (rows->empty())
    throw util::Error(a.video + ": no " + opt.detector.family + " tags detected in any of the " +
                      std::to_string(sum.stats.frames) + " frames" +
                      (opt.only_ids.empty() ? "" : " (--ids " + a.ids + ")") +
                      "; expected at least one (check --family, focus and lighting)");
  return sum;
}

// The printed summary: the tracker's counts, the tracks file, how time_s was made, lost frames.
nlohmann::json TrackJson(const TrackArgs& a, const vision::VideoSource& src,
                         const vision::TrackSummary& sum, const std::map<int, std::string>& lost,
                         bool variable_rate) {
  nlohmann::json j = vision::ToJson(sum);
  j["tracks_csv"] = a.out;
  j["time_source"] = src.timestamps_from_container() ? "container timestamps" : "frame / fps";
  j["variable_frame_rate"] = variable_rate;
  j["lost_frames"] = nlohmann::json::object();
  for (const auto& [id, ranges] : lost) j["lost_frames"][std::to_string(id)] = ranges;
  return j;
}

// Layouts from the tracks, then one pose per group and frame.
vision::GroupTrackResult TrackGroups(const TrackArgs& a, const vision::TagTrackerOptions& opt,
                                     std::vector<vision::TagGroup> groups,
                                     const std::vector<vision::TagObservation>& rows) {
  vision::TagGroupOptions go;
  go.layout_frames = a.layout_frames;
  for (auto& g : groups) {
    util::Status s = vision::EstimateGroupLayout(rows, go, &g);
    if (!s.ok()) throw util::Error(a.video + ": " + s.message());
  }
  return ValueOrThrow(vision::ComputeGroupPoses(rows, *opt.camera, opt, groups, go));
}

int RunTrack(const TrackArgs& a) {
  vision::TagTrackerOptions opt = TrackerOptions(a);
  const std::vector<vision::TagGroup> groups = ParseGroupFlags(a);
  if (!a.camera.empty()) opt.camera = ValueOrThrow(vision::LoadCamera(a.camera));
  CheckTrackFlags(a, opt, groups);
  const std::string gout = groups.empty()         ? ""
                           : a.groups_out.empty() ? Beside(a.out, "_groups.csv")
                                                  : a.groups_out;
  CheckOutputsAreNotInputs({{"video", a.video}, {"--camera", a.camera}},
                           {{"--out", a.out}, {"--groups-out", gout}, {"--plot", a.plot}});
  CheckGroupTagSizes(opt, groups);
  // The tracks CSV, the groups CSV and the plot are committed together at the end (checked now).
  Outputs outputs;
  const std::string out_tmp = outputs.File(a.out);
  const std::string gout_tmp = groups.empty() ? "" : outputs.File(gout);
  const std::string plot_tmp = a.plot.empty() ? "" : FigureFile(outputs, a.plot);
  vision::VideoSource src = OpenSource(a.video, a.src);
  const int64_t first_frame = src.next_index();
  std::vector<vision::TagObservation> rows;
  const vision::TrackSummary sum = TrackAtLeastOneTag(a, opt, &src, &rows);
  const std::map<int, std::string> lost =
      LostFrames(rows, first_frame, first_frame + sum.stats.frames - 1);
  const bool variable_rate = WarnAboutTracking(a, src, sum, lost);
  outputs.ThrowIfError(vision::WriteTracksCsv(out_tmp, rows, opt.camera.has_value()));
  nlohmann::json j = TrackJson(a, src, sum, lost, variable_rate);
  if (!groups.empty()) {
    const vision::GroupTrackResult res = TrackGroups(a, opt, groups, rows);
    outputs.ThrowIfError(vision::WriteGroupCsv(gout_tmp, res));
    j.update(vision::ToJson(res));
    j["groups_csv"] = gout;
  }
  if (!a.plot.empty()) {
    outputs.Writing([&] {
      RunPython(ScriptsDir() + "/plots/vision_tracks.py",
                {out_tmp, plot_tmp, fs::path(a.out).filename().string()}, a.plot,
                "; nothing written");
    });
    j["plot"] = a.plot;
  }
  outputs.Commit();
  PrintSummaryJson(j);
  return 0;
}

void RegisterTrack(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<TrackArgs>();
  CLI::App* sub = app.add_subcommand("track",
                                     "Track AprilTags through a video or image folder. Writes one "
                                     "CSV row per frame and tag: frame (0-based), "
                                     "time_s, tag_id, cx_px, cy_px (projective centre), "
                                     "c0x_px..c3y_px (corners in AprilTag order: with the tag "
                                     "upright and facing the camera c0 bottom-left, c1 "
                                     "bottom-right, c2 top-right, c3 top-left), margin; with "
                                     "--camera also tx_mm, ty_mm, tz_mm, rx_rad, ry_rad, rz_rad "
                                     "(camera_T_tag, Rodrigues; tag frame x right, y "
                                     "down, z into the tag) and reproj_px. Pixels in OpenCV's "
                                     "convention (pixel centres at integers).");
  sub->add_option("video", a->video, "Video file (mp4, avi, ...) or folder of images")->required();
  sub->add_option("--out", a->out, "Output tracks CSV")->required();
  sub->add_option("--family", a->opt.detector.family,
                  "Tag family (tag36h11, tag25h9, tag16h5, tagStandard41h12, ...)")
      ->capture_default_str();
  sub->add_option("--tag-size-mm", a->tag_size_mm,
                  "Black-square edge of the tags [mm] (needed for poses)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tag-size", a->tag_sizes,
                  "Per-tag size override ID=MM (repeatable), e.g. --tag-size 4=30");
  sub->add_option(
         "--camera", a->camera,
         "Camera YAML (fgc calibrate-camera: OpenCV FileStorage, ROS camera_info or Kalibr "
         "camchain, told apart by content): enables poses")
      ->check(InputFile(InputKind::kYaml, "a camera file (YAML)"));
  sub->add_option("--group", a->groups,
                  "Rigid group NAME=ID,ID,... (repeatable), e.g. --group body=0,1,2: one pose per "
                  "frame from all its "
                  "corners, and every other tag's pose relative to it (group_T_tag). Frame = first "
                  "tag's; layout "
                  "estimated from the frames showing all members. Needs --camera");
  sub->add_option("--groups-out", a->groups_out, "Group CSV (default: <out>_groups.csv)");
  sub->add_option("--plot", a->plot,
                  "Also write a PNG of the tag displacements (scripts/plots/vision_tracks.py)");
  AddFigureFormatFlag(sub);
  sub->add_option("--layout-frames", a->layout_frames,
                  "Frames averaged for group layouts (0 = all)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--ids", a->ids, "Only these tag ids, e.g. 0,1,4 or 0-5");
  sub->add_option("--decimate", a->opt.detector.quad_decimate,
                  "Quad detection decimation factor (>= 1; faster)")
      ->check(CLI::Range(1.0, 8.0))
      ->capture_default_str();
  sub->add_option("--quad-sigma", a->opt.detector.quad_sigma,
                  "Gaussian blur before quad detection [px]")
      ->capture_default_str();
  sub->add_option("--threads", a->opt.detector.threads, "Detector threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sub->add_option("--min-margin", a->opt.detector.min_margin,
                  "Drop detections with a lower decision margin")
      ->capture_default_str();
  sub->add_flag("--no-refine-edges", a->no_refine_edges, "Disable the library's edge refinement");
  sub->add_flag("--no-subpixel", a->no_subpixel,
                "Disable the sub-pixel edge fit (library corners only)");
  sub->add_flag("--no-roi", a->no_roi, "Search every frame whole (no ROI re-detection)");
  sub->add_option("--prefetch", a->opt.prefetch_frames,
                  "Frames decoded ahead on a second thread, overlapping decoding and detection, "
                  "poses made on a third (0 = all on the tracking thread; same results)")
      ->capture_default_str();
  sub->add_option("--full-frame-every", a->opt.full_frame_interval,
                  "Also search the whole frame every N frames to pick up new tags (0 = only when a "
                  "tag is lost)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  AddSourceFlags(sub, &a->src);
  sub->callback([&ctx, a]() { ctx.run = [a]() { return RunTrack(*a); }; });
}

// ---- synth -------------------------------------------------------------------

struct SynthArgs {
  std::string scene, out, truth;
  vision::SynthVideoOptions opt;
};

int RunSynth(const SynthArgs& a) {
  vision::SynthScene scene = ValueOrThrow(vision::LoadSynthScene(a.scene));
  const std::string truth = a.truth.empty() ? Beside(a.out, "_truth.csv") : a.truth;
  CheckOutputsAreNotInputs({{"--scene", a.scene}}, {{"--out", a.out}, {"--truth", truth}});
  ThrowIfInvalidOptions(a.opt.Validate(), {{"codec", "--codec"},
                                           {"render.noise_sigma", "--noise-sigma"},
                                           {"render.blur_sigma_px", "--blur-sigma-px"},
                                           {"render.supersample", "--supersample"},
                                           {"render.black_level", "--black-level"},
                                           {"render.white_level", "--white-level"},
                                           {"render.background_level", "--background-level"},
                                           {"render.white_border_cells", "--border-cells"}});
  vision::SynthVideoOptions opt = a.opt;
  opt.progress = ShowProgress();
  PrintSummaryJson(vision::ToJson(ValueOrThrow(vision::WriteSynthVideo(scene, opt, a.out, truth))));
  return 0;
}

void RegisterSynth(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* sub =
      app.add_subcommand("synth",
                         "Render a synthetic video of AprilTags moving along known trajectories "
                         "(scene YAML, see docs/vision.md) seen "
                         "by a known pinhole camera with distortion; supersampled anti-aliasing, "
                         "sensor noise, optional blur, codec. "
                         "Writes the ground truth CSV beside the video (frame, time_s, tag_id, "
                         "size_mm, cx_px, cy_px, c0x_px..c3y_px, "
                         "tx_mm..rz_rad camera_T_tag, in_view), same conventions as fgc track.");
  sub->add_option("--scene", a->scene,
                  "Scene YAML (camera, fps, frames, tags with pose/keyframes/sine, poses_csv)")
      ->required()
      ->check(InputFile(InputKind::kYaml, "a scene file (YAML)"));
  sub->add_option("--out", a->out,
                  "Output video: .mp4 (H.264 avc1), .avi (MJPG), .mkv (FFV1, lossless), or a "
                  "folder (PNG frames)")
      ->required();
  sub->add_option("--truth", a->truth, "Ground-truth CSV (default: <out>_truth.csv)");
  sub->add_option("--codec", a->opt.codec,
                  "FourCC overriding the extension's default (avc1, mp4v, MJPG, FFV1, ...)");
  sub->add_option("--noise-sigma", a->opt.render.noise_sigma, "Gaussian sensor noise [grey levels]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--blur-sigma-px", a->opt.render.blur_sigma_px, "Gaussian blur [px] (0 = none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--supersample", a->opt.render.supersample, "Anti-aliasing: N*N rays per pixel")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  sub->add_option("--seed", a->opt.render.seed, "Noise seed")->capture_default_str();
  sub->add_option("--black-level", a->opt.render.black_level, "Grey level of black print")
      ->capture_default_str();
  sub->add_option("--white-level", a->opt.render.white_level, "Grey level of white print")
      ->capture_default_str();
  sub->add_option("--background-level", a->opt.render.background_level,
                  "Grey level of the background")
      ->capture_default_str();
  sub->add_option("--border-cells", a->opt.render.white_border_cells,
                  "White border around each tag [bit cells]")
      ->check(CLI::Range(1, 20))
      ->capture_default_str();
  sub->callback([&ctx, a]() { ctx.run = [a]() { return RunSynth(*a); }; });
}

// ---- calibrate-camera --------------------------------------------------------

struct CalibArgs {
  std::string input, board, out, model = "pinhole", export_format = "opencv";
  SourceArgs src;
  bool k3 = false;
  vision::CameraCalibrationOptions opt;
};

int RunCalibrate(const CalibArgs& a) {
  CheckOutputsAreNotInputs({{"video", a.input}, {"--board", a.board}}, {{"--out", a.out}});
  vision::CalibrationBoard board = ValueOrThrow(vision::LoadBoard(a.board));
  vision::CameraCalibrationOptions opt = a.opt;
  opt.fix_k3 = !a.k3;
  opt.progress = ShowProgress();
  const util::Expected<vision::LensModel> lens = vision::ParseLensModel(a.model);
  if (!lens.ok()) throw UsageError("--model: expected pinhole or fisheye, got '" + a.model + "'");
  opt.lens = *lens;
  const util::Expected<vision::CameraFileFormat> format =
      vision::ParseCameraFileFormat(a.export_format);
  if (!format.ok())
    throw UsageError("--export: expected ros, kalibr or opencv, got '" + a.export_format + "'");
  if (opt.lens == vision::LensModel::kFisheye && (a.k3 || opt.zero_tangent || opt.fix_aspect_ratio))
    throw UsageError(
        "--k3, --zero-tangent, --fix-aspect: pinhole only (--model fisheye has k1..k4)");
  ThrowIfInvalidOptions(opt.Validate(), {{"frame_step", "--step"},
                                         {"max_views", "--max-views"},
                                         {"min_points_per_view", "--min-points"}});
  vision::VideoSource src = OpenSource(a.input, a.src);
  vision::CameraCalibrationSummary sum = ValueOrThrow(vision::CalibrateCamera(&src, board, opt));
  util::ThrowIfError(vision::SaveCalibration(a.out, sum, *format));
  nlohmann::json j = vision::ToJson(sum);
  j["camera_yaml"] = a.out;
  PrintSummaryJson(j);
  return 0;
}

void RegisterCalibrate(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<CalibArgs>();
  CLI::App* sub = app.add_subcommand(
      "calibrate-camera",
      "Camera intrinsics and distortion from views of a board (Kalibr-style aprilgrid or "
      "checkerboard YAML, see "
      "docs/vision.md) with cv::calibrateCamera (--model fisheye: cv::fisheye::calibrate). Writes "
      "an OpenCV FileStorage YAML (camera_matrix, distortion_coefficients, image_width, "
      "image_height, rms, per_view_errors), or with --export ros|kalibr a ROS camera_info or "
      "Kalibr camchain YAML, and prints RMS and per-view errors. The aprilgrid is fgc's layout "
      "(fgc tag-sheet --grid), not Kalibr's printed target: see docs/vision.md#kalibr-boards.");
  sub->add_option("input", a->input, "Video or folder of images of the board")->required();
  sub->add_option("--board", a->board, "Board YAML (target_type: aprilgrid | checkerboard)")
      ->required()
      ->check(InputFile(InputKind::kYaml, "a board file (YAML)"));
  sub->add_option("--out", a->out, "Output camera YAML")->required();
  sub->add_option("--step", a->opt.frame_step, "Use every N-th frame")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--max-views", a->opt.max_views, "At most this many views (evenly spread)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--min-points", a->opt.min_points_per_view, "Board points a view needs")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--model", a->model,
                  "Lens model: pinhole (OpenCV k1, k2, p1, p2[, k3]) or fisheye (equidistant "
                  "k1..k4)")
      ->capture_default_str();
  sub->add_option("--export", a->export_format,
                  "Camera file format: opencv (FileStorage, with per-view errors), ros "
                  "(camera_info YAML) or kalibr (camchain YAML)")
      ->capture_default_str();
  sub->add_flag("--k3", a->k3, "Also estimate k3 (default: k1, k2, p1, p2 only)");
  sub->add_flag("--zero-tangent", a->opt.zero_tangent, "Fix p1 = p2 = 0");
  sub->add_flag("--fix-aspect", a->opt.fix_aspect_ratio, "Fix fx/fy");
  AddSourceFlags(sub, &a->src);
  sub->callback([&ctx, a]() { ctx.run = [a]() { return RunCalibrate(*a); }; });
}

// ---- scale -------------------------------------------------------------------

struct ScaleArgs {
  std::string video, points, tracks_out;
  double length_mm = 0, tag_size_mm = 0;
  int tag_id = -1;
  std::string family = "tag36h11";
  SourceArgs src;
};

int RunScale(const ScaleArgs& a) {
  CheckOutputsAreNotInputs({{"video", a.video}}, {{"--tracks-out", a.tracks_out}});
  vision::PlanarScale scale;
  std::vector<vision::TagObservation> rows;
  if (!a.points.empty()) {
    if (!(a.length_mm > 0))
      throw UsageError("--length-mm: needed with --points (the known length, > 0 mm)");
    std::vector<double> p = ParseListFlag("--points", a.points, 4);
    auto s = vision::ScaleFromPoints({p[0], p[1]}, {p[2], p[3]}, a.length_mm);
    if (!s.ok()) throw UsageError("--points: " + s.status().message());
    scale = *s;
  } else if (a.tag_id >= 0) {
    if (a.video.empty()) throw UsageError("--tag-id: needs the VIDEO to measure the tag in");
    if (!(a.tag_size_mm > 0)) throw UsageError("--tag-size-mm: needed with --tag-id (> 0 mm)");
    if (!vision::IsSupportedTagFamily(a.family))
      throw UsageError("--family: unknown tag family '" + a.family + "'");
    vision::TagTrackerOptions to;
    to.detector.family = a.family;
    vision::VideoSource src = OpenSource(a.video, a.src);
    ValueOrThrow(vision::TrackVideo(&src, to, &rows, ShowProgress()));
    scale = ValueOrThrow(vision::ScaleFromTag(rows, a.tag_id, a.tag_size_mm));
  } else {
    throw UsageError(
        "give --points X1,Y1,X2,Y2 with --length-mm, or VIDEO with --tag-id and --tag-size-mm");
  }
  nlohmann::json j = vision::ToJson(scale);
  if (!a.tracks_out.empty()) {
    if (rows.empty()) {
      if (a.video.empty()) throw UsageError("--tracks-out: needs the VIDEO to track");
      vision::VideoSource src = OpenSource(a.video, a.src);
      vision::TagTrackerOptions to;
      to.detector.family = a.family;
      ValueOrThrow(vision::TrackVideo(&src, to, &rows, ShowProgress()));
    }
    util::ThrowIfError(vision::WritePlanarTracksCsv(a.tracks_out, rows, scale));
    j["tracks_csv"] = a.tracks_out;
  }
  PrintJson(j);
  return 0;
}

void RegisterScale(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<ScaleArgs>();
  CLI::App* sub = app.add_subcommand("scale",
                                     "Planar scale without intrinsics (as the paper: 490 mm = 1733 "
                                     "px): mm per pixel from two picked points a "
                                     "known length apart, or from a tag's known size measured in "
                                     "VIDEO. With --tracks-out also tracks the tags "
                                     "and writes planar positions/displacements in mm (frame, "
                                     "time_s, tag_id, x_mm, y_mm, dx_mm, dy_mm). Valid "
                                     "for motion in a plane parallel to the image.");
  sub->add_option("video", a->video, "Video or image folder (for --tag-id / --tracks-out)");
  sub->add_option("--points", a->points, "Two picked points X1,Y1,X2,Y2 [px]");
  sub->add_option("--length-mm", a->length_mm, "Known length between the points [mm]")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tag-id", a->tag_id, "Tag whose known size gives the scale")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--tag-size-mm", a->tag_size_mm, "Black-square edge of that tag [mm]")
      ->check(CLI::PositiveNumber);
  sub->add_option("--family", a->family, "Tag family")->capture_default_str();
  sub->add_option("--tracks-out", a->tracks_out, "Also write planar tag tracks in mm to this CSV");
  AddSourceFlags(sub, &a->src);
  sub->callback([&ctx, a]() { ctx.run = [a]() { return RunScale(*a); }; });
}

}  // namespace

void RegisterVisionCommands(CLI::App& app, Context& ctx) {
  RegisterTrack(app, ctx);
  RegisterSynth(app, ctx);
  RegisterCalibrate(app, ctx);
  RegisterScale(app, ctx);
}

}  // namespace fgc::cli
