// `fgc track-points`: markerless point tracking of legacy footage, DLTdv-style
// xypts CSV out, optional overlay video and track plot.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/progress.h"
#include "fgc/vision/media_io.h"
#include "fgc/vision/point_overlay.h"
#include "fgc/vision/point_tracker.h"
#include "fgc/vision/summary_json.h"
#include "fgc/vision/video_source.h"

namespace fgc::cli {
namespace {

struct PointsArgs {
  std::string video;
  std::vector<std::string> seeds;
  std::string out;
  std::string overlay;
  std::string diag;
  std::string plot;
  std::string rows = "all";
  double fps = 0;
  int64_t first = 0, last = -1;
  int trail_frames = 24;
  // The written xypts CSV's pixel convention (seeds, --diag and the overlay stay OpenCV's).
  int dltdv_origin = 0;
  bool y_up = false, y_down = false;
  vision::PointTrackerOptions opt;
};

// "FRAME:X:Y" -> seed; UsageError naming --seed otherwise.
vision::PointSeed ParseSeed(const std::string& text) {
  const std::string expected =
      "--seed: expected FRAME:X:Y (0-based frame, pixel x and y, e.g. 72:352.5:181), got '" + text +
      "'";
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t c = text.find(':', start);
    parts.push_back(util::Trim(text.substr(start, c == std::string::npos ? c : c - start)));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  if (parts.size() != 3) throw UsageError(expected);
  double f, x, y;
  if (!util::ParseDouble(parts[0], &f) || !util::ParseDouble(parts[1], &x) ||
      !util::ParseDouble(parts[2], &y) || !std::isfinite(x) || !std::isfinite(y))
    throw UsageError(expected);
  if (f < 0 || f != std::floor(f) || f > 1e12)
    throw UsageError("--seed: frame must be a non-negative integer, got '" + parts[0] + "' in '" +
                     text + "'");
  return {static_cast<int64_t>(f), x, y};
}

// The FourCC of the overlay's codec, from the file name.
std::string FourccFor(const std::string& path) {
  auto ends = [&](const std::string& e) {
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".avi") || ends(".AVI")) return "MJPG";
  if (ends(".mp4") || ends(".MP4") || ends(".m4v") || ends(".mov")) return "mp4v";
  throw UsageError("--overlay: expected a .avi (MJPG) or .mp4 (mp4v) file name, got '" + path +
                   "'");
}

vision::PointOverlayOptions OverlayOptionsFrom(const PointsArgs& a) {
  vision::PointOverlayOptions oo;
  oo.trail_frames = a.trail_frames;
  return oo;
}

// Writes the overlay video to `path` (the staged temporary of --overlay).
void WriteOverlay(const PointsArgs& a, const vision::PointTracks& tracks, double fps,
                  const std::string& path) {
  vision::VideoSourceOptions vo;
  vo.fps = a.fps;
  vo.first_frame = tracks.first_frame;
  vo.last_frame = tracks.first_frame + tracks.num_frames() - 1;
  vision::VideoSource src = util::ValueOrThrow(vision::VideoSource::Open(a.video, vo));
  const vision::MediaIo* media = util::ValueOrThrow(vision::Media());
  std::unique_ptr<vision::VideoWriter> writer =
      media->OpenVideoWriter(path, vision::VideoBackend::kAny, FourccFor(a.overlay), fps,
                             cv::Size(src.width(), src.height()), true);
  if (!writer) throw util::Error(a.overlay + ": cannot open the overlay video for writing");
  const vision::PointOverlayOptions oo = OverlayOptionsFrom(a);
  util::Progress progress("overlay", static_cast<std::size_t>(tracks.num_frames()));
  if (!ShowProgress()) progress.set_enabled(false);
  vision::Frame f;
  std::size_t done = 0;
  while (true) {
    util::Status st = src.Read(&f);
    if (st.code() == util::StatusCode::kNotFound) break;
    if (!st.ok()) throw util::Error(st.message());  // (the OutputSet removes the file)
    vision::DrawPointOverlay(tracks, f.index, oo, &f.image);
    writer->Write(f.image);
    progress.Update(++done);
  }
  progress.Finish();
  writer->Close();
  // A nearly full disk leaves an unplayable mp4 ("moov atom not found") without an error.
  util::ThrowIfError(
      vision::CheckVideoReadsBack(path, static_cast<int64_t>(done), a.overlay,
                                  a.overlay.substr(a.overlay.find_last_of('.') + 1)));
}

// The seeds of --seed; UsageError for a bad flag value (checked before anything is read).
std::vector<vision::PointSeed> SeedsFromArgs(const PointsArgs& a) {
  std::vector<vision::PointSeed> seeds;
  for (const std::string& s : a.seeds) seeds.push_back(ParseSeed(s));
  if (a.rows != "all" && a.rows != "range")
    throw UsageError("--rows: expected 'all' or 'range', got '" + a.rows + "'");
  if (a.fps != 0 && !(a.fps >= vision::kMinFps && a.fps <= vision::kMaxFps))
    throw UsageError("--fps: expected 0 (from the file) or 0.001..1e6 frames/s, got " +
                     util::FormatDouble(a.fps));
  ThrowIfInvalidOptions(OverlayOptionsFrom(a).Validate(), {{"trail_frames", "--trail-frames"}});
  vision::XyptsConvention origin_only;  // the image height is known once the video is open
  origin_only.origin_px = a.dltdv_origin;
  ThrowIfInvalidOptions(origin_only.Validate(), {{"origin_px", "--dltdv-origin"}});
  if (!a.overlay.empty()) FourccFor(a.overlay);  // reject a bad name before the work
  CheckOutputsAreNotInputs(
      {{"video", a.video}},
      {{"--out", a.out}, {"--overlay", a.overlay}, {"--diag", a.diag}, {"--plot", a.plot}});
  ThrowIfInvalidOptions(a.opt.Validate(),
                        {{"lk_window_px", "--window-px"},
                         {"lk_pyramid_levels", "--levels"},
                         {"fb_max_error_px", "--fb-max-px"},
                         {"template_half_px", "--template-half-px"},
                         {"anchor_min_corr", "--anchor-min-corr"},
                         {"anchor_max_correction_px", "--max-correction-px"},
                         {"lost_corr", "--lost-corr"},
                         {"reacquire_radius_px", "--reacquire-radius-px"},
                         {"reacquire_growth_px_per_frame", "--reacquire-growth-px"},
                         {"reacquire_max_radius_px", "--reacquire-max-radius-px"},
                         {"reacquire_min_corr", "--reacquire-min-corr"}});
  util::Status st = vision::PointTracker::Check(a.opt, seeds, a.first, a.last);
  if (!st.ok())
    throw UsageError(st.message() + " (check --seed, --first, --last and the tuning flags)");
  return seeds;
}

vision::VideoSource OpenGreyVideo(const PointsArgs& a) {
  vision::VideoSourceOptions vo;
  vo.fps = a.fps;
  vo.first_frame = a.first;
  vo.last_frame = a.last;
  vo.grey = true;
  return util::ValueOrThrow(vision::VideoSource::Open(a.video, vo));
}

// Fail early, not after reading the whole video, when a seed lies beyond it.
void CheckSeedsInVideo(const std::string& video, const std::vector<vision::PointSeed>& seeds,
                       int64_t announced) {
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    if (announced > 0 && seeds[i].frame >= announced)
      throw util::Error(video + ": seed " + std::to_string(i + 1) + ": frame " +
                        std::to_string(seeds[i].frame) + " is beyond the video, which has " +
                        std::to_string(announced) + " frames (0.." + std::to_string(announced - 1) +
                        ")");
  }
}

// Every frame of `src` through the tracker, then the backward pass.
vision::PointTracks TrackVideo(const PointsArgs& a, const std::vector<vision::PointSeed>& seeds,
                               vision::VideoSource* src) {
  vision::PointTracker tracker(a.opt, seeds, a.first, a.last);
  util::Progress progress("track-points", static_cast<std::size_t>(src->range_frame_count()));
  if (!ShowProgress()) progress.set_enabled(false);
  vision::Frame f;
  std::size_t done = 0;
  while (true) {
    util::Status st = src->Read(&f);
    if (st.code() == util::StatusCode::kNotFound) break;
    if (!st.ok()) throw util::Error(st.message());
    st = tracker.AddFrame(f.index, f.image);
    if (!st.ok())
      throw util::Error(a.video + ": frame " + std::to_string(f.index) + ": " + st.message());
    progress.Update(++done);
  }
  progress.Finish();
  util::Expected<vision::PointTracks> tracks = tracker.Finish();
  if (!tracks.ok()) throw util::Error(a.video + ": " + tracks.status().message());
  return std::move(tracks).value();
}

int RunTrackPoints(const PointsArgs& a) {
  const std::vector<vision::PointSeed> seeds = SeedsFromArgs(a);
  // The xypts CSV, --diag, --overlay and --plot are committed together at the end (checked now).
  Outputs outputs;
  const std::string out_tmp = outputs.File(a.out);
  const std::string diag_tmp = a.diag.empty() ? "" : outputs.File(a.diag);
  const std::string overlay_tmp = a.overlay.empty() ? "" : outputs.File(a.overlay);
  const std::string plot_tmp = a.plot.empty() ? "" : FigureFile(outputs, a.plot);
  vision::VideoSource src = OpenGreyVideo(a);
  CheckSeedsInVideo(a.video, seeds, src.announced_frame_count());
  const vision::PointTracks tracks = TrackVideo(a, seeds, &src);

  vision::XyptsConvention convention;
  convention.origin_px = a.dltdv_origin;
  convention.y_up = a.y_up;
  convention.image_height_px = src.height();
  outputs.ThrowIfError(vision::WriteXyptsCsv(out_tmp, tracks, a.rows == "all", convention));
  if (!a.diag.empty())
    outputs.ThrowIfError(vision::WritePointDiagnosticsCsv(diag_tmp, tracks, src.fps()));
  if (!a.overlay.empty()) WriteOverlay(a, tracks, src.fps(), overlay_tmp);
  if (!a.plot.empty())
    outputs.Writing([&] {
      RunPython(
          ScriptsDir() + "/plots/points_track.py",
          {out_tmp, plot_tmp, util::FormatDouble(src.fps()),
           a.rows == "all" ? "0" : std::to_string(tracks.first_frame), a.y_up ? "up" : "down"},
          a.plot, "; nothing written");
    });
  outputs.Commit();

  nlohmann::json j = vision::ToJson(tracks.summary);
  j["video"] = a.video;
  j["out"] = a.out;
  j["fps"] = src.fps();
  j["dltdv_origin"] = convention.origin_px;
  j["y_axis"] = convention.y_up ? "up" : "down";
  PrintSummaryJson(j);
  return 0;
}

}  // namespace

void RegisterPointsCommands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<PointsArgs>();
  CLI::App* c = app.add_subcommand(
      "track-points",
      "Markerless point tracking (DLTdv-style) of a video or image folder: pyramidal\n"
      "Lucas-Kanade re-anchored to each point's seed template (no drift), forward-backward\n"
      "check, NaN when lost, re-acquisition by template search. Output: DLTdv xypts CSV\n"
      "(pt1_cam1_X,pt1_cam1_Y,pt2_cam1_X,...; one row per frame, NaN = not tracked).\n"
      "Pixels in OpenCV's convention by default: 0-based, pixel centres at integers, y down;\n"
      "--dltdv-origin 1 --y-up writes DLTdv8's own (1-based, y up from the bottom row).\n"
      "Seeds, --diag and the overlay are always OpenCV's. See docs/markerless.md.");
  c->add_option("video", a->video, "Video file (mp4, avi, ...) or folder of images")->required();
  c->add_option("--seed", a->seeds,
                "Point to track, FRAME:X:Y (0-based frame; x, y in px); repeat for more points. "
                "Tracked forwards and backwards from its frame")
      ->required();
  c->add_option("--out", a->out, "Output xypts CSV")->required();
  c->add_option("--overlay", a->overlay,
                "Optional overlay video (.avi = MJPG, .mp4 = mp4v) with the points and their path");
  c->add_option("--trail-frames", a->trail_frames, "Path length drawn in the overlay [frames]")
      ->capture_default_str();
  c->add_option("--diag", a->diag,
                "Optional per-frame diagnostics CSV: frame,time_s,point,x_px,y_px,state,corr,"
                "fb_error_px");
  c->add_option("--plot", a->plot, "Optional PNG of x, y [px] over time [s]");
  AddFigureFormatFlag(c);
  c->add_option("--rows", a->rows,
                "'all': rows from frame 0 like DLTdv (NaN before --first); 'range': rows "
                "--first..--last only")
      ->capture_default_str();
  c->add_option("--fps", a->fps, "Frame rate [frames/s]; 0 = from the file")->capture_default_str();
  c->add_option("--dltdv-origin", a->dltdv_origin,
                "Output xypts: index of the first pixel centre, 0 (OpenCV) or 1 (MATLAB/DLTdv8)")
      ->capture_default_str();
  CLI::Option* y_up = c->add_flag(
      "--y-up", a->y_up, "Output xypts: y grows upwards from the bottom row (DLTdv8's own files)");
  CLI::Option* y_down =
      c->add_flag("--y-down", a->y_down, "Output xypts: y grows downwards (image rows; default)");
  y_up->excludes(y_down);
  c->add_option("--first", a->first, "First frame to track (0-based)")->capture_default_str();
  c->add_option("--last", a->last, "Last frame to track (0-based, inclusive; -1 = to the end)")
      ->capture_default_str();
  vision::PointTrackerOptions& o = a->opt;
  c->add_option("--window-px", o.lk_window_px, "LK window side [px], odd")->capture_default_str();
  c->add_option("--levels", o.lk_pyramid_levels, "LK pyramid levels")->capture_default_str();
  c->add_option("--fb-max-px", o.fb_max_error_px, "Max forward-backward error [px]")
      ->capture_default_str();
  c->add_option("--template-half-px", o.template_half_px,
                "Anchor template half size [px] (template is 2h+1 square)")
      ->capture_default_str();
  c->add_option("--anchor-min-corr", o.anchor_min_corr,
                "Min template correlation to accept the anchored position [-]")
      ->capture_default_str();
  c->add_option("--max-correction-px", o.anchor_max_correction_px,
                "Max move of the LK estimate by the anchoring [px]")
      ->capture_default_str();
  c->add_option("--lost-corr", o.lost_corr, "Below this template correlation the point is lost [-]")
      ->capture_default_str();
  c->add_option("--reacquire-radius-px", o.reacquire_radius_px,
                "Search radius for re-acquisition around the last good position [px]")
      ->capture_default_str();
  c->add_option("--reacquire-growth-px", o.reacquire_growth_px_per_frame,
                "Widening of the search per frame lost [px/frame]")
      ->capture_default_str();
  c->add_option("--reacquire-max-radius-px", o.reacquire_max_radius_px,
                "Largest search radius [px]")
      ->capture_default_str();
  c->add_option("--reacquire-min-corr", o.reacquire_min_corr,
                "Min correlation to accept a re-acquired point [-]")
      ->capture_default_str();
  c->callback([a, &ctx] { ctx.run = [a] { return RunTrackPoints(*a); }; });
}

}  // namespace fgc::cli
