// `fgc demo`: the end-to-end check with ground truth (virtual bench test of
// EF-I -> synthetic video -> AprilTag tracking -> stiffness fit -> FGC tables
// of the fitted vs the true robot). See docs/calibration.md. Then the other
// jobs of the toolkit on the bundled defaults: the FGC table (C header) and the
// predicted attitude of EF-I, the paper's analysis of the bundled real logs, and
// the stiffness from the bundled No FGC walking log validated on the FGC log.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/calib/demo.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/status.h"

namespace fgc::cli {
namespace {

struct DemoArgs {
  std::string out = "demo", robot, start_robot;
  int cases = 24, frames = 6, width = 1280, height = 720, seed = 1, supersample = 3;
  double noise = 2.0, mass_kg = 0.1;
  double foot_tag_mm = 0.0;            // 0 = chain default
  double plan_joint_stiffness = -1.0;  // < 0 = chain default
  int soft_frames = 0;                 // 0 = chain default
  std::string video = "bench.avi";
  bool skip_samples = false;
  bool skip_soft_servo = false;
};

bool IsDefaultRobot(const std::string& path) {
  std::error_code e1, e2;
  const auto a = std::filesystem::weakly_canonical(path, e1);
  const auto b = std::filesystem::weakly_canonical(DefaultRobotPath(), e2);
  return !e1 && !e2 && a == b;
}

// Options of one chain: the EF-I chain from the flags, or the soft-servo chain
// (calib::SoftServoDemoOptions) with the flags that were given on top.
calib::DemoOptions ChainOptions(const DemoArgs& a, const std::string& truth, const std::string& out,
                                const std::string& shown, bool soft) {
  calib::DemoOptions opt = soft ? calib::SoftServoDemoOptions(DataDir()) : calib::DemoOptions{};
  opt.truth_robot_path = truth;
  opt.out_dir = out;
  opt.recorded_out_dir = shown;
  opt.provenance = RunProvenance();
  opt.num_cases = a.cases;
  if (!soft) {
    opt.mass_kg = a.mass_kg;
    opt.video.frames_per_segment = a.frames;
  } else if (a.soft_frames > 0) {
    opt.video.frames_per_segment = a.soft_frames;
  }
  opt.width = a.width;
  opt.height = a.height;
  opt.video.render.noise_sigma = a.noise;
  opt.video.render.seed = static_cast<uint64_t>(a.seed);
  opt.video.render.supersample = a.supersample;
  opt.video.video_file = a.video;
  if (a.foot_tag_mm > 0) opt.foot_tag_size_m = a.foot_tag_mm * 1e-3;
  if (!a.start_robot.empty()) opt.start_robot_path = a.start_robot;
  if (a.plan_joint_stiffness >= 0) opt.plan_joint_stiffness_Nm_per_rad = a.plan_joint_stiffness;
  opt.log = [](const std::string& m) { Warn() << "demo: " << m << std::endl; };
  opt.video.progress = ShowProgress();
  ThrowIfInvalidOptions(opt.Validate(), {{"num_cases", "--cases"},
                                         {"video.frames_per_segment", "--frames"},
                                         {"width", "--width"},
                                         {"height", "--height"},
                                         {"video.render.noise_sigma", "--noise"},
                                         {"video.render.supersample", "--supersample"},
                                         {"video.video_file", "--video"},
                                         {"mass_kg", "--mass-kg"},
                                         {"foot_tag_size_m", "--foot-tag-mm"},
                                         {"out_dir", "--out"}});
  return opt;
}

// Figures of one chain (written in `out`, shown as `shown`) and its lines on stdout. False when
// a figure failed (one line on stderr).
bool ReportChain(const std::string& out, const std::string& shown, const calib::DemoSummary& s) {
  bool figures_ok = true;
  auto figure = [&](const std::string& script, std::vector<std::string> args) {
    try {
      const std::string png = args.back();
      RunPython(ScriptsDir() + "/plots/" + script, args, shown + png.substr(out.size()));
    } catch (const util::Error& e) {
      std::cerr << "demo: " << e.what() << "\n";
      figures_ok = false;
    }
  };
  figure("calib_fit.py", {out + "/report/cases.csv", out + "/report/report.json",
                          out + "/report/measured_vs_predicted.png"});
  figure("calib_compensation.py", {out + "/compensation_compare.csv", out + "/summary.json",
                                   out + "/compensation_compare.png"});
  Info() << "demo: " << s.fit.summary.BriefReport() << "\n";
  if (!s.fit.fit_quality.ok) Info() << "  WARNING: " << s.fit.warnings.front() << "\n";
  for (const auto& [name, e] : s.parameter_errors_pct)
    Info() << "  " << name << ": error " << e << " %"
           << (s.truth_in_ci95.at(name) ? "" : "  (truth outside 95% CI)") << "\n";
  for (const calib::ParameterEstimate& p : s.fit.parameters)
    if (!p.identifiable)
      Info() << "  " << p.name << ": not identifiable (held at " << p.value << " " << p.unit
             << ")\n";
  if (s.rotation_noise_deg_per_frame > 0)
    Info() << "  foot rotation noise per frame: " << s.rotation_noise_deg_per_frame << " deg\n";
  Info() << "  compensation max diff (fitted vs true table): " << s.compensation_max_diff_mm
         << " mm\n";
  Info() << "demo: " << (s.passed ? "PASSED" : "FAILED")
         << " (identifiable parameters within 5 %, compensation within 0.2 mm); report in " << shown
         << "/summary.json\n";
  return figures_ok;
}

// `fgc ARGS` run in this process as main() runs it -- a fresh CLI::App with every subcommand, the
// same parsing, error lines ("fgc: error: ...") and exit codes -- with its stdout and stderr in
// `log_path`: the very subcommand a user would run, without starting another fgc. Its figures go
// to the demo's SharedFigureProcess. Interrupted propagates (the demo stops).
int RunStep(const std::vector<std::string>& args, const std::string& log_path) {
  const RedirectedOutput log(log_path);
  const ScopedOutputLevel level(OutputLevel::kNormal);  // the log is the same at every level
  CLI::App app{"fgc"};
  app.require_subcommand(1);
  Context ctx;
  RegisterAllCommands(app, ctx);
  std::vector<std::string> words = {"fgc"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  // The step's reports record the step's own command line and inputs, then the demo's again.
  const ScopedRunRecord record(static_cast<int>(argv.size()), argv.data());
  auto error = PrintError;
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return error(e.what(), /*usage=*/true);
  } catch (const UsageError& e) {
    return error(e.what(), /*usage=*/true);
  }
  try {
    RejectEmptyValues(app);
    return ctx.run();
  } catch (const Interrupted&) {
    throw;
  } catch (const UsageError& e) {
    return error(e.what(), /*usage=*/true);
  } catch (const std::exception& e) {
    return error(e.what(), /*usage=*/false);
  }
}

// Paths under `out` (a step's view of the staging folder) in a step's JSON product, recorded as
// under `shown`, where they will be once the folder is swapped in (validate.json's robot and
// mount_yaw_source; DemoOptions::recorded_out_dir does the same for the chain's report.json).
void RecordFinalPaths(const std::string& json_path, const std::string& out,
                      const std::string& shown) {
  if (out == shown) return;
  std::ifstream in(json_path);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return;  // (the step failed; its log says why)
  bool changed = false;
  const std::string prefix = out + "/";
  auto walk = [&](auto&& self, nlohmann::json& v) -> void {
    if (v.is_string()) {
      const std::string& text = v.get_ref<const std::string&>();
      if (text.rfind(prefix, 0) == 0) {
        v = shown + "/" + text.substr(prefix.size());
        changed = true;
      }
    } else if (v.is_structured()) {
      for (nlohmann::json& item : v) self(self, item);
    }
  };
  walk(walk, j);
  if (changed) WriteJsonFile(json_path, j);
}

struct Step {
  std::string name;
  std::vector<std::string> args;  // subcommand and flags
  std::string output;             // main product, relative to DIR
};

// The remaining jobs of the toolkit on the bundled defaults, run as subcommands in this process
// (into `out`, shown as `shown`). A step interrupted by SIGINT/SIGTERM throws Interrupted.
nlohmann::json RunProductSteps(const std::string& out, const std::string& shown,
                               const std::string& robot, bool* all_ok) {
  const std::string s = DataDir() + "/samples";
  util::ThrowIfError(util::EnsureDirectory(out + "/fgc"));
  util::ThrowIfError(util::EnsureDirectory(out + "/samples"));
  util::ThrowIfError(util::EnsureDirectory(out + "/walk"));
  const std::vector<Step> steps = {
      {"compensation table (C header)",
       {"compensate", "--robot", robot, "--gait", "ambling", "--period", "8", "--format",
        "c-header", "--out", out + "/fgc/compensation_ef1.h"},
       "fgc/compensation_ef1.h"},
      {"compensation table (CSV)",
       {"compensate", "--robot", robot, "--gait", "ambling", "--period", "8", "--format", "csv",
        "--out", out + "/fgc/compensation_ef1.csv"},
       "fgc/compensation_ef1.csv"},
      {"predicted attitude with/without FGC",
       {"simulate", "--robot", robot, "--gait", "ambling", "--period", "8", "--out",
        out + "/fgc/simulate"},
       "fgc/simulate/fgc_simulate.png"},
      {"attitude analysis of the bundled IMU logs",
       {"analyse", "attitude", "--fgc", s + "/imu/XYZ_forwardNew_2.csv", "--no-fgc",
        s + "/imu/XYZ_no_1.csv", "--out", out + "/samples/attitude"},
       "samples/attitude/attitude.json"},
      {"displacement analysis of the bundled DLTdv tracks",
       {"analyse", "track", "--fgc", s + "/dltdv/data_10xypts.csv", "--no-fgc",
        s + "/dltdv/data_03_1xypts.csv", "--fps", "60", "--out", out + "/samples/track"},
       "samples/track/track.json"},
      {"trial success rates",
       {"analyse", "trials", "--manifest", s + "/trials.yaml", "--out", out + "/samples/trials"},
       "samples/trials/trials.json"},
      // The walking logs are EF-I's: the walking fit always uses EF-I's file.
      {"stiffness from the bundled No FGC walking log (calibrate-walk)",
       {"calibrate-walk", "--robot", DefaultRobotPath(), "--imu", s + "/imu/XYZ_no_1.csv",
        "--no-fgc", "--gait", "ambling", "--period", "8.04", "--fit-mount-yaw", "--out",
        out + "/walk/fitted_walk.yaml", "--report", out + "/walk/calibrate"},
       "walk/calibrate/report.json"},
      {"prediction of the bundled FGC log by the walking fit (validate)",
       {"validate", "--robot", out + "/walk/fitted_walk.yaml", "--table-robot", DefaultRobotPath(),
        "--imu", s + "/imu/XYZ_forwardNew_2.csv", "--fgc", "--period", "8.04", "--walk-report",
        out + "/walk/calibrate/report.json", "--out", out + "/walk/validate_fgc"},
       "walk/validate_fgc/validate.json"},
      {"markerless tracking of the bundled real clip",
       {"track-points", s + "/video/ef1_fgc_underside.mp4", "--first", "72", "--seed", "72:366:178",
        "--seed", "72:81.7:79.7", "--out", out + "/samples/markerless_xypts.csv", "--overlay",
        out + "/samples/markerless_overlay.mp4"},
       "samples/markerless_xypts.csv"},
  };
  util::ThrowIfError(util::EnsureDirectory(out + "/logs"));
  nlohmann::json products = nlohmann::json::array();
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Step& st = steps[k];
    Warn() << "demo: [" << k + 1 << "/" << steps.size() << "] " << st.name << std::endl;
    const std::string log_name = "/logs/" + std::to_string(k + 1) + "_" + st.args[0] + ".log";
    const bool ok = RunStep(st.args, out + log_name) == 0;
    if (ok && st.output.size() > 5 && st.output.compare(st.output.size() - 5, 5, ".json") == 0)
      RecordFinalPaths(out + "/" + st.output, out, shown);
    if (!ok) {
      *all_ok = false;
      std::cerr << "demo: step failed (" << st.name << "), see " << shown + log_name << "\n";
    }
    products.push_back(
        {{"step", st.name}, {"ok", ok}, {"output", st.output}, {"log", shown + log_name}});
  }
  return products;
}

// Flag checks (exit 2 before anything runs).
void CheckDemoArgs(const DemoArgs& a) {
  if (a.cases < 6) throw UsageError("--cases: expected >= 6 (six link parameters)");
  if (a.frames < 3) throw UsageError("--frames: expected >= 3 frames per segment");
  if (a.width < 320 || a.height < 240)
    throw UsageError("--width/--height: expected at least 320x240 px");
  if (!(a.noise >= 0)) throw UsageError("--noise: expected >= 0 grey levels");
  if (!(a.mass_kg > 0)) throw UsageError("--mass-kg: expected > 0 kg");
  if (a.supersample < 1) throw UsageError("--supersample: expected >= 1");
  if (!(a.foot_tag_mm >= 0) || a.foot_tag_mm > 200)
    throw UsageError("--foot-tag-mm: expected 0 < mm <= 200 (0 = default)");
  if (!std::isfinite(a.plan_joint_stiffness))
    throw UsageError("--plan-joint-stiffness: expected a finite value, N m/rad");
  if (a.soft_frames < 0 || (a.soft_frames > 0 && a.soft_frames < 3))
    throw UsageError("--soft-frames: expected >= 3 frames per segment");
}

// Whether the staged DIR replaces DIR. Everything goes into a staging folder beside DIR, swapped
// in at the end: an interrupted or failed run leaves DIR as it was (an earlier demo's
// summary.json never sits beside a new plan). A DIR holding other files (no summary.json) gets
// the new files merged in instead.
bool ReplacesOut(const std::string& out) {
  std::error_code ec;
  return !std::filesystem::exists(out, ec) ||
         (std::filesystem::is_directory(out, ec) &&
          (std::filesystem::is_empty(out, ec) ||
           std::filesystem::exists(out + "/summary.json", ec)));
}

// A summary.json a chain wrote.
nlohmann::json ReadSummary(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json summary = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (summary.is_discarded()) throw util::Error(path + ": cannot re-read the summary");
  return summary;
}

// The soft-servo chain into DIR/soft_servo (`dir` staged): its summary.json; its figures and
// acceptance are and-ed into *figures_ok and *chains_ok.
nlohmann::json RunSoftServoChain(const DemoArgs& a, const Outputs& outputs, const std::string& dir,
                                 bool* figures_ok, bool* chains_ok) {
  const std::string soft_dir = dir + "/soft_servo";
  Warn() << "demo: soft-servo chain (data/robots/soft_servo_example.yaml from ef1.yaml)"
         << std::endl;
  calib::DemoSummary ss;
  outputs.Writing([&] {
    ss = util::ValueOrThrow(calib::RunDemo(ChainOptions(
        a, DataDir() + "/robots/soft_servo_example.yaml", soft_dir, a.out + "/soft_servo", true)));
  });
  *figures_ok = ReportChain(soft_dir, a.out + "/soft_servo", ss) && *figures_ok;
  *chains_ok = *chains_ok && ss.passed;
  return ReadSummary(soft_dir + "/summary.json");
}

// The soft-servo chain's summary (and its acceptance) into the main chain's summary.json.
void AddSoftServoToSummary(const std::string& summary_path, nlohmann::json soft) {
  nlohmann::json summary = ReadSummary(summary_path);
  summary["soft_servo"] = soft;
  summary["acceptance"]["soft_servo_passed"] = soft["acceptance"]["passed"];
  WriteJsonFile(summary_path, summary);
}

// The other products (RunProductSteps) into summary.json (written by the chain).
void AddProductsToSummary(const std::string& summary_path, const nlohmann::json& products) {
  nlohmann::json summary = ReadSummary(summary_path);
  summary["products"] = products;
  WriteJsonFile(summary_path, summary);
}

void PrintProducts(const std::string& shown, const nlohmann::json& products) {
  for (const auto& p : products)
    Info() << "  " << (p["ok"].get<bool>() ? "ok    " : "FAILED") << " "
           << p["step"].get<std::string>() << ": " << shown << "/" << p["output"].get<std::string>()
           << "\n";
}

int RunDemoCommand(const DemoArgs& a) {
  CheckDemoArgs(a);
  const std::string truth = a.robot.empty() ? DefaultRobotPath() : a.robot;
  const bool soft_truth = !IsDefaultRobot(truth);  // another robot: fit it from EF-I's file
  const SharedFigureProcess figures;               // every figure of the demo in one python3
  Outputs outputs;
  const std::string dir = outputs.Folder(a.out, ReplacesOut(a.out));
  calib::DemoSummary s;  // (errors name DIR, not the staging folder)
  outputs.Writing([&] {
    s = util::ValueOrThrow(calib::RunDemo(ChainOptions(a, truth, dir, a.out, soft_truth)));
  });
  bool figures_ok = ReportChain(dir, a.out, s);
  bool chains_ok = s.passed;
  // Plain `fgc demo` also runs the soft-servo chain into DIR/soft_servo.
  if (!soft_truth && !a.skip_soft_servo)
    AddSoftServoToSummary(dir + "/summary.json",
                          RunSoftServoChain(a, outputs, dir, &figures_ok, &chains_ok));
  bool products_ok = true;
  if (!a.skip_samples) {
    const nlohmann::json products = RunProductSteps(dir, a.out, truth, &products_ok);
    AddProductsToSummary(dir + "/summary.json", products);
    outputs.Commit();
    PrintProducts(a.out, products);
  }
  outputs.Commit();  // (after the products, if any)
  if (!chains_ok) QuietFailure("demo: FAILED (acceptance); see " + a.out + "/summary.json");
  return chains_ok && products_ok && figures_ok ? 0 : 1;
}

}  // namespace

void RegisterDemoCommands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* d = app.add_subcommand(
      "demo",
      "End-to-end check with ground truth: plan a bench test of EF-I, simulate it with the true "
      "stiffness, render it as a synthetic tag video (noise, MJPG compression), track it, fit the "
      "stiffness, and compare the FGC compensation table of the fitted robot with the true one. "
      "Writes DIR/summary.json (parameter_errors_pct, compensation_max_diff_mm), figures, tables, "
      "fitted YAML. Exit 0 when the acceptance holds.");
  d->add_option("--out", a->out,
                "Output folder (default demo), written at the end: an earlier demo's folder (one "
                "with summary.json) is replaced, another folder gets the files added");
  AddFigureFormatFlag(d);
  d->add_option("--robot", a->robot, "Robot with the TRUE stiffness (default data/robots/ef1.yaml)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
  d->add_option("--cases", a->cases, "Bench cases to plan and film (default 24)");
  d->add_option("--frames", a->frames,
                "Frames per steady segment, unloaded and loaded (default 6)");
  d->add_option("--width", a->width, "Video width, px (default 1280)");
  d->add_option("--height", a->height, "Video height, px (default 720)");
  d->add_option("--noise", a->noise, "Sensor noise sigma, grey levels (default 2)");
  d->add_option("--supersample", a->supersample, "Render supersampling per axis (default 3)");
  d->add_option("--mass-kg", a->mass_kg, "Hung mass per case, kg (default 0.1)");
  d->add_option("--seed", a->seed, "Noise seed (default 1)");
  d->add_option("--video", a->video,
                "Video file name in DIR; extension picks the codec (default bench.avi = MJPG)");
  d->add_option("--start-robot", a->start_robot,
                "Robot whose stiffness the fit starts from (default: EF-I's file when --robot is "
                "another robot, else EF-I with every link at 500 N/m)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
  d->add_option("--foot-tag-mm", a->foot_tag_mm,
                "Foot tag edge, mm (default 12; 20 for a robot other than EF-I and the "
                "soft-servo chain)");
  d->add_option("--plan-joint-stiffness", a->plan_joint_stiffness,
                "Joint stiffness the plan assumes, N m/rad (default: the start robot's; 5 for a "
                "robot other than EF-I and the soft-servo chain)");
  d->add_option("--soft-frames", a->soft_frames,
                "Frames per segment of the soft-servo chain (default 10)");
  d->add_flag("--skip-soft-servo", a->skip_soft_servo,
              "Plain demo: skip the soft-servo chain (DIR/soft_servo)");
  d->add_flag("--skip-samples", a->skip_samples,
              "Only the calibration chain: skip the FGC table/simulation and the analysis of "
              "the bundled real logs");
  d->callback([a, &ctx] { ctx.run = [a] { return RunDemoCommand(*a); }; });
}

}  // namespace fgc::cli
