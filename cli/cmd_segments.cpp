// `fgc find-segments`: steady (unloaded, loaded) segments of a filmed bench
// test, written into the experiment's video blocks (calib/segments.h).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/calib/experiment.h"
#include "fgc/calib/segments.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/status.h"
#include "fgc/vision/apriltag_tracker.h"

namespace fgc::cli {
namespace {
namespace fs = std::filesystem;

struct SegmentArgs {
  std::string experiment, tracks, out, body_tags, body_rpy, camera, csv, plot;
  int foot_tag = -1;
  double foot_size_mm = 0, body_size_mm = 0;
  calib::SegmentOptions opt;
};

// Flags -> segment options (the body tags may still come from the experiment's tags block).
calib::SegmentOptions SegmentOptionsFromArgs(const SegmentArgs& a) {
  calib::SegmentOptions opt = a.opt;
  if (a.foot_tag < 0) throw UsageError("--foot-tag: required (id of the tag on the foot)");
  opt.foot_tag_id = a.foot_tag;
  if (!a.body_tags.empty()) opt.body_tag_ids = ParseIdsFlag("--body-tags", a.body_tags);
  ThrowIfInvalidOptions(opt.Validate(), {{"still_px", "--still-px"},
                                         {"min_frames", "--min-frames"},
                                         {"trim_frames", "--trim-frames"}});
  return opt;
}

// --segments-csv, else <out>_segments.csv next to --out.
std::string SegmentsCsvPath(const SegmentArgs& a) {
  if (!a.csv.empty()) return a.csv;
  return (fs::path(a.out).parent_path() / (fs::path(a.out).stem().string() + "_segments.csv"))
      .string();
}

// The tags block calibrate needs for video cases (flags override the file's).
calib::TagSetup TagSetupFromArgs(const SegmentArgs& a, const calib::SegmentOptions& opt,
                                 const calib::Experiment& ex) {
  calib::TagSetup tags = ex.tags.value_or(calib::TagSetup{});
  tags.foot_tag_id = a.foot_tag;
  if (!opt.body_tag_ids.empty()) tags.body_tag_ids = opt.body_tag_ids;
  if (a.foot_size_mm > 0) tags.tag_size_m = a.foot_size_mm * 1e-3;
  if (a.body_size_mm > 0) tags.body_tag_size_m = a.body_size_mm * 1e-3;
  if (!a.body_rpy.empty()) {
    const auto rpy = ParseVec3Flag("--body-rpy-deg", a.body_rpy);
    tags.body_R_group =
        util::RotationFromRpy<double>(Eigen::Vector3d(rpy[0], rpy[1], rpy[2]) * util::kRadPerDeg);
  }
  if (!(tags.tag_size_m > 0))
    throw UsageError("--foot-tag-size-mm: required (the experiment has no tags block)");
  if (tags.body_tag_ids.empty())
    throw UsageError("--body-tags: required (the experiment has no tags block)");
  return tags;
}

// --plot: the foot track with the segments shaded (a failed figure: exit 1, no experiment YAML).
void PlotSegments(const SegmentArgs& a, const std::string& csv_path,
                  const calib::SegmentOptions& opt) {
  Outputs plot;
  const std::string tmp = FigureFile(plot, a.plot);
  std::vector<std::string> args = {a.tracks, csv_path, tmp, std::to_string(a.foot_tag)};
  if (!opt.body_tag_ids.empty()) args.push_back(std::to_string(opt.body_tag_ids.front()));
  plot.Writing([&] { RunPython(ScriptsDir() + "/plots/calib_segments.py", args, a.plot); });
  plot.Commit();
}

int RunFindSegments(const SegmentArgs& a) {
  calib::SegmentOptions opt = SegmentOptionsFromArgs(a);
  const std::string csv_path = SegmentsCsvPath(a);
  CheckOutputsAreNotInputs(
      {{"--experiment", a.experiment}, {"--tracks", a.tracks}, {"--camera", a.camera}},
      {{"--out", a.out}, {"--segments-csv", csv_path}, {"--plot", a.plot}});
  calib::Experiment ex = util::ValueOrThrow(calib::LoadExperiment(a.experiment));
  const calib::TagSetup tags = TagSetupFromArgs(a, opt, ex);
  if (opt.body_tag_ids.empty()) opt.body_tag_ids = tags.body_tag_ids;  // the file's reference
  const auto tracks = util::ValueOrThrow(vision::ReadTracksCsv(a.tracks));
  const calib::SegmentSummary sum = util::ValueOrThrow(calib::FindSteadySegments(tracks, opt));

  // Per-frame diagnostics (and the figure) are written even when the count is
  // wrong: they are what the user needs to see why.
  util::ThrowIfError(util::WriteFileAtomic(csv_path, calib::SegmentsCsv(sum, ex)));
  if (!a.plot.empty()) PlotSegments(a, csv_path, opt);
  util::ThrowIfError(calib::AssignSegments(sum, fs::absolute(a.tracks).string(), &ex));

  ex.tags = tags;
  if (!a.camera.empty()) ex.camera_path = fs::absolute(a.camera).string();
  util::ThrowIfError(calib::SaveExperiment(ex, a.out));
  Info() << "find-segments: " << sum.BriefReport() << " -> " << ex.cases.size() << " cases in "
         << a.out << " (segments: " << csv_path << ")\n";
  return 0;
}

}  // namespace

void RegisterSegmentCommands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<SegmentArgs>();
  CLI::App* sub = app.add_subcommand(
      "find-segments",
      "Steady segments of a filmed bench test: where the foot tag stands still relative to the "
      "body tags. Assigns them in order to the experiment's cases as (unloaded, loaded) pairs and "
      "writes the experiment with its video blocks and tags block filled, ready for calibrate. "
      "Also writes <out>_segments.csv (segment, role, case, first_frame, last_frame, frames, "
      "mean_x_px, mean_y_px, max_step_px).");
  sub->add_option("--experiment", a->experiment,
                  "Experiment YAML with the cases in filming order (e.g. from plan-experiment)")
      ->required()
      ->check(InputFile(InputKind::kYaml, "an experiment file (YAML)"));
  sub->add_option("--tracks", a->tracks, "`fgc track --camera` CSV of the film")
      ->required()
      ->check(InputFile(InputKind::kCsvStream, "an `fgc track` CSV"));
  sub->add_option("--out", a->out, "Experiment YAML to write")->required();
  sub->add_option("--foot-tag", a->foot_tag, "Id of the tag on the foot")->required();
  sub->add_option("--body-tags", a->body_tags,
                  "Ids of the tags on the clamped body, e.g. 0,1 (first = pixel reference)");
  sub->add_option("--foot-tag-size-mm", a->foot_size_mm, "Foot tag black-square edge [mm]");
  sub->add_option("--body-tag-size-mm", a->body_size_mm, "Body tags' black-square edge [mm]");
  sub->add_option(
      "--body-rpy-deg", a->body_rpy,
      "Orientation of the body tags in the body frame, roll,pitch,yaw [deg] (R = Rz Ry Rx)");
  sub->add_option("--camera", a->camera,
                  "Camera YAML the tracks were made with (recorded in the experiment)")
      ->check(InputFile(InputKind::kYaml, "a camera file (YAML)"));
  sub->add_option("--still-px", a->opt.still_px, "Max frame-to-frame motion of a still foot [px]")
      ->capture_default_str();
  sub->add_option("--min-frames", a->opt.min_frames,
                  "Shortest segment kept, after trimming [frames]")
      ->capture_default_str();
  sub->add_option("--trim-frames", a->opt.trim_frames, "Frames dropped at both ends of a still run")
      ->capture_default_str();
  sub->add_option("--segments-csv", a->csv, "Segments CSV (default <out>_segments.csv)");
  sub->add_option("--plot", a->plot, "PNG of the foot track with the segments shaded");
  AddFigureFormatFlag(sub);
  sub->callback([&ctx, a] { ctx.run = [a] { return RunFindSegments(*a); }; });
}

}  // namespace fgc::cli
