// Subcommands of the calib module: calibrate (stiffness identification from a
// load-test experiment) and plan-experiment (which cases to film).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/calib/experiment.h"
#include "fgc/calib/identify.h"
#include "fgc/calib/plan.h"
#include "fgc/calib/report.h"
#include "fgc/calib/video_measurement.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc::cli {
namespace {

struct CalibrateArgs {
  std::string robot, experiment, out, report, truth;
  std::string scope = "shared", joints = "auto", loss = "huber";
  double loss_scale_mm = 0.5;
  double prior_weight = -1.0;
  double joint_prior_rel_sigma = 1.0;
  double identifiable_max_rel_std = 0.05;
  double max_chi2_per_dof = 4.0;
  std::string body_pose = "per-case";
  bool no_chi2_scale = false;
  bool no_linear_start = false;
  bool fixed_static_bias = false;
  bool allow_unidentifiable = false;
  bool json = false;
};

// Flags -> identification options; UsageError naming the flag for a bad value.
calib::IdentifyOptions IdentifyOptionsFromArgs(const CalibrateArgs& a) {
  calib::IdentifyOptions opt;
  if (!calib::FromString(a.scope, &opt.scope))
    throw UsageError("--scope: expected shared or per-leg, got '" + a.scope + "'");
  if (!calib::FromString(a.joints, &opt.joints))
    throw UsageError("--joints: expected auto, fix or fit, got '" + a.joints + "'");
  if (!calib::FromString(a.loss, &opt.loss))
    throw UsageError("--loss: expected huber, cauchy or none, got '" + a.loss + "'");
  opt.loss_scale_mm = a.loss_scale_mm;
  opt.prior_weight = a.prior_weight;
  opt.joint_prior_rel_sigma = a.joint_prior_rel_sigma;
  opt.identifiable_max_rel_std = a.identifiable_max_rel_std;
  opt.scale_covariance_by_chi2 = !a.no_chi2_scale;
  opt.linear_start = !a.no_linear_start;
  opt.estimate_static_bias = !a.fixed_static_bias;
  opt.max_chi2_per_dof = a.max_chi2_per_dof;
  ThrowIfInvalidOptions(opt.Validate(), {{"loss_scale_mm", "--loss-scale-mm"},
                                         {"prior_weight", "--prior-weight"},
                                         {"joint_prior_rel_sigma", "--joint-prior-rel-sigma"},
                                         {"identifiable_max_rel_std", "--identifiable-rel-std"},
                                         {"max_chi2_per_dof", "--max-chi2-per-dof"}});
  return opt;
}

// Every file the fit reads vs every file it writes (UsageError when one is both).
void CheckCalibrateOutputsAreNotInputs(const CalibrateArgs& a, const calib::Experiment& ex,
                                       const std::string& robot_path,
                                       const std::string& truth_path) {
  std::vector<PathArg> in = {
      {"--experiment", a.experiment},
      {a.robot.empty() ? "robot (the experiment's robot:)" : "--robot", robot_path},
      {a.truth.empty() ? "truth (the experiment's truth_robot:)" : "--truth", truth_path},
      {"camera (the experiment's camera:)", ex.camera_path}};
  if (ex.tags) in.push_back({"body tag group (the experiment's tags:)", ex.tags->body_group_path});
  for (const calib::BenchCase& c : ex.cases)
    if (c.video) in.push_back({"tracks of case '" + c.name + "'", c.video->tracks_path});
  for (const calib::SagCase& c : ex.sag_cases)
    if (c.video) in.push_back({"tracks of sag case '" + c.name + "'", c.video->tracks_path});
  std::vector<PathArg> out = {{"--out", a.out}, {"--report", a.report}};
  if (!a.report.empty())
    for (const char* f : {"report.json", "cases.csv", "sag_cases.csv", "parameters.csv",
                          "correlation.csv", "singular_values.csv", "measured_vs_predicted.png"})
      out.push_back({"--report", a.report + "/" + f});
  CheckOutputsAreNotInputs(in, out);
}

// Video cases: displacements (and covariances) from their tag tracks.
void MeasureVideoCases(const std::string& body_pose, calib::Experiment* ex) {
  calib::VideoMeasurementOptions vm;
  if (body_pose == "per-frame")
    vm.body_pose = calib::VideoMeasurementOptions::BodyPose::kPerFrame;
  else if (body_pose != "per-case")
    throw UsageError("--body-pose: expected per-case or per-frame, got '" + body_pose + "'");
  ThrowIfInvalidOptions(vm.Validate());
  util::ThrowIfError(calib::MeasureFromTracks(vm, ex));
}

// --report: report.json, the CSV tables and the figure, into the staged folder.
void WriteCalibrateReport(const std::string& report, const std::string& report_dir,
                          const calib::IdentifyResult& res, const calib::Experiment& ex,
                          const calib::IdentifyOptions& opt, const Outputs& outputs) {
  outputs.ThrowIfError(calib::WriteReport(res, ex, opt, report_dir, RunProvenance()));
  outputs.Writing([&] {
    RunPython(ScriptsDir() + "/plots/calib_fit.py",
              {report_dir + "/cases.csv", report_dir + "/report.json",
               report_dir + "/measured_vs_predicted.png"},
              report + "/measured_vs_predicted.png", "; nothing written");
  });
}

void PrintCalibrateText(const CalibrateArgs& a, const calib::IdentifyResult& res) {
  if (!res.fit_quality.ok)  // the verdict first, before the numbers it qualifies
    Info() << "WARNING: " << TerminalSafe(res.warnings.front()) << "\n";
  Info() << "calibrate: " << res.summary.BriefReport() << "\n";
  for (const calib::ParameterEstimate& p : res.parameters) {
    Info() << "  " << p.name << " = " << p.value << " " << p.unit;
    if (!p.fixed)
      Info() << "  (95% " << p.ci95_low << " .. " << p.ci95_high << ")";
    else
      Info() << "  (fixed)";
    if (!p.identifiable) Info() << "  UNIDENTIFIABLE";
    if (p.truth)
      Info() << "  truth " << *p.truth << " (" << 100.0 * (p.value - *p.truth) / *p.truth << " %)";
    Info() << "\n";
  }
  // (warnings quote case names from the experiment file: no raw control bytes to the terminal)
  for (const std::string& w : res.warnings) Info() << "  warning: " << TerminalSafe(w) << "\n";
  Info() << "wrote " << a.out << (a.report.empty() ? "" : " and " + a.report + "/report.json")
         << "\n";
}

int RunCalibrate(const CalibrateArgs& a) {
  const calib::IdentifyOptions opt = IdentifyOptionsFromArgs(a);
  // The fitted robot and the report folder are committed together at the end (checked now).
  Outputs outputs;
  const std::string out_tmp = outputs.File(a.out);
  const std::string report_dir = a.report.empty() ? "" : outputs.Folder(a.report);

  calib::Experiment ex = util::ValueOrThrow(calib::LoadExperiment(a.experiment));
  std::string robot_path =
      a.robot.empty() ? (ex.robot_path.empty() ? DefaultRobotPath() : ex.robot_path) : a.robot;
  std::string truth_path = a.truth.empty() ? ex.truth_robot_path : a.truth;
  CheckCalibrateOutputsAreNotInputs(a, ex, robot_path, truth_path);
  model::RobotModel robot = LoadRobotFile(robot_path);
  util::ThrowIfError(calib::ResolveExperiment(robot, &ex));
  if (calib::NeedsVideoMeasurement(ex)) MeasureVideoCases(a.body_pose, &ex);
  std::unique_ptr<model::RobotModel> truth;
  if (!truth_path.empty()) truth = std::make_unique<model::RobotModel>(LoadRobotFile(truth_path));

  calib::IdentifyResult res = util::ValueOrThrow(calib::Identify(robot, ex, opt, truth.get()));
  if (!a.allow_unidentifiable)
    util::ThrowIfError(calib::CheckIdentifiable(a.experiment, ex, opt, res));
  outputs.ThrowIfError(model::SaveRobot(res.fitted, out_tmp, RunProvenance()));
  if (!a.report.empty()) WriteCalibrateReport(a.report, report_dir, res, ex, opt, outputs);
  outputs.Commit();
  if (a.json) {
    if (!res.fit_quality.ok) Warn() << "fgc calibrate: warning: " << res.warnings.front() << "\n";
    PrintJson(calib::ReportJson(res, ex, opt));
  } else {
    PrintCalibrateText(a, res);
  }
  if (!res.summary.converged) QuietFailure("calibrate: " + res.summary.BriefReport());
  return res.summary.converged ? 0 : 1;
}

struct PlanArgs {
  std::string robot, out, leg = "LF", directions, joints = "auto";
  int cases = 24, grid = 5;
  double mass_kg = 0.1, sigma_mm = 0.05, sigma_deg = 0.05, range_deg = 35.0,
         max_displacement_mm = 20.0;
  bool no_rotation = false;
  bool json = false;
};

// Flags -> planning options; UsageError naming the flag (not the option field) for a bad value.
calib::PlanOptions PlanOptionsFromArgs(const PlanArgs& a) {
  calib::PlanOptions opt;
  opt.leg = a.leg;
  opt.num_cases = a.cases;
  opt.grid_points = a.grid;
  opt.mass_kg = a.mass_kg;
  opt.sigma_mm = a.sigma_mm;
  opt.sigma_deg = a.sigma_deg;
  opt.rotation = !a.no_rotation;
  if (!calib::FromString(a.joints, &opt.joints))
    throw UsageError("--joints: expected auto, fix or fit, got '" + a.joints + "'");
  opt.joint_range_rad = a.range_deg * util::kRadPerDeg;
  opt.max_displacement_mm = a.max_displacement_mm;
  if (!a.directions.empty()) {
    std::vector<double> v = ParseListFlag("--directions", a.directions);
    if (v.empty() || v.size() % 3 != 0)
      throw UsageError("--directions: expected x,y,z[,x,y,z...] (body axes)");
    for (std::size_t i = 0; i < v.size(); i += 3)
      opt.directions.emplace_back(v[i], v[i + 1], v[i + 2]);
  }
  opt.gravity_mps2 = 9.81;
  opt.progress = ShowProgress();
  ThrowIfInvalidOptions(opt.Validate(), {{"leg", "--leg"},
                                         {"num_cases", "--cases"},
                                         {"mass_kg", "--mass-kg"},
                                         {"sigma_mm", "--sigma-mm"},
                                         {"sigma_deg", "--sigma-deg"},
                                         {"grid_points", "--grid"},
                                         {"joint_range_rad", "--range-deg"},
                                         {"max_displacement_mm", "--max-displacement-mm"},
                                         {"directions", "--directions"}});
  return opt;
}

void PrintPlanText(const calib::ExperimentPlan& plan, const calib::PlanOptions& opt,
                   const std::string& out) {
  const calib::PlanSummary& s = plan.summary;
  Info() << "plan-experiment: " << s.BriefReport() << "\n";
  Info() << "fitted parameters (--joints " << calib::ToString(opt.joints) << ", "
         << (opt.rotation ? "displacement + rotation" : "displacement only") << "):\n";
  for (std::size_t i = 0; i < s.fitted_names.size(); ++i)
    Info() << "  " << s.fitted_names[i] << ": predicted relative std " << s.fitted_rel_std[i] * 100
           << " %\n";
  // Held joints: what fitting them too would give (why auto holds them).
  for (std::size_t i = 0; i < s.joint_names.size(); ++i) {
    if (s.joint_fitted[i]) continue;
    Info() << "  " << s.joint_names[i] << ": held at the robot file's value; relative std if "
           << "fitted too " << s.joint_rel_std[i] * 100 << " %"
           << (s.joint_rel_std[i] > calib::IdentifyOptions{}.identifiable_max_rel_std
                   ? "  (unidentifiable: keep fixed)"
                   : "")
           << "\n";
  }
  Info() << "wrote " << out << " (" << plan.cases.size() << " cases to film)\n";
}

int RunPlan(const PlanArgs& a) {
  const calib::PlanOptions opt = PlanOptionsFromArgs(a);
  const std::string robot_path = a.robot.empty() ? DefaultRobotPath() : a.robot;
  CheckOutputsAreNotInputs({{"--robot", robot_path}}, {{"--out", a.out}});
  model::RobotModel robot = LoadRobotFile(robot_path);
  calib::ExperimentPlan plan = util::ValueOrThrow(calib::PlanExperiment(robot, opt));
  util::ThrowIfError(calib::SaveExperiment(plan.experiment, a.out));
  if (a.json) {
    nlohmann::json j = calib::PlanJson(plan, opt);
    j["out"] = a.out;
    PrintJson(j);
  } else {
    PrintPlanText(plan, opt, a.out);
  }
  return 0;
}

}  // namespace

void RegisterCalibCommands(CLI::App& app, Context& ctx) {
  auto ca = std::make_shared<CalibrateArgs>();
  CLI::App* c =
      app.add_subcommand("calibrate",
                         "Fit link EI (per link and bending direction) and optionally "
                         "joint stiffness from measured foot "
                         "displacements under known loads (bench test: foot displacement; "
                         "sag test: body pose change of the whole robot on a surface "
                         "under a payload, mm/deg; format: "
                         "docs/calibration.md). Writes the fitted "
                         "robot YAML and, with --report, report.json + CSV + figure.");
  c->add_option("--robot", ca->robot,
                "Nominal robot YAML (start values; default: the experiment's robot:, else "
                "data/robots/ef1.yaml)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
  c->add_option("--experiment", ca->experiment,
                "Experiment YAML (cases, loads, measured displacements or tracks)")
      ->required()
      ->check(InputFile(InputKind::kYaml, "an experiment file (YAML)"));
  c->add_option("--out", ca->out, "Fitted robot YAML to write (same format as ef1.yaml)")
      ->required();
  c->add_option("--report", ca->report,
                "Folder for report.json, cases.csv, parameters.csv, correlation.csv, "
                "singular_values.csv, measured_vs_predicted.png (+ sag_cases.csv for sag cases)");
  AddFigureFormatFlag(c);
  c->add_option(
      "--truth", ca->truth,
      "Ground-truth robot YAML (synthetic tests): adds truth and error_pct to the report");
  c->add_option("--scope", ca->scope,
                "shared (one set of parameters for all identical legs, default) or per-leg");
  c->add_option("--joints", ca->joints,
                "auto (fit each joint stiffness the data identify, hold the others at the robot "
                "file's value; default), fix (hold all) or fit (all, log-normal prior "
                "--joint-prior-rel-sigma)");
  c->add_option("--joint-prior-rel-sigma", ca->joint_prior_rel_sigma,
                "1-sigma of log(joint stiffness) around the file value when --joints fit (default "
                "1.0; 0 = no prior)");
  c->add_option("--loss", ca->loss, "Robust loss: huber (default), cauchy or none");
  c->add_option("--loss-scale-mm", ca->loss_scale_mm,
                "Robust-loss scale in mm of displacement error (default 0.5 mm)");
  c->add_option("--prior-weight", ca->prior_weight,
                "Weight of the section/material priors of the experiment file (default: the file's "
                "priors.weight; 0 = off)");
  c->add_option("--identifiable-rel-std", ca->identifiable_max_rel_std,
                "A parameter is identifiable when its relative std from the data is below this "
                "(default 0.05)");
  c->add_option(
      "--body-pose", ca->body_pose,
      "Video cases: per-case (body tag pose averaged over both segments of a case; clamped body, "
      "default) or per-frame (each frame's body pose; robust to clamp slip, noisier)");
  c->add_option("--max-chi2-per-dof", ca->max_chi2_per_dof,
                "Fit quality: report.json fit_quality.ok is false and a warning is printed when "
                "chi2/dof exceeds this (default 4)");
  c->add_flag("--fixed-static-bias", ca->fixed_static_bias,
              "Keep the static tag-bias part of video covariances as measured (b = 1) instead of "
              "scaling it by factors estimated from the residuals");
  c->add_flag("--no-linear-start", ca->no_linear_start,
              "Start the fit at the robot file's values instead of the small-load linear "
              "compliance solve");
  c->add_flag("--no-chi2-scale", ca->no_chi2_scale,
              "Do not scale the covariance by max(1, chi2/dof)");
  c->add_flag("--allow-unidentifiable", ca->allow_unidentifiable,
              "Write the fit even when fitted parameters without a prior are not identifiable "
              "from the data (default: fail, exit 1, nothing written)");
  c->add_flag("--json", ca->json, "Print the report JSON to stdout");
  c->callback([ca, &ctx] { ctx.run = [ca] { return RunCalibrate(*ca); }; });

  auto pa = std::make_shared<PlanArgs>();
  CLI::App* p = app.add_subcommand(
      "plan-experiment",
      "Propose bench-test cases (leg configurations x hung-mass directions) that make every "
      "stiffness the calibration will fit identifiable (link EI, and the joints --joints asks "
      "for): greedy maximisation of the smallest singular value of the scaled sensitivity matrix "
      "(foot displacement and rotation rows). Writes an experiment YAML skeleton to film and "
      "fill in.");
  p->add_option("--robot", pa->robot,
                "Robot YAML with nominal stiffness (default data/robots/ef1.yaml)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
  p->add_option("--leg", pa->leg, "Leg on the bench (default LF)");
  p->add_option("--cases", pa->cases, "Number of cases to select (default 24)");
  p->add_option("--mass-kg", pa->mass_kg, "Hung mass per case, kg (default 0.1)");
  p->add_option("--sigma-mm", pa->sigma_mm,
                "Expected displacement noise per axis, mm (default 0.05)");
  p->add_option("--sigma-deg", pa->sigma_deg,
                "Expected foot rotation noise per axis, deg (default 0.05; the plan's "
                "default_sigma_deg)");
  p->add_flag("--no-rotation", pa->no_rotation,
              "Plan for displacements only (the foot rotation will not be measured)");
  p->add_option("--joints", pa->joints,
                "Joint stiffnesses the design is for: auto (each joint an average design of "
                "--cases of the candidates determines within 5 %, the calibrate --joints auto "
                "rule; default), fit (all) or fix (none: links only)");
  p->add_option("--grid", pa->grid,
                "Grid points per joint for candidate configurations (default 5)");
  p->add_option("--range-deg", pa->range_deg,
                "Candidate joint range around the nominal angles, +- deg (default 35)");
  p->add_option("--directions", pa->directions,
                "Load directions in body axes, x,y,z[,x,y,z...] (default +-x,+-y,+-z)");
  p->add_option("--max-displacement-mm", pa->max_displacement_mm,
                "Reject candidates deflecting more than this, mm (default 20)");
  p->add_option("--out", pa->out, "Experiment YAML skeleton to write")->required();
  p->add_flag("--json", pa->json, "Print the plan as JSON");
  p->callback([pa, &ctx] { ctx.run = [pa] { return RunPlan(*pa); }; });
}

}  // namespace fgc::cli
