// Subcommands of the analysis module: `fgc analyse attitude|track|trials`.
// Each parses flags into Options, runs fgc::analysis, writes JSON + CSV into
// --out and renders the figures from those files with scripts/plots/analysis_*.py.
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/analysis/attitude.h"
#include "fgc/analysis/displacement.h"
#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/track.h"
#include "fgc/analysis/trials.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/progress.h"
#include "fgc/util/units.h"

namespace fgc::cli {

namespace {

namespace an = fgc::analysis;
using nlohmann::json;
using util::FormatDouble;

struct Input {
  std::string path, name, group;  // name = file name without directory (JSON key)
};

// --fgc/--no-fgc lists -> inputs keyed by file name; names must be unique.
std::vector<Input> CollectInputs(const std::vector<std::string>& fgc,
                                 const std::vector<std::string>& no_fgc) {
  if (fgc.empty() && no_fgc.empty())
    throw UsageError("give at least one file with --fgc or --no-fgc");
  std::vector<Input> in;
  std::map<std::string, std::string> seen;
  auto add = [&](const std::vector<std::string>& files, const char* group, const char* flag) {
    for (const std::string& p : files) {
      Input i{p, std::filesystem::path(p).filename().string(), group};
      if (!std::filesystem::exists(p)) throw UsageError(std::string(flag) + ": no such file: " + p);
      if (seen.count(i.name))
        throw UsageError(std::string(flag) + ": two inputs share the file name '" + i.name + "' (" +
                         seen[i.name] + ", " + p + "); results are keyed by file name, rename one");
      seen[i.name] = p;
      in.push_back(i);
    }
  };
  add(fgc, "fgc", "--fgc");
  add(no_fgc, "no_fgc", "--no-fgc");
  return in;
}

// UsageError when --out DIR, or a file the command writes into it, is one of the inputs.
void CheckOutDir(const std::vector<PathArg>& inputs, const std::string& dir,
                 const std::vector<std::string>& files) {
  std::vector<PathArg> outputs = {{"--out", dir}};
  for (const std::string& f : files) outputs.push_back({"--out", dir + "/" + f});
  CheckOutputsAreNotInputs(inputs, outputs);
}

std::vector<PathArg> InputPaths(const std::vector<Input>& inputs) {
  std::vector<PathArg> out;
  for (const Input& in : inputs) out.push_back({in.group == "fgc" ? "--fgc" : "--no-fgc", in.path});
  return out;
}

json AxisJson(const an::AxisStats& a) {
  return {{"mean_max_deg", a.mean_max_rad / util::kRadPerDeg},
          {"mean_min_deg", a.mean_min_rad / util::kRadPerDeg},
          {"mean_p2p_deg", a.mean_p2p_rad() / util::kRadPerDeg}};
}

json Ratio(double num, double den) {
  if (!std::isfinite(num) || !std::isfinite(den) || den == 0) return nullptr;
  return num / den;
}

// The figures (`pngs`, e.g. "{a,b}.png") of `script` in the staged folder `dir` of --out `out`.
void RunFigure(const std::string& script, const std::string& pngs, const std::string& dir,
               const std::string& out, const Outputs& outputs, bool plot) {
  if (plot)
    outputs.Writing([&] {
      RunPython(ScriptsDir() + "/plots/" + script, {dir}, out + "/" + pngs,
                "; nothing written (--no-plot skips the figures)");
    });
}

// ---------------------------------------------------------------- attitude
struct AttitudeArgs {
  std::vector<std::string> fgc, no_fgc;
  std::string out;
  double period_s = 0, rate_hz = 100, gyro_deg_s = 10, limit_deg = 12, pmin = 6, pmax = 10,
         rest_exclude_s = 0.5;
  std::string quat_order;  // --quat-order: wxyz | xyzw; empty = from the header
  bool no_plot = false;
};

an::ImuReadOptions ImuReadOptionsFrom(const AttitudeArgs& a) {
  an::ImuReadOptions r;
  if (!a.quat_order.empty() && !an::FromString(a.quat_order, &r.quat_order))
    throw UsageError("--quat-order: expected wxyz or xyzw, got '" + a.quat_order + "'");
  return r;
}

an::AttitudeOptions AttitudeOptionsFrom(const AttitudeArgs& a) {
  an::AttitudeOptions o;
  o.sample_rate_hz = a.rate_hz;
  o.gyro_threshold_rad_s = a.gyro_deg_s * util::kRadPerDeg;
  o.attitude_limit_rad = a.limit_deg * util::kRadPerDeg;
  o.period_s = a.period_s;
  o.period_min_s = a.pmin;
  o.period_max_s = a.pmax;
  o.rest_exclude_s = a.rest_exclude_s;
  ThrowIfInvalidOptions(o.Validate(), {{"sample_rate_hz", "--rate-hz"},
                                       {"gyro_threshold_rad_s", "--gyro-threshold"},
                                       {"attitude_limit_rad", "--attitude-limit"},
                                       {"period_s", "--period"},
                                       {"period_min_s", "--period-min"},
                                       {"period_max_s", "--period-max"},
                                       {"rest_exclude_s", "--rest-exclude"}});
  return o;
}

// One analysed IMU log: the summary and what the JSON reports of the log itself.
struct AttitudeFile {
  an::AttitudeSummary summary;
  json log_info;
};

std::vector<AttitudeFile> AnalyseAttitudeFiles(const std::vector<Input>& inputs,
                                               const an::AttitudeOptions& o,
                                               const an::ImuReadOptions& read) {
  std::vector<AttitudeFile> files;
  util::Progress progress("attitude", inputs.size(), "files");
  if (!ShowProgress()) progress.set_enabled(false);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    // Read as a stream into the resampled series: the log itself is never held.
    an::ImuLogInfo log;
    an::AttitudeSummary summary =
        util::ValueOrThrow(an::AnalyseAttitudeFile(inputs[k].path, o, &log, read));
    files.push_back({std::move(summary), an::ImuLogInfoJson(log)});
    progress.Update(k + 1);
  }
  progress.Finish();
  return files;
}

// A file's one-line report and its warnings, on stderr.
void PrintFileReport(const Input& in, const std::string& brief,
                     const std::vector<std::string>& warnings) {
  Warn() << brief << "\n";
  for (const std::string& w : warnings) Warn() << "warning: " << in.name << ": " << w << "\n";
}

json DegreesJson(const std::array<double, 3>& rad) {
  return {rad[0] / util::kRadPerDeg, rad[1] / util::kRadPerDeg, rad[2] / util::kRadPerDeg};
}

// attitude.json files[NAME].
json AttitudeFileJson(const Input& in, const AttitudeFile& file) {
  const an::AttitudeSummary& s = file.summary;
  json f = {{"group", in.group},
            {"path", in.path},
            {"onset_s", s.onset_s},
            {"end_s", s.end_s},
            {"end_reason", an::ToString(s.end_reason)},
            {"period_s", s.period_s},
            {"period_detected", s.period_detected},
            {"cycles", s.cycles},
            {"rest_deg", DegreesJson(s.rest_rad)},
            {"yaw_drift_deg_per_min", s.yaw_line.slope / util::kRadPerDeg * 60.0},
            {"warnings", s.warnings}};
  if (s.period_detected) f["acf_peak"] = s.acf_peak;
  for (int ax = 0; ax < 3; ++ax) f[an::AxisName(ax)] = AxisJson(s.axes[ax]);
  json per_cycle = json::array();
  for (const an::CycleExtremes& ce : s.cycle)
    per_cycle.push_back({{"start_s", ce.start_s},
                         {"end_s", ce.end_s},
                         {"max_deg", DegreesJson(ce.max_rad)},
                         {"min_deg", DegreesJson(ce.min_rad)}});
  f["per_cycle"] = per_cycle;
  f["log"] = file.log_info;
  return f;
}

// attitude_cycles.csv: one row per file and cycle.
std::string AttitudeCyclesCsv(const std::vector<Input>& inputs,
                              const std::vector<AttitudeFile>& files) {
  std::ostringstream cycles;
  cycles << "file,group,cycle,start_s,end_s,roll_max_deg,roll_min_deg,pitch_max_deg,"
            "pitch_min_deg,yaw_max_deg,yaw_min_deg\n";
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const Input& in = inputs[k];
    const an::AttitudeSummary& s = files[k].summary;
    for (std::size_t c = 0; c < s.cycle.size(); ++c) {
      const an::CycleExtremes& ce = s.cycle[c];
      cycles << util::CsvField(in.name) << "," << util::CsvField(in.group) << "," << c << ","
             << FormatDouble(ce.start_s) << "," << FormatDouble(ce.end_s);
      for (int ax = 0; ax < 3; ++ax)
        cycles << "," << FormatDouble(ce.max_rad[ax] / util::kRadPerDeg) << ","
               << FormatDouble(ce.min_rad[ax] / util::kRadPerDeg);
      cycles << "\n";
    }
  }
  return cycles.str();
}

// attitude_series.csv, one row per file and resampled instant. It goes straight to its file:
// as one string it would be 75 bytes per row, twice over while the string is built.
void WriteAttitudeSeries(const std::string& path, const std::vector<Input>& inputs,
                         const std::vector<AttitudeFile>& files) {
  util::AtomicFileWriter w(path, /*binary=*/true);
  std::ostream& series = w.stream();
  series << "file,group,time_s,time_from_onset_s,roll_deg,pitch_deg,yaw_deg,gyro_norm_deg_s,"
            "cycle\n";
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const an::AttitudeSummary& s = files[k].summary;
    const std::string lead =
        util::CsvField(inputs[k].name) + "," + util::CsvField(inputs[k].group) + ",";
    std::size_t c = 0;  // CycleOf(i) for increasing i: the cycles are in time order
    for (std::size_t i = 0; i < s.grid.n; ++i) {
      const double t = s.grid.Time(i);
      while (c < s.cycle.size() && t >= s.cycle[c].end_s) ++c;
      const int cycle = c < s.cycle.size() && t >= s.cycle[c].start_s ? static_cast<int>(c) : -1;
      series << lead << FormatDouble(t, 10) << "," << FormatDouble(t - s.onset_s, 10) << ","
             << FormatDouble(s.zeroed_rad[0][i] / util::kRadPerDeg, 7) << ","
             << FormatDouble(s.zeroed_rad[1][i] / util::kRadPerDeg, 7) << ","
             << FormatDouble(s.zeroed_rad[2][i] / util::kRadPerDeg, 7) << ","
             << FormatDouble(s.gyro_norm_rad_s[i] / util::kRadPerDeg, 7) << "," << cycle << "\n";
    }
  }
  util::ThrowIfError(w.Commit());
}

using PooledAxes = std::map<std::string, std::array<an::AxisStats, 3>>;

// attitude.json groups (fgc, no_fgc: those with files); the pooled cycle statistics per group
// into `pooled`.
json AttitudeGroupsJson(const std::vector<Input>& inputs, const std::vector<AttitudeFile>& files,
                        PooledAxes* pooled) {
  json groups = json::object();
  for (const char* g : {"fgc", "no_fgc"}) {
    std::vector<const an::AttitudeSummary*> members;
    json names = json::array();
    int n_cycles = 0;
    for (std::size_t k = 0; k < inputs.size(); ++k)
      if (inputs[k].group == g) {
        members.push_back(&files[k].summary);
        names.push_back(inputs[k].name);
        n_cycles += files[k].summary.cycles;
      }
    if (members.empty()) continue;
    (*pooled)[g] = an::PoolCycles(members);
    json gj = {{"cycles", n_cycles}, {"files", names}};
    for (int ax = 0; ax < 3; ++ax) gj[an::AxisName(ax)] = AxisJson((*pooled)[g][ax]);
    groups[g] = gj;
  }
  return groups;
}

// attitude.json ratios: No FGC over FGC (null unless both groups have files).
json AttitudeRatiosJson(const PooledAxes& pooled) {
  json ratios = {{"roll_p2p", nullptr},
                 {"pitch_p2p", nullptr},
                 {"yaw_p2p", nullptr},
                 {"roll_max", nullptr},
                 {"pitch_max", nullptr}};
  if (pooled.count("fgc") && pooled.count("no_fgc")) {
    const auto &f = pooled.at("fgc"), &n = pooled.at("no_fgc");
    ratios["roll_p2p"] = Ratio(n[an::kRoll].mean_p2p_rad(), f[an::kRoll].mean_p2p_rad());
    ratios["pitch_p2p"] = Ratio(n[an::kPitch].mean_p2p_rad(), f[an::kPitch].mean_p2p_rad());
    ratios["yaw_p2p"] = Ratio(n[an::kYaw].mean_p2p_rad(), f[an::kYaw].mean_p2p_rad());
    ratios["roll_max"] = Ratio(n[an::kRoll].mean_max_rad, f[an::kRoll].mean_max_rad);
    ratios["pitch_max"] = Ratio(n[an::kPitch].mean_max_rad, f[an::kPitch].mean_max_rad);
  }
  return ratios;
}

json AttitudeMethodJson(const an::AttitudeOptions& o) {
  return {{"sample_rate_hz", o.sample_rate_hz},
          {"gyro_threshold_deg_s", o.gyro_threshold_rad_s / util::kRadPerDeg},
          {"attitude_limit_deg", o.attitude_limit_rad / util::kRadPerDeg},
          {"period_s", o.period_s > 0 ? json(o.period_s) : json("detected")},
          {"period_search_s", {o.period_min_s, o.period_max_s}},
          {"rest_exclude_s", o.rest_exclude_s},
          {"reference", "docs/analysis.md"}};
}

// attitude_series.csv, attitude_cycles.csv and attitude.json (`result`) into the staged `dir`.
void WriteAttitudeOutputs(const std::string& dir, const std::vector<Input>& inputs,
                          const std::vector<AttitudeFile>& files, const json& result) {
  WriteAttitudeSeries(dir + "/attitude_series.csv", inputs, files);
  util::ThrowIfError(
      util::WriteFileAtomic(dir + "/attitude_cycles.csv", AttitudeCyclesCsv(inputs, files)));
  WriteJsonFile(dir + "/attitude.json", result);
}

int RunAttitude(const AttitudeArgs& a) {
  const an::AttitudeOptions o = AttitudeOptionsFrom(a);
  const an::ImuReadOptions read = ImuReadOptionsFrom(a);
  const std::vector<Input> inputs = CollectInputs(a.fgc, a.no_fgc);
  CheckOutDir(InputPaths(inputs), a.out,
              {"attitude_series.csv", "attitude_cycles.csv", "attitude.json", "attitude_time.png",
               "attitude_violin.png"});
  Outputs outputs;  // --out's files are committed together at the end
  const std::string dir = outputs.Folder(a.out);

  const std::vector<AttitudeFile> files = AnalyseAttitudeFiles(inputs, o, read);
  json files_json = json::object();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    PrintFileReport(inputs[k], files[k].summary.BriefReport(), files[k].summary.warnings);
    files_json[inputs[k].name] = AttitudeFileJson(inputs[k], files[k]);
  }
  PooledAxes pooled;
  const json groups = AttitudeGroupsJson(inputs, files, &pooled);
  const json ratios = AttitudeRatiosJson(pooled);
  const json out = {{"method", AttitudeMethodJson(o)},
                    {"files", files_json},
                    {"groups", groups},
                    {"ratios", ratios}};
  outputs.Writing([&] { WriteAttitudeOutputs(dir, inputs, files, out); });
  RunFigure("analysis_attitude.py", "attitude_{time,violin}.png", dir, a.out, outputs, !a.no_plot);
  outputs.Commit();
  PrintSummaryJson({{"groups", groups}, {"ratios", ratios}, {"out", a.out}});
  return 0;
}

// ---------------------------------------------------------------- track
struct TrackArgs {
  std::vector<std::string> fgc, no_fgc;
  std::string out, mm_per_px = "490/1733";
  double fps = 0, period_s = 8.04;
  int tag_id = -1, point = 1;
  std::string percentiles = "5,95";
  bool no_plot = false;
  // xypts pixel convention (fgc/analysis/track.h): 0-based, y down unless the flags say.
  int dltdv_origin = 0;
  bool y_up = false, y_down = false;
  // Flags given on the command line (from CLI11's counts): the others are defaults, which
  // track.json lists and stderr warns about.
  bool scale_given = false, period_given = false, origin_given = false;
};

double ParseScale(const std::string& s) {
  double v = 0;
  const std::size_t slash = s.find('/');
  if (slash != std::string::npos) {
    double a = 0, b = 0;
    if (util::ParseDouble(s.substr(0, slash), &a) && util::ParseDouble(s.substr(slash + 1), &b) &&
        a > 0 && b > 0)
      return a / b;
  } else if (util::ParseDouble(s, &v) && v > 0) {
    return v;
  }
  throw UsageError(
      "--mm-per-px: expected a positive number or a ratio MM/PX such as 490/1733, "
      "got '" +
      s + "'");
}

an::TrackReadOptions TrackReadOptionsFrom(const TrackArgs& a) {
  an::TrackReadOptions ro;
  ro.m_per_px = ParseScale(a.mm_per_px) * 1e-3;
  ro.fps = a.fps;
  ro.tag_id = a.tag_id;
  ro.point = a.point;
  ro.xypts_origin_px = a.dltdv_origin;
  ro.xypts_y_up = a.y_up;
  ThrowIfInvalidOptions(ro.Validate(), {{"fps", "--fps"},
                                        {"m_per_px", "--mm-per-px"},
                                        {"tag_id", "--tag-id"},
                                        {"point", "--point"},
                                        {"xypts_origin_px", "--dltdv-origin"}});
  return ro;
}

an::DisplacementOptions DisplacementOptionsFrom(const TrackArgs& a) {
  an::DisplacementOptions o;
  o.period_s = a.period_s;
  const std::vector<double> pc = ParseListFlag("--spread-percentiles", a.percentiles, 2);
  o.spread_low_percent = pc[0];
  o.spread_high_percent = pc[1];
  ThrowIfInvalidOptions(o.Validate(), {{"period_s", "--period"},
                                       {"spread_low_percent", "--spread-percentiles"},
                                       {"spread_high_percent", "--spread-percentiles"}});
  return o;
}

// --fps is only needed by files without a time column (DLTdv xypts): their header says.
void CheckFpsGiven(const TrackArgs& a, const std::vector<Input>& inputs) {
  if (a.fps > 0) return;
  for (const Input& in : inputs) {
    auto reader = util::ValueOrThrow(util::CsvReader::Open(in.path, an::TrackCsvOptions()));
    auto format = an::DetectTrackFormat(reader);
    if (format.ok() && *format == an::TrackFormat::kXypts)
      throw UsageError("--fps: required for DLTdv/xypts tracks (" + in.path +
                       " has no time column); give the camera frame rate in frames/s");
  }
}

// One analysed track: the summary and what the JSON needs of the track (its arrays move into
// the summary).
struct TrackFile {
  an::DisplacementSummary summary;
  an::TrackFormat format;
  bool metric_from_file;
  std::size_t frames;
  int tag_id;
};

std::vector<TrackFile> AnalyseTrackFiles(const std::vector<Input>& inputs,
                                         const an::TrackReadOptions& ro,
                                         const an::DisplacementOptions& o) {
  std::vector<TrackFile> files;
  util::Progress progress("track", inputs.size(), "files");
  if (!ShowProgress()) progress.set_enabled(false);
  for (const Input& in : inputs) {
    an::Track track = util::ValueOrThrow(an::ReadTrack(in.path, ro));
    const an::TrackFormat format = track.format;
    const bool metric_from_file = track.metric_from_file;
    const std::size_t frames = track.size();
    const int tag_id = track.tag_id;
    files.push_back({util::ValueOrThrow(an::AnalyseDisplacement(std::move(track), o)), format,
                     metric_from_file, frames, tag_id});
    progress.Update(files.size());
  }
  progress.Finish();
  return files;
}

// track.json files[NAME].
json TrackFileJson(const Input& in, const TrackFile& file) {
  const an::DisplacementSummary& s = file.summary;
  json f = {{"group", in.group},
            {"path", in.path},
            {"format", an::ToString(file.format)},
            {"metric_from_file", file.metric_from_file},
            {"speed_mm_s", s.speed_m_s * 1e3},
            {"vertical_spread_mm", s.vertical_spread_m * 1e3},
            {"vertical_p2p_mm", s.vertical_p2p_m * 1e3},
            {"cycles", s.cycles},
            {"valid_frames", s.valid_frames},
            {"run_start_frame", s.run_start_frame},
            {"frames", file.frames},
            {"direction", s.direction < 0 ? "-x" : "+x"},
            {"warnings", s.warnings}};
  if (file.tag_id >= 0) f["tag_id"] = file.tag_id;
  return f;
}

// track.json groups (fgc, no_fgc: those with files, means over their files) and track_bands.csv
// (the phase bands per group).
struct TrackGroups {
  json groups = json::object();
  std::string bands_csv;
};

TrackGroups TrackGroupsOf(const std::vector<Input>& inputs, const std::vector<TrackFile>& files,
                          double period_s) {
  TrackGroups out;
  std::ostringstream bands;
  bands << "group,phase_s,forward_mean_mm,forward_std_mm,vertical_mean_mm,vertical_std_mm,"
           "cycles\n";
  for (const char* g : {"fgc", "no_fgc"}) {
    std::vector<const an::DisplacementSummary*> members;
    json names = json::array();
    double speed = 0, spread = 0, p2p = 0;
    int cycles = 0;
    double step = 0;
    for (std::size_t k = 0; k < inputs.size(); ++k)
      if (inputs[k].group == g) {
        const an::DisplacementSummary& s = files[k].summary;
        members.push_back(&s);
        names.push_back(inputs[k].name);
        speed += s.speed_m_s;
        spread += s.vertical_spread_m;
        p2p += s.vertical_p2p_m;
        cycles += s.cycles;
        const double dt = s.time_s.back() / std::max(1, s.valid_frames - 1);
        step = step > 0 ? std::min(step, dt) : dt;
      }
    if (members.empty()) continue;
    const double n = static_cast<double>(members.size());
    out.groups[g] = {{"files", names},
                     {"cycles", cycles},
                     {"speed_mm_s", speed / n * 1e3},
                     {"vertical_spread_mm", spread / n * 1e3},
                     {"vertical_p2p_mm", p2p / n * 1e3}};
    const an::DisplacementBands b = an::ComputeBands(members, period_s, step);
    for (std::size_t k = 0; k < b.phase_s.size() && b.cycles > 0; ++k)
      bands << util::CsvField(g) << "," << FormatDouble(b.phase_s[k], 8) << ","
            << FormatDouble(b.forward_mean_m[k] * 1e3, 8) << ","
            << FormatDouble(b.forward_std_m[k] * 1e3, 8) << ","
            << FormatDouble(b.vertical_mean_m[k] * 1e3, 8) << ","
            << FormatDouble(b.vertical_std_m[k] * 1e3, 8) << "," << b.cycles << "\n";
  }
  out.bands_csv = bands.str();
  return out;
}

// The settings the numbers rest on that were defaults rather than flags (the scale and period
// are the paper's, the pixel convention that of the bundled DLTdv files), each with a warning on
// stderr. A default counts only where a file used it: the scale for a track in pixels, origin
// and y direction for an xypts track.
std::vector<std::string> TrackDefaultsUsed(const TrackArgs& a,
                                           const std::vector<TrackFile>& files) {
  bool pixels = false, xypts = false;
  for (const TrackFile& f : files) {
    pixels = pixels || !f.metric_from_file;
    xypts = xypts || f.format == an::TrackFormat::kXypts;
  }
  std::vector<std::string> used;
  if (!a.scale_given && pixels) {
    used.push_back("scale_mm_per_px");
    Warn() << "warning: analyse track: --mm-per-px not given: the paper's scale 490/1733 "
              "mm/px (0.28275); give your camera's\n";
  }
  if (!a.origin_given && xypts) {
    used.push_back("dltdv_origin");
    Warn() << "warning: analyse track: --dltdv-origin not given: xypts pixels read as 0-based "
              "(DLTdv8 exports are 1-based: --dltdv-origin 1)\n";
  }
  if (!a.y_up && !a.y_down && xypts) {
    used.push_back("y_axis");
    Warn() << "warning: analyse track: --y-up/--y-down not given: xypts y read as growing "
              "downwards, as in the bundled DLTdv files (DLTdv8's own export: --y-up)\n";
  }
  if (!a.period_given) {
    used.push_back("period_s");
    Warn() << "warning: analyse track: --period not given: the paper's gait period 8.04 s\n";
  }
  return used;
}

json TrackMethodJson(const an::TrackReadOptions& ro, double fps, const an::DisplacementOptions& o,
                     const std::vector<std::string>& defaults_used) {
  return {{"mm_per_px", ro.m_per_px * 1e3},
          {"scale_mm_per_px", ro.m_per_px * 1e3},
          {"dltdv_origin", ro.xypts_origin_px},
          {"y_axis", ro.xypts_y_up ? "up" : "down"},
          {"fps", fps > 0 ? json(fps) : json(nullptr)},
          {"period_s", o.period_s},
          {"defaults_used", defaults_used},
          {"spread_percentiles", {o.spread_low_percent, o.spread_high_percent}},
          {"vertical", ro.xypts_y_up ? "positive up (xypts y as is, fgc track image y negated)"
                                     : "positive up (image y negated)"},
          {"reference", "docs/analysis.md"}};
}

// track_series.csv, one row per frame of every run. It goes straight to its file: 10 M frames
// would be a gigabyte as one string.
void WriteTrackSeries(const std::string& path, const std::vector<Input>& inputs,
                      const std::vector<TrackFile>& files, double period_s) {
  util::AtomicFileWriter w(path, /*binary=*/true);
  std::ostream& series = w.stream();
  series << "file,group,frame,time_s,x_mm,y_up_mm,forward_mm,vertical_detrended_mm,cycle\n";
  std::size_t total = 0, done = 0;
  for (const TrackFile& f : files) total += f.summary.time_s.size();
  std::unique_ptr<util::Progress> bar;  // a long series takes seconds to format
  if (total > 1'000'000)
    bar = std::make_unique<util::Progress>("write track_series.csv", total, "rows");
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const an::DisplacementSummary& s = files[k].summary;
    const std::string lead =
        util::CsvField(inputs[k].name) + "," + util::CsvField(inputs[k].group) + ",";
    for (std::size_t i = 0; i < s.time_s.size(); ++i, ++done) {
      if (bar && done % 65536 == 0) bar->Update(done);
      series << lead << s.Frame(i) << "," << FormatDouble(s.time_s[i], 10) << ","
             << FormatDouble(s.x_m[i] * 1e3, 8) << "," << FormatDouble(s.y_up_m[i] * 1e3, 8) << ","
             << FormatDouble(s.Forward(i) * 1e3, 8) << ","
             << FormatDouble(s.VerticalDetrended(i) * 1e3, 8) << "," << s.CycleOf(i, period_s)
             << "\n";
    }
  }
  if (bar) bar->Update(total);
  util::ThrowIfError(w.Commit());
}

int RunTrack(const TrackArgs& a) {
  const an::TrackReadOptions ro = TrackReadOptionsFrom(a);
  const an::DisplacementOptions o = DisplacementOptionsFrom(a);
  const std::vector<Input> inputs = CollectInputs(a.fgc, a.no_fgc);
  CheckOutDir(InputPaths(inputs), a.out,
              {"track_series.csv", "track_bands.csv", "track.json", "track_displacement.png"});
  CheckFpsGiven(a, inputs);
  Outputs outputs;  // --out's files are committed together at the end
  const std::string dir = outputs.Folder(a.out);

  const std::vector<TrackFile> files = AnalyseTrackFiles(inputs, ro, o);
  json files_json = json::object();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    PrintFileReport(inputs[k], files[k].summary.BriefReport(), files[k].summary.warnings);
    files_json[inputs[k].name] = TrackFileJson(inputs[k], files[k]);
  }
  const TrackGroups groups = TrackGroupsOf(inputs, files, o.period_s);
  const json method = TrackMethodJson(ro, a.fps, o, TrackDefaultsUsed(a, files));
  const json out = {{"method", method}, {"files", files_json}, {"groups", groups.groups}};
  outputs.Writing([&] {
    WriteTrackSeries(dir + "/track_series.csv", inputs, files, o.period_s);
    util::ThrowIfError(util::WriteFileAtomic(dir + "/track_bands.csv", groups.bands_csv));
    WriteJsonFile(dir + "/track.json", out);
  });
  RunFigure("analysis_track.py", "track_displacement.png", dir, a.out, outputs, !a.no_plot);
  outputs.Commit();
  PrintSummaryJson({{"groups", groups.groups}, {"method", method}, {"out", a.out}});
  return 0;
}

// ---------------------------------------------------------------- trials
struct TrialsArgs {
  std::string manifest, out;
  bool no_plot = false;
};

int RunTrials(const TrialsArgs& a) {
  const std::string &manifest = a.manifest, &out = a.out;
  CheckOutDir({{"--manifest", manifest}}, out, {"trials.json", "trials.png"});
  const an::TrialManifest m = util::ValueOrThrow(an::ReadTrialManifest(manifest));
  const an::TrialSummary s = an::SummariseTrials(m);
  Outputs outputs;  // --out's files are committed together at the end
  const std::string dir = outputs.Folder(out);
  json conds = json::object();
  json order = json::array();
  for (const an::ConditionRate& r : s.conditions) {
    conds[r.name] = {{"label", r.label},
                     {"successes", r.successes},
                     {"trials", r.trials},
                     {"success_rate", r.rate},
                     {"text", std::to_string(r.successes) + "/" + std::to_string(r.trials)},
                     {"wilson95", {r.wilson_low, r.wilson_high}}};
    order.push_back(r.name);
  }
  json j = {{"manifest", manifest},
            {"description", m.description},
            {"conditions", conds},
            {"order", order},
            {"fisher_exact_p", std::isnan(s.fisher_p) ? json(nullptr) : json(s.fisher_p)}};
  outputs.Writing([&] { WriteJsonFile(dir + "/trials.json", j); });
  Warn() << s.BriefReport() << "\n";
  RunFigure("analysis_trials.py", "trials.png", dir, out, outputs, !a.no_plot);
  outputs.Commit();
  PrintSummaryJson(j);
  return 0;
}

}  // namespace

void RegisterAnalysisCommands(CLI::App& app, Context& ctx) {
  CLI::App* analyse = app.add_subcommand(
      "analyse",
      "Analyse experiments: IMU attitude, track displacement, trial success rates "
      "(FGC vs No FGC, the paper's Results). Method: docs/analysis.md.");
  analyse->require_subcommand(1);

  auto att = std::make_shared<AttitudeArgs>();
  CLI::App* a = analyse->add_subcommand(
      "attitude",
      "Roll/pitch/yaw statistics per gait cycle from IMU logs (WitMotion CSV with Chinese or "
      "English header, Euler angles or quaternion; or a generic CSV: time_s + roll_deg,pitch_deg,"
      "yaw_deg (or _rad) or time_s + quaternion qw,qx,qy,qz / q0..q3; formats: docs/analysis.md). "
      "Writes DIR/attitude.json, "
      "attitude_series.csv, attitude_cycles.csv, attitude_time.png, attitude_violin.png.");
  a->add_option("--fgc", att->fgc, "IMU logs recorded with FGC")
      ->expected(1, -1)
      ->check(InputFile(InputKind::kCsvStream, "an IMU log (CSV)"));
  a->add_option("--no-fgc", att->no_fgc, "IMU logs recorded without FGC")
      ->expected(1, -1)
      ->check(InputFile(InputKind::kCsvStream, "an IMU log (CSV)"));
  a->add_option("--out", att->out, "output directory")->required();
  a->add_option(
      "--period", att->period_s,
      "gait period T in s; default: detected (autocorrelation peak in the search window)");
  a->add_option("--rate-hz", att->rate_hz, "resampling rate, Hz")->capture_default_str();
  a->add_option("--gyro-threshold", att->gyro_deg_s,
                "gait onset/end: gyro magnitude above this, deg/s")
      ->capture_default_str();
  a->add_option("--attitude-limit", att->limit_deg,
                "gait end: first |roll| or |pitch| (as logged) above this, deg (detachment)")
      ->capture_default_str();
  a->add_option("--period-min", att->pmin, "period search window start, s")->capture_default_str();
  a->add_option("--period-max", att->pmax, "period search window end, s")->capture_default_str();
  a->add_option("--rest-exclude", att->rest_exclude_s,
                "rest attitude excludes this much time before onset, s")
      ->capture_default_str();
  a->add_option("--quat-order", att->quat_order,
                "order of numbered quaternion columns (q0..q3): wxyz (scalar first) or xyzw; "
                "named ones (qw, qx, ...) must agree; default: from the header (WitMotion: wxyz)");
  a->add_flag("--no-plot", att->no_plot, "write JSON/CSV only, no PNG");
  AddFigureFormatFlag(a);
  a->callback([att, &ctx] { ctx.run = [att] { return RunAttitude(*att); }; });

  auto trk = std::make_shared<TrackArgs>();
  CLI::App* t = analyse->add_subcommand(
      "track",
      "Horizontal speed and vertical spread of the body from 2-D tracks (DLTdv xypts, "
      "`fgc track-points`, or `fgc track` CSV: its tx_mm/ty_mm are used when present). Vertical is "
      "reported positive up. Writes DIR/track.json, track_series.csv, track_bands.csv, "
      "track_displacement.png.");
  t->add_option("--fgc", trk->fgc, "tracks recorded with FGC")
      ->expected(1, -1)
      ->check(InputFile(InputKind::kCsvStream, "a track CSV (DLTdv xypts or `fgc track`)"));
  t->add_option("--no-fgc", trk->no_fgc, "tracks recorded without FGC")
      ->expected(1, -1)
      ->check(InputFile(InputKind::kCsvStream, "a track CSV (DLTdv xypts or `fgc track`)"));
  t->add_option("--fps", trk->fps,
                "camera frame rate, frames/s (required for DLTdv/xypts files; `fgc track` files "
                "carry time_s)");
  t->add_option("--out", trk->out, "output directory")->required();
  t->add_option("--period", trk->period_s, "gait period T, s (complete cycles from the run start)")
      ->capture_default_str();
  t->add_option("--mm-per-px", trk->mm_per_px,
                "image scale for pixel columns, mm/px, a number or a ratio MM/PX")
      ->capture_default_str();
  t->add_option("--tag-id", trk->tag_id, "`fgc track` files: tag to use (default: the only one)");
  t->add_option("--point", trk->point, "xypts files: point number N of ptN_cam1_X/Y")
      ->capture_default_str();
  t->add_option("--dltdv-origin", trk->dltdv_origin,
                "xypts files: pixel index of the first pixel centre, 0 (OpenCV, `fgc "
                "track-points`) or 1 (MATLAB/DLTdv8 exports)")
      ->capture_default_str();
  CLI::Option* y_up =
      t->add_flag("--y-up", trk->y_up,
                  "xypts files: y grows upwards (DLTdv8's own export, origin bottom-left)");
  CLI::Option* y_down =
      t->add_flag("--y-down", trk->y_down,
                  "xypts files: y grows downwards (image rows; default, the bundled DLTdv files)");
  y_up->excludes(y_down);
  t->add_option("--spread-percentiles", trk->percentiles,
                "vertical spread = percentile range LOW,HIGH of the detrended vertical, %")
      ->capture_default_str();
  t->add_flag("--no-plot", trk->no_plot, "write JSON/CSV only, no PNG");
  AddFigureFormatFlag(t);
  t->callback([trk, t, &ctx] {
    trk->scale_given = t->count("--mm-per-px") > 0;
    trk->period_given = t->count("--period") > 0;
    trk->origin_given = t->count("--dltdv-origin") > 0;
    ctx.run = [trk] { return RunTrack(*trk); };
  });

  auto tri = std::make_shared<TrialsArgs>();
  CLI::App* tr = analyse->add_subcommand(
      "trials",
      "Success rate per condition from a YAML manifest (conditions: [{name, label, trials: "
      "[success|failure, ...]}]), with 95 % Wilson intervals and Fisher's exact test. Writes "
      "DIR/trials.json and trials.png.");
  tr->add_option("--manifest", tri->manifest, "trial manifest YAML (e.g. data/samples/trials.yaml)")
      ->required()
      ->check(CLI::ExistingFile)
      ->check(InputFile(InputKind::kYaml, "a trial manifest (YAML)"));
  tr->add_option("--out", tri->out, "output directory")->required();
  tr->add_flag("--no-plot", tri->no_plot, "write JSON only, no PNG");
  AddFigureFormatFlag(tr);
  tr->callback([tri, &ctx] { ctx.run = [tri] { return RunTrials(*tri); }; });
}

}  // namespace fgc::cli
