// Subcommands of the walking-log calibration (calib/walk_fit.h):
//   calibrate-walk  fit the stiffness combinations a walking IMU log identifies (+ nuisance),
//   validate        predict logs the fit did not use and report the error per phase.
// Both fold the logs with fgc::analysis (FoldAttitude) and predict with calib::WalkModel.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/fgc_flags.h"
#include "fgc/analysis/attitude.h"
#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/phase_attitude.h"
#include "fgc/calib/report.h"
#include "fgc/calib/walk_fit.h"
#include "fgc/calib/walk_report.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/progress.h"
#include "fgc/util/units.h"

namespace fgc::cli {
namespace {

namespace an = fgc::analysis;
using nlohmann::json;

// Flags both commands share.
struct WalkArgs {
  std::string robot, table_robot;
  std::vector<std::string> imu;
  std::string quat_order;  // --quat-order: wxyz | xyzw; empty = from the header
  bool fgc = false, no_fgc = false;
  GaitFlags gait;
  QpFlags qp;
  CLI::Option* period_option = nullptr;
  int bins = 64;
  int samples_per_phase = 1;
  double mount_yaw_deg = 0.0;
  CLI::Option* mount_yaw_option = nullptr;
  bool fit_mount_yaw = false, fit_yaw = false, no_phase_shift = false, no_rest_zeroing = false;
  std::string loss = "huber";
  double loss_scale_deg = 1.0;
  bool json = false, no_plot = false;

  void Add(CLI::App* c) {
    c->add_option("--robot", robot, robot_help);
    c->add_option("--imu", imu,
                  "IMU log(s): WitMotion CSV, or a generic CSV time_s + roll_deg,pitch_deg,yaw_deg "
                  "(or _rad) or + quaternion columns (docs/analysis.md); all recorded in the "
                  "condition --fgc/--no-fgc")
        ->required();
    c->add_option("--quat-order", quat_order,
                  "order of numbered quaternion columns (q0..q3) in --imu: wxyz or xyzw "
                  "(default: from the header; as analyse attitude)");
    c->add_flag("--fgc", fgc,
                "the logs were recorded with FGC (the model applies the table's offsets)");
    c->add_flag("--no-fgc", no_fgc, "the logs were recorded without FGC (default)");
    gait.Add(c);
    period_option = c->get_option("--period");
    period_option->description(
        "gait cycle T (s) for folding and for the gait model; default: detected per log "
        "(autocorrelation, as analyse attitude; the gait uses their mean)");
    qp.Add(c);
    c->add_option("--table-robot", table_robot,
                  "robot the FGC table of --fgc logs was computed with (default: --robot; the "
                  "table holds commands, it does not follow the fitted stiffness)");
    c->add_option("--samples-per-phase", samples_per_phase,
                  "FGC table sampling instants per gait phase (default 1, the paper's)");
    c->add_option("--bins", bins, "phase bins per cycle (default 64)");
    mount_yaw_option = c->add_option("--mount-yaw-deg", mount_yaw_deg,
                                     "IMU mounting yaw: turns the model's roll/pitch into the "
                                     "sensor's axes (deg, default 0 = sensor x along body x)");
    c->add_flag("--fit-mount-yaw", fit_mount_yaw,
                "fit the IMU mounting yaw (shared by all logs; start search over 360 deg)");
    c->add_flag("--fit-yaw", fit_yaw,
                "also fit the yaw bins (per log a yaw offset and a yaw drift, deg/min)");
    c->add_flag("--no-phase-shift", no_phase_shift,
                "hold the phase shift at 0 (the detected onset is gait time 0)");
    c->add_flag("--no-rest-zeroing", no_rest_zeroing,
                "keep roll/pitch as logged instead of subtracting the rest attitude");
    c->add_option("--loss", loss, "robust loss: huber (default), cauchy or none");
    c->add_option("--loss-scale-deg", loss_scale_deg,
                  "robust-loss scale, deg of attitude error per bin (default 1)");
    c->add_flag("--no-plot", no_plot, "no figure (no python3/matplotlib needed)");
    AddFigureFormatFlag(c);
  }
  std::string robot_help = "robot YAML (default bundled EF-I)";
};

struct Loaded {
  model::RobotModel robot, table_robot;
  std::unique_ptr<Gait> gait;
  std::unique_ptr<calib::WalkModel> model;
  std::vector<calib::WalkLog> logs;
  std::vector<std::string> paths;
  double period_s = 0;
  bool period_detected = false;
};

// Flag checks that need no file (exit 2 before anything is read).
void CheckFlags(const WalkArgs& a) {
  if (a.fgc && a.no_fgc) throw UsageError("--fgc/--no-fgc: give one of them, not both");
  GaitType type;
  if (!FromString(a.gait.gait, &type))
    throw UsageError("--gait: expected ambling or trot, got '" + a.gait.gait + "'");
  if (a.period_option->count() > 0 && (!(a.gait.period_s > 0) || !(a.gait.period_s <= 1e4)))
    throw UsageError("--period: expected a positive time (s), at most 10000 s");
  if (a.bins < 4 || a.bins > 10000) throw UsageError("--bins: expected 4..10000 phase bins");
  if (a.samples_per_phase < 1 || a.samples_per_phase > 1000)
    throw UsageError("--samples-per-phase: expected an integer in 1..1000");
  if (!std::isfinite(a.mount_yaw_deg)) throw UsageError("--mount-yaw-deg: expected a finite angle");
  if (!(a.loss_scale_deg > 0) || !std::isfinite(a.loss_scale_deg))
    throw UsageError("--loss-scale-deg: expected a finite value > 0 deg");
  calib::RobustLoss l;
  if (!calib::FromString(a.loss, &l))
    throw UsageError("--loss: expected huber, cauchy or none, got '" + a.loss + "'");
  an::QuatOrder order;
  if (!a.quat_order.empty() && !an::FromString(a.quat_order, &order))
    throw UsageError("--quat-order: expected wxyz or xyzw, got '" + a.quat_order + "'");
  (void)a.qp.Options();  // throws on bad --s/--alpha/--bound/--angle-deg
  std::map<std::string, std::string> seen;
  for (const std::string& p : a.imu) {
    if (!std::filesystem::exists(p)) throw UsageError("--imu: no such file: " + p);
    const std::string name = std::filesystem::path(p).filename().string();
    if (seen.count(name))
      throw UsageError("--imu: two logs share the file name '" + name + "' (" + seen[name] + ", " +
                       p + "); results are keyed by file name, rename one");
    seen[name] = p;
  }
}

calib::WalkFitOptions FitOptions(const WalkArgs& a) {
  calib::WalkFitOptions o;
  o.model.table.compensator.forces = a.qp.Options();
  o.model.table.samples_per_phase = a.samples_per_phase;
  calib::FromString(a.loss, &o.loss);
  o.loss_scale_deg = a.loss_scale_deg;
  o.fit_yaw = a.fit_yaw;
  o.fit_mount_yaw = a.fit_mount_yaw;
  o.mount_yaw_rad = a.mount_yaw_deg / util::kDegPerRad;
  o.fit_phase_shift = !a.no_phase_shift;
  ThrowIfInvalidOptions(o.Validate(), {{"model.table.samples_per_phase", "--samples-per-phase"},
                                       {"loss_scale_deg", "--loss-scale-deg"},
                                       {"mount_yaw_rad", "--mount-yaw-deg"}});
  return o;
}

// Reads and folds the logs, builds the gait and the model.
Loaded Load(const WalkArgs& a, const calib::WalkFitOptions& fo) {
  Loaded L;
  const std::string robot_path = a.robot.empty() ? DefaultRobotPath() : a.robot;
  L.robot = LoadRobotFile(robot_path);
  L.table_robot = a.table_robot.empty() ? L.robot : LoadRobotFile(a.table_robot);
  an::AttitudeOptions ao;
  ao.period_s = a.period_option->count() > 0 ? a.gait.period_s : 0.0;
  ao.zero_rest = !a.no_rest_zeroing;
  an::PhaseFoldOptions po;
  po.bins = a.bins;
  ThrowIfInvalidOptions(ao.Validate(), {{"period_s", "--period"}});
  ThrowIfInvalidOptions(po.Validate(), {{"bins", "--bins"}});
  an::ImuReadOptions read;
  if (!a.quat_order.empty()) an::FromString(a.quat_order, &read.quat_order);  // CheckFlags'd
  double period_sum = 0;
  util::Progress progress("fold", a.imu.size(), "logs");
  if (!ShowProgress()) progress.set_enabled(false);
  for (std::size_t k = 0; k < a.imu.size(); ++k) {
    const an::ImuLog log = util::ValueOrThrow(an::ReadImuLog(a.imu[k], read));
    const an::AttitudeSummary s = util::ValueOrThrow(an::AnalyseAttitude(log, ao));
    an::PhaseAttitude f = util::ValueOrThrow(an::FoldAttitude(s, po));
    for (const std::string& w : s.warnings) Warn() << "warning: " << a.imu[k] << ": " << w << "\n";
    for (const std::string& w : f.warnings) Warn() << "warning: " << a.imu[k] << ": " << w << "\n";
    Warn() << s.BriefReport() << "\n";
    period_sum += s.period_s;
    L.period_detected = L.period_detected || s.period_detected;
    calib::WalkLog wl;
    wl.name = std::filesystem::path(a.imu[k]).filename().string();
    wl.fgc = a.fgc;
    wl.phases = std::move(f);
    L.logs.push_back(std::move(wl));
    L.paths.push_back(a.imu[k]);
    progress.Update(k + 1);
  }
  progress.Finish();
  GaitFlags g = a.gait;
  g.period_s = period_sum / a.imu.size();
  L.period_s = g.period_s;
  L.gait = std::make_unique<Gait>(g.Make(L.robot));
  L.model = std::make_unique<calib::WalkModel>(
      util::ValueOrThrow(calib::WalkModel::Create(L.robot, *L.gait, fo.model, &L.table_robot)));
  return L;
}

void Figure(const Outputs& outputs, const std::string& dir, const std::string& shown,
            const std::string& summary_json, const std::string& png, const std::string& title) {
  outputs.Writing([&] {
    RunPython(ScriptsDir() + "/plots/walk_fit.py",
              {dir + "/phase_fit.csv", dir + "/" + summary_json, dir + "/" + png, title},
              shown + "/" + png, "; nothing written (--no-plot skips the figure)");
  });
}

// ---------------------------------------------------------------- calibrate-walk
struct CalibrateWalkArgs : WalkArgs {
  std::string out, report, prior_robot, prior_report;
  double prior_rel_sigma = 0.1, identifiable_rel_std = 0.05, max_chi2_per_dof = 4.0;
};

// Flag checks and inputs vs outputs (exit 2 before anything is read).
void CheckCalibrateWalkArgs(const CalibrateWalkArgs& a) {
  CheckFlags(a);
  if (!(a.prior_rel_sigma > 0) || !std::isfinite(a.prior_rel_sigma))
    throw UsageError("--prior-rel-sigma: expected a finite value > 0");
  if (!(a.identifiable_rel_std > 0) || !std::isfinite(a.identifiable_rel_std))
    throw UsageError("--identifiable-rel-std: expected a finite value > 0");
  if (!(a.max_chi2_per_dof > 0) || !std::isfinite(a.max_chi2_per_dof))
    throw UsageError("--max-chi2-per-dof: expected a finite value > 0");
  if (!a.prior_report.empty() && a.prior_robot.empty())
    throw UsageError("--prior-report: needs --prior-robot (the bench-fitted robot)");
  std::vector<PathArg> in = {{"--robot", a.robot.empty() ? DefaultRobotPath() : a.robot},
                             {"--table-robot", a.table_robot},
                             {"--prior-robot", a.prior_robot},
                             {"--prior-report", a.prior_report}};
  for (const std::string& p : a.imu) in.push_back({"--imu", p});
  std::vector<PathArg> out = {{"--out", a.out}, {"--report", a.report}};
  if (!a.report.empty())
    for (const char* f : {"report.json", "parameters.csv", "phase_fit.csv", "combinations.csv",
                          "phase_attitude.csv", "measured_vs_predicted.png"})
      out.push_back({"--report", a.report + "/" + f});
  CheckOutputsAreNotInputs(in, out);
}

calib::WalkFitOptions CalibrateWalkOptionsFrom(const CalibrateWalkArgs& a) {
  calib::WalkFitOptions fo = FitOptions(a);
  fo.prior_rel_sigma = a.prior_rel_sigma;
  fo.identifiable_max_rel_std = a.identifiable_rel_std;
  fo.max_chi2_per_dof = a.max_chi2_per_dof;
  return fo;
}

// The bench-fitted robot (and its report's std_log) as the prior; null without --prior-robot.
std::unique_ptr<calib::WalkPrior> LoadPrior(const CalibrateWalkArgs& a) {
  if (a.prior_robot.empty()) return nullptr;
  auto prior = std::make_unique<calib::WalkPrior>();
  prior->robot = LoadRobotFile(a.prior_robot);
  prior->source = a.prior_robot;
  if (!a.prior_report.empty())
    prior->std_log = util::ValueOrThrow(calib::ReadParameterStdLog(a.prior_report));
  return prior;
}

calib::WalkReportInputs ReportInputsOf(const CalibrateWalkArgs& a, const Loaded& L) {
  calib::WalkReportInputs in;
  in.robot_path = a.robot.empty() ? DefaultRobotPath() : a.robot;
  in.table_robot_path = a.table_robot;
  in.prior_robot_path = a.prior_robot;
  in.prior_report_path = a.prior_report;
  in.imu_paths = L.paths;
  in.gait = a.gait.gait;
  in.period_s = L.period_s;
  in.period_detected = L.period_detected;
  return in;
}

// The stiffness combinations on stdout: those fitted without a prior or identifiable; the rest
// is counted (report.json lists all).
void PrintCombinations(const calib::WalkFitResult& res) {
  int hidden = 0;
  for (const calib::StiffnessCombination& c : res.combinations) {
    if (!c.identifiable && !(c.fitted && !res.summary.prior)) {
      ++hidden;
      continue;
    }
    Info() << "  combination (singular value " << c.singular_value << ", log std " << c.log_std
           << (c.identifiable ? "" : ", NOT identifiable") << "): factor " << std::exp(c.shift_log);
    if (std::isfinite(c.shift_log_std))
      Info() << " (95% " << std::exp(c.shift_log - 1.96 * c.shift_log_std) << " .. "
             << std::exp(c.shift_log + 1.96 * c.shift_log_std) << ")";
    Info() << " along";
    for (std::size_t k = 0; k < 3 && k < c.components.size(); ++k)
      Info() << (k ? " +" : "") << " " << c.components[k].second << "*log(" << c.components[k].first
             << ")";
    Info() << "\n";
  }
  if (hidden > 0)
    Info() << "  (" << hidden << " more stiffness directions not identifiable"
           << (res.summary.prior ? ": their values come from the prior" : ": held at the start")
           << "; see report.json stiffness_combinations)\n";
}

void PrintParameters(const std::vector<calib::ParameterEstimate>& parameters) {
  for (const calib::ParameterEstimate& p : parameters) {
    Info() << "  " << p.name << " = " << p.value << " " << p.unit;
    if (p.fixed)
      Info() << "  (held)";
    else
      Info() << "  (95% " << p.ci95_low << " .. " << p.ci95_high
             << (p.note.empty() ? ")" : ", conditional)");
    if (!p.fixed && !p.identifiable && p.unit.rfind("N m", 0) == 0)
      Info() << "  not identifiable alone";
    Info() << "\n";
  }
}

// The text report of calibrate-walk (without --json) on stdout.
void PrintCalibrateWalk(const CalibrateWalkArgs& a, const calib::WalkFitResult& res) {
  if (!res.fit_quality.ok) Info() << "WARNING: " << TerminalSafe(res.warnings.front()) << "\n";
  Info() << "calibrate-walk: " << res.summary.BriefReport() << "\n";
  PrintCombinations(res);
  PrintParameters(res.parameters);
  Info() << "  phase rms roll " << res.phase_rms_rad[0] * util::kDegPerRad << " pitch "
         << res.phase_rms_rad[1] * util::kDegPerRad << " deg; chi2/dof "
         << res.fit_quality.chi2_per_dof << (res.fit_quality.ok ? " (ok)" : " (NOT ok)") << "\n";
  for (std::size_t k = res.fit_quality.ok ? 0 : 1; k < res.warnings.size(); ++k)
    Info() << "  warning: " << TerminalSafe(res.warnings[k]) << "\n";
  Info() << "wrote " << a.out << (a.report.empty() ? "" : " and " + a.report + "/report.json")
         << "\n";
}

int RunCalibrateWalk(const CalibrateWalkArgs& a) {
  CheckCalibrateWalkArgs(a);
  Outputs outputs;  // fitted robot + report folder, committed together at the end
  const std::string out_tmp = outputs.File(a.out);
  const std::string report_dir = a.report.empty() ? "" : outputs.Folder(a.report);
  const calib::WalkFitOptions fo = CalibrateWalkOptionsFrom(a);
  Loaded L = Load(a, fo);
  const std::unique_ptr<calib::WalkPrior> prior = LoadPrior(a);
  calib::WalkFitResult res =
      util::ValueOrThrow(calib::FitWalk(L.robot, *L.model, L.logs, fo, prior.get()));
  const calib::WalkReportInputs in = ReportInputsOf(a, L);
  outputs.ThrowIfError(model::SaveRobot(res.fitted, out_tmp, RunProvenance()));
  if (!a.report.empty()) {
    outputs.ThrowIfError(calib::WriteWalkReport(res, fo, in, L.logs, report_dir, RunProvenance()));
    if (!a.no_plot)
      Figure(outputs, report_dir, a.report, "report.json", "measured_vs_predicted.png",
             "calibrate-walk: measured vs fitted model");
  }
  outputs.Commit();
  if (a.json) {
    if (!res.fit_quality.ok)
      Warn() << "fgc calibrate-walk: warning: " << res.warnings.front() << "\n";
    PrintJson(calib::WalkReportJson(res, fo, in));
  } else {
    PrintCalibrateWalk(a, res);
  }
  if (!res.summary.converged) QuietFailure("calibrate-walk: " + res.summary.BriefReport());
  return res.summary.converged ? 0 : 1;
}

// ---------------------------------------------------------------- validate
struct ValidateArgs : WalkArgs {
  std::string out, walk_report, nuisance = "fit";
};

// Flag checks and inputs vs outputs (exit 2 before anything is read).
void CheckValidateArgs(const ValidateArgs& a) {
  CheckFlags(a);
  if (a.nuisance != "fit" && a.nuisance != "zero")
    throw UsageError("--nuisance: expected fit or zero, got '" + a.nuisance + "'");
  if (a.robot.empty()) throw UsageError("--robot: required (the fitted robot to validate)");
  std::vector<PathArg> in = {
      {"--robot", a.robot}, {"--table-robot", a.table_robot}, {"--walk-report", a.walk_report}};
  for (const std::string& p : a.imu) in.push_back({"--imu", p});
  std::vector<PathArg> out = {{"--out", a.out}};
  if (!a.out.empty())
    for (const char* f : {"validate.json", "phase_fit.csv", "phase_attitude.csv", "validate.png"})
      out.push_back({"--out", a.out + "/" + f});
  CheckOutputsAreNotInputs(in, out);
}

// Stiffness held; the mounting yaw from --mount-yaw-deg, else --walk-report (unless fitted);
// `mount_source` says which.
calib::WalkFitOptions ValidateOptionsFrom(const ValidateArgs& a, std::string* mount_source) {
  calib::WalkFitOptions fo = FitOptions(a);
  fo.fit_stiffness = false;
  *mount_source = a.mount_yaw_option->count() ? "--mount-yaw-deg" : "default";
  if (!a.walk_report.empty() && !a.mount_yaw_option->count() && !a.fit_mount_yaw) {
    fo.mount_yaw_rad =
        util::ValueOrThrow(calib::ReadWalkReportMountYawDeg(a.walk_report)) / util::kDegPerRad;
    *mount_source = a.walk_report;
  }
  if (a.nuisance == "zero") {
    fo.fit_offsets = false;
    fo.fit_phase_shift = false;
    fo.fit_mount_yaw = false;
  }
  return fo;
}

// validate.json (and --json's output).
json ValidateJson(const ValidateArgs& a, const Loaded& L, const calib::WalkFitResult& res,
                  const calib::WalkFitOptions& fo, const std::string& mount_source) {
  json files = json::object();
  for (const calib::WalkLogFit& l : res.logs) files[l.name] = calib::WalkLogJson(l);
  return {{"files", files},
          {"robot", a.robot},
          {"table_robot", a.table_robot.empty() ? a.robot : a.table_robot},
          {"condition", a.fgc ? "fgc" : "no_fgc"},
          {"period_s", L.period_s},
          {"nuisance", a.nuisance},
          {"mount_yaw_deg", res.parameters.back().value},
          {"mount_yaw_source", a.fit_mount_yaw ? "fitted" : mount_source},
          {"phase_rms_deg",
           {{"roll", res.phase_rms_rad[0] * util::kDegPerRad},
            {"pitch", res.phase_rms_rad[1] * util::kDegPerRad}}},
          {"fit_quality", calib::FitQualityJson(res.fit_quality, fo.max_chi2_per_dof)},
          {"options", {{"fit_yaw", fo.fit_yaw}}},
          {"warnings", res.warnings}};
}

// validate.json, phase_fit.csv and phase_attitude.csv into the staged `dir`.
void WriteValidateOutputs(const std::string& dir, const json& j, const calib::WalkFitResult& res,
                          const std::vector<calib::WalkLog>& logs) {
  WriteJsonFile(dir + "/validate.json", j);
  util::ThrowIfError(util::WriteFileAtomic(dir + "/phase_fit.csv", calib::PhaseFitCsv(res)));
  std::vector<std::string> names;
  std::vector<const an::PhaseAttitude*> folds;
  for (const calib::WalkLog& l : logs) names.push_back(l.name), folds.push_back(&l.phases);
  util::ThrowIfError(
      util::WriteFileAtomic(dir + "/phase_attitude.csv", an::PhaseAttitudeCsv(names, folds)));
}

// The text report of validate (without --json) on stdout.
void PrintValidate(const ValidateArgs& a, const calib::WalkFitResult& res,
                   const std::string& mount_source) {
  // Without --out these lines are the answer (every level); with it, a summary of validate.json.
  std::ostream& out = a.out.empty() ? std::cout : Info();
  for (const calib::WalkLogFit& l : res.logs) {
    out << l.name << " (" << (l.fgc ? "FGC" : "No FGC") << "): phase rms roll "
        << l.phase_rms_rad[0] * util::kDegPerRad << " pitch "
        << l.phase_rms_rad[1] * util::kDegPerRad << " deg; p2p measured "
        << l.measured_p2p_rad[0] * util::kDegPerRad << " / "
        << l.measured_p2p_rad[1] * util::kDegPerRad << ", predicted "
        << l.predicted_p2p_rad[0] * util::kDegPerRad << " / "
        << l.predicted_p2p_rad[1] * util::kDegPerRad << " deg (error "
        << (l.predicted_p2p_rad[0] - l.measured_p2p_rad[0]) * util::kDegPerRad << " / "
        << (l.predicted_p2p_rad[1] - l.measured_p2p_rad[1]) * util::kDegPerRad << "); phase shift "
        << l.phase_shift_s << " s\n";
  }
  out << "chi2/dof " << res.fit_quality.chi2_per_dof << " ("
      << (res.fit_quality.ok ? "ok" : "NOT ok") << "); mount yaw " << res.parameters.back().value
      << " deg (" << (a.fit_mount_yaw ? "fitted" : mount_source) << ")\n";
  if (!res.fit_quality.ok) out << "  " << TerminalSafe(res.fit_quality.diagnosis) << "\n";
  if (!a.out.empty()) Info() << "wrote " << a.out << "/validate.json\n";
}

int RunValidate(const ValidateArgs& a) {
  CheckValidateArgs(a);
  Outputs outputs;
  const std::string dir = a.out.empty() ? "" : outputs.Folder(a.out);
  std::string mount_source;
  const calib::WalkFitOptions fo = ValidateOptionsFrom(a, &mount_source);
  Loaded L = Load(a, fo);
  calib::WalkFitResult res = util::ValueOrThrow(calib::FitWalk(L.robot, *L.model, L.logs, fo));
  const json j = ValidateJson(a, L, res, fo, mount_source);
  if (!a.out.empty()) {
    outputs.Writing([&] { WriteValidateOutputs(dir, j, res, L.logs); });
    if (!a.no_plot)
      Figure(
          outputs, dir, a.out, "validate.json", "validate.png",
          "validate " + std::filesystem::path(a.robot).filename().string() + " (stiffness held)");
  }
  outputs.Commit();
  if (a.json)
    PrintJson(j);
  else
    PrintValidate(a, res, mount_source);
  return 0;
}

}  // namespace

void RegisterWalkCommands(CLI::App& app, Context& ctx) {
  auto ca = std::make_shared<CalibrateWalkArgs>();
  CLI::App* c = app.add_subcommand(
      "calibrate-walk",
      "Stiffness from walking logs alone (no bench rig): fold IMU logs onto the gait phase "
      "(onset, period and rest zeroing as analyse attitude), predict the body attitude per phase "
      "with the whole-robot sag model (stance set of each phase; FGC offsets for --fgc logs) and "
      "fit by Ceres, with a robust loss, the stiffness combinations the logs identify plus "
      "nuisance parameters per log (roll/pitch offset, phase shift; --fit-yaw: yaw offset and "
      "drift; --fit-mount-yaw: IMU mounting yaw). Writes the fitted robot and, with --report, "
      "report.json (parameters, stiffness_combinations, fit_quality, phase_rms_deg), CSVs and "
      "measured_vs_predicted.png. Method and limits: docs/calibration.md (From walking logs).");
  ca->Add(c);
  c->add_option("--out", ca->out, "fitted robot YAML to write")->required();
  c->add_option("--report", ca->report,
                "folder for report.json, parameters.csv, phase_fit.csv, combinations.csv, "
                "phase_attitude.csv, measured_vs_predicted.png");
  c->add_option("--prior-robot", ca->prior_robot,
                "bench-fitted robot (fgc calibrate --out): log-normal priors on every stiffness "
                "(the fit starts from it and fits all parameters)");
  c->add_option("--prior-report", ca->prior_report,
                "the bench fit's report.json: each parameter's std_log as its prior sigma "
                "(default --prior-rel-sigma)");
  c->add_option("--prior-rel-sigma", ca->prior_rel_sigma,
                "prior sigma of log(stiffness) without a report value (default 0.1 = 10 %)");
  c->add_option("--identifiable-rel-std", ca->identifiable_rel_std,
                "a stiffness combination is fitted/identifiable when its log-scale std is below "
                "this (default 0.05)");
  c->add_option("--max-chi2-per-dof", ca->max_chi2_per_dof,
                "fit_quality.ok is false above this chi2/dof (default 4)");
  c->add_flag("--json", ca->json, "print report.json to stdout");
  c->callback([ca, &ctx] { ctx.run = [ca] { return RunCalibrateWalk(*ca); }; });

  auto va = std::make_shared<ValidateArgs>();
  va->robot_help = "fitted robot YAML to validate (required)";
  CLI::App* v = app.add_subcommand(
      "validate",
      "Predict the phase-resolved attitude of IMU logs a fit did not use with a (fitted) robot, "
      "stiffness held: per log the error per phase (phase_rms_deg) and of the peak-to-peak "
      "(p2p_error_deg = predicted - measured p2p of the bin means), roll/pitch, deg. The per-log "
      "nuisance (offsets, phase shift) is fitted (--nuisance zero: not; pure prediction); the IMU "
      "mounting yaw comes from --mount-yaw-deg or --walk-report. --json prints {files: {NAME: "
      "{phase_rms_deg, p2p_error_deg, ...}}}; --out DIR writes validate.json, phase_fit.csv, "
      "phase_attitude.csv and validate.png.");
  va->Add(v);
  v->add_option("--out", va->out, "output folder (optional)");
  v->add_option("--walk-report", va->walk_report,
                "calibrate-walk report.json: take its imu_mount_yaw (unless --mount-yaw-deg)");
  v->add_option("--nuisance", va->nuisance,
                "fit (per-log offsets and phase shift fitted, default) or zero (none: the model "
                "as it stands)");
  v->add_flag("--json", va->json, "print the result JSON to stdout");
  v->callback([va, &ctx] { ctx.run = [va] { return RunValidate(*va); }; });
}

}  // namespace fgc::cli
