// Subcommands of the fgc module: distribute, compensate, simulate, sweep.
// Each is an XxxArgs struct (the flags), RegisterXxx (binds the flags) and RunXxx (flags ->
// options -> library call -> outputs).
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/fgc_flags.h"
#include "fgc/compensation_table.h"
#include "fgc/distribution_json.h"
#include "fgc/feet_csv.h"
#include "fgc/force_distribution.h"
#include "fgc/gait.h"
#include "fgc/model/robot_model.h"
#include "fgc/simulate.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/sha256.h"
#include "fgc/util/units.h"
#include "fgc/util/version.h"

namespace fgc::cli {

namespace {

using util::ValueOrThrow;

model::RobotModel LoadRobotOrThrow(const std::string& path) { return LoadRobotFile(path); }

// Work limits of flags that multiply the run time (a typo like --tick 1e-7 must not run for hours
// or exhaust the memory): UsageError naming the flag when `count` exceeds `max`.
void CheckCount(const std::string& flag, double count, double max, const std::string& what) {
  if (count > max)
    throw UsageError(flag + ": " + what + " = " + util::FormatDouble(count, 3) +
                     "; expected at most " + util::FormatDouble(max, 3));
}

void AddRobotFlag(CLI::App* c, std::string* robot) {
  c->add_option("--robot", *robot, "robot file (default bundled EF-I)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
}

// Figures are made from the staged CSV; a failed script fails the run with nothing written.
void RunPlot(const std::string& name, const std::string& csv, const std::string& staged_dir,
             const std::string& out_dir) {
  RunPython(ScriptsDir() + "/plots/" + name + ".py", {csv, staged_dir + "/" + name + ".png"},
            out_dir + "/" + name + ".png", "; nothing written (--no-plot skips the figure)");
}

// ---------------------------------------------------------------- distribute

struct DistributeArgs {
  std::string robot = DefaultRobotPath(), stance, feet;
  bool nominal = false, json = false;
  QpFlags qp;
};

StanceSet ParseStanceFlag(const model::RobotModel& r, const std::string& value) {
  StanceSet st;
  for (const std::string& name : ParseNamesFlag("--stance", value)) {
    const int i = r.LegIndex(name);
    if (i < 0)
      throw UsageError("--stance: unknown leg '" + name + "' (robot has " + r.LegNames() + ")");
    st.Set(i);
  }
  return st;
}

int RunDistribute(const DistributeArgs& a) {
  if (a.feet.empty() == !a.nominal)
    throw UsageError("--feet/--nominal: give exactly one of --feet FILE or --nominal");
  model::RobotModel r = LoadRobotOrThrow(a.robot);
  ForceDistributionOptions opt = a.qp.Options();
  const StanceSet st = ParseStanceFlag(r, a.stance);
  LegVectors p = ZeroLegVectors();
  const std::vector<Eigen::Vector3d> nom = NominalFeet(r);
  for (int i = 0; i < r.num_legs(); ++i) p[i] = nom[i];
  if (!a.feet.empty()) {
    const FeetCsv feet = ValueOrThrow(ReadFeetCsv(a.feet, r));
    util::ThrowIfError(feet.RequireRows(st, r));
    p = feet.feet_m;
  }
  ForceDistributor dist(r, opt);
  LegVectors f;
  ForceDistributionSummary sum = dist.Solve(st, p, &f);
  if (a.json) {
    PrintJson(ToJson(sum, r, st, f, opt));
  } else {
    for (int i = 0; i < r.num_legs(); ++i)
      if (st.Has(i)) std::cout << r.legs[i].name << ": f = [" << f[i].transpose() << "] N\n";
    std::cout << sum.BriefReport() << "\n";
  }
  if (!sum.status.ok()) {
    std::cerr << "fgc distribute: " << sum.status.message() << "\n";
    return 1;
  }
  return 0;
}

void RegisterDistribute(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<DistributeArgs>();
  auto* c = app.add_subcommand(
      "distribute",
      "Force distribution QP (paper eq. 5) over the stance feet: forces applied TO the feet BY "
      "the surface, body axes (N); moments about the CoM.");
  AddRobotFlag(c, &a->robot);
  c->add_option("--stance", a->stance, "stance legs, e.g. RF,LH,RH")->required();
  c->add_option("--feet", a->feet, "CSV with header leg,x_m,y_m,z_m (body frame, m)")
      ->check(InputFile(InputKind::kCsvTable, "a CSV file"));
  c->add_flag("--nominal", a->nominal, "use the nominal feet (rigid FK at q_nominal)");
  c->add_flag("--json", a->json,
              "print JSON: forces_N {leg: [fx,fy,fz]}, wrench_residual (|A f + F_c|, N / N m), "
              "wrench_residual_vector, kkt_residual, active_bounds, status");
  a->qp.Add(c);
  c->callback([a, &ctx] { ctx.run = [a] { return RunDistribute(*a); }; });
}

// ---------------------------------------------------------------- compensate

struct CompensateArgs {
  std::string robot = DefaultRobotPath(), out, format = "csv";
  int samples_per_phase = 1;
  bool no_fgc = false, online = false, header_int16 = false, header_degrees = false;
  double tick_s = 0.05;
  GaitFlags gait;
  QpFlags qp;
};

CompensationTableOptions TableOptions(const CompensateArgs& a) {
  if (a.format != "csv" && a.format != "json" && a.format != "c-header")
    throw UsageError("--format: expected csv, json or c-header, got '" + a.format + "'");
  for (const auto& [flag, given] : {std::pair<const char*, bool>{"--header-int16", a.header_int16},
                                    {"--header-degrees", a.header_degrees}})
    if (given && a.format != "c-header")
      throw UsageError(std::string(flag) + ": only with --format c-header, got --format " +
                       a.format);
  if (a.samples_per_phase < 1) throw UsageError("--samples-per-phase: expected an integer >= 1");
  if (!(a.tick_s > 0)) throw UsageError("--tick: expected a positive time (s)");
  CheckCount("--samples-per-phase", a.samples_per_phase, 1e4, "sampling instants per phase");
  if (a.online)
    CheckCount("--tick", a.gait.period_s / a.tick_s, 1e5, "ticks per cycle (--period / --tick)");
  CompensationTableOptions to;
  to.compensator.forces = a.qp.Options();
  to.compensator.enabled = !a.no_fgc;
  to.samples_per_phase = a.samples_per_phase;
  to.online = a.online;
  to.tick_s = a.tick_s;
  to.progress = ShowProgress();
  ThrowIfInvalidOptions(to.Validate(),
                        {{"samples_per_phase", "--samples-per-phase"}, {"tick_s", "--tick"}});
  return to;
}

// The firmware header records the robot file's SHA-256 (its bytes as read now, after the
// loader accepted them) and the tool version.
CHeaderOptions HeaderOptions(const CompensateArgs& a) {
  CHeaderOptions o;
  o.int16 = a.header_int16;
  o.degrees = a.header_degrees;
  o.robot_file_sha256 = util::ValueOrThrow(util::Sha256OfFile(a.robot));
  o.tool_version = util::ToolVersion();
  return o;
}

int RunCompensate(const CompensateArgs& a) {
  const CompensationTableOptions to = TableOptions(a);
  CheckOutputsAreNotInputs({{"--robot", a.robot}}, {{"--out", a.out}});
  model::RobotModel r = LoadRobotOrThrow(a.robot);
  Gait g = a.gait.Make(r);
  CompensationTable table = ValueOrThrow(BuildCompensationTable(r, g, to));
  const std::string text = a.format == "csv" ? CompensationTableCsv(table)
                           : a.format == "json"
                               ? CompensationTableJson(table)
                               : ValueOrThrow(CompensationTableCHeader(table, HeaderOptions(a)));
  util::ThrowIfError(util::WriteFileAtomic(a.out, text));
  for (const std::string& w : table.warnings) Warn() << "warning: " << w << "\n";
  Info() << "wrote " << a.out << " (" << table.samples.size() << " samples x " << r.num_legs()
         << " legs, " << (table.fgc_enabled ? "FGC" : "No FGC") << ")\n";
  return 0;
}

void RegisterCompensate(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<CompensateArgs>();
  auto* c = app.add_subcommand(
      "compensate",
      "Offline FGC table (paper Fig. 2): at each sampling instant distribute the weight, solve "
      "every stance leg's inverse compliant statics, dq = q_cmd - q_rigid, zero-order hold.\n"
      "CSV columns: sample,t_s,phase,leg,stance,dq1_rad..dqm_rad,q_rigid1_rad..,q_cmd1_rad..,"
      "fx_N,fy_N,fz_N,foot_rigid_x_m,foot_rigid_y_m,foot_rigid_z_m,foot_cmd_x_m,foot_cmd_y_m,"
      "foot_cmd_z_m (body frame; foot_rigid = desired foot, foot_cmd = rigid FK of q_cmd).");
  AddRobotFlag(c, &a->robot);
  a->gait.Add(c);
  c->add_option("--samples-per-phase", a->samples_per_phase,
                "sampling instants per gait phase (>= 1, default 1)");
  c->add_flag("--no-fgc", a->no_fgc, "basic controller: same pipeline, all offsets zero");
  c->add_option("--out", a->out, "output file")->required();
  c->add_option("--format", a->format, "csv|json|c-header (default csv)");
  c->add_flag("--header-int16", a->header_int16,
              "c-header: offsets as int16 fixed point, offset = value * FGC_OFFSET_SCALE (1e-4 "
              "rad or 1e-2 deg per count)");
  c->add_flag("--header-degrees", a->header_degrees,
              "c-header: offsets in degrees (fgc_dq_deg) instead of radians (fgc_dq_rad)");
  c->add_flag("--online", a->online,
              "replay the whole cycle through the online compensator, one row per tick");
  c->add_option("--tick", a->tick_s, "online replay tick (s, default 0.05)");
  a->qp.Add(c);
  c->callback([a, &ctx] { ctx.run = [a] { return RunCompensate(*a); }; });
}

// ---------------------------------------------------------------- simulate

struct SimulateArgs {
  std::string robot = DefaultRobotPath(), out;
  int samples_per_phase = 1;
  bool no_fgc = false, no_plot = false;
  double tick_s = 0.05;
  GaitFlags gait;
  QpFlags qp;
};

void CheckSimulateFlags(const SimulateArgs& a) {
  if (a.samples_per_phase < 1) throw UsageError("--samples-per-phase: expected an integer >= 1");
  if (!(a.tick_s > 0)) throw UsageError("--tick: expected a positive time (s)");
  CheckCount("--samples-per-phase", a.samples_per_phase, 1e4, "sampling instants per phase");
  CheckCount("--tick", a.gait.period_s / a.tick_s, 1e5, "steps per cycle (--period / --tick)");
  const std::string& d = a.out;
  CheckOutputsAreNotInputs({{"--robot", a.robot}}, {{"--out", d},
                                                    {"--out", d + "/fgc_simulate.csv"},
                                                    {"--out", d + "/fgc_simulate.json"},
                                                    {"--out", d + "/fgc_simulate.png"}});
}

int RunSimulate(const SimulateArgs& a) {
  CheckSimulateFlags(a);
  Outputs outputs;  // DIR's files are committed together at the end
  const std::string dir = outputs.Folder(a.out);
  model::RobotModel r = LoadRobotOrThrow(a.robot);
  Gait g = a.gait.Make(r);
  SimulationOptions so;
  so.table.compensator.forces = a.qp.Options();
  so.table.samples_per_phase = a.samples_per_phase;
  so.tick_s = a.tick_s;
  so.fgc_enabled = !a.no_fgc;
  so.progress = so.table.progress = ShowProgress();
  ThrowIfInvalidOptions(so.Validate(),
                        {{"tick_s", "--tick"}, {"table.samples_per_phase", "--samples-per-phase"}});
  const SimulationResult res = ValueOrThrow(SimulateGait(r, g, so));
  const std::string csv = dir + "/fgc_simulate.csv";
  outputs.Writing([&] { util::ThrowIfError(util::WriteFileAtomic(csv, res.Csv())); });
  nlohmann::json j = ToJson(res);
  j["robot"] = r.name;
  j["gait"] = g.options().type == GaitType::kAmbling ? "ambling" : "trot";
  j["period_s"] = g.period_s();
  j["angle_deg"] = a.qp.angle_deg;
  outputs.Writing([&] {
    WriteJsonFile(dir + "/fgc_simulate.json", j);
    if (!a.no_plot) RunPlot("fgc_simulate", csv, dir, a.out);
  });
  outputs.Commit();
  Info() << res.BriefReport() << "\nwrote " << a.out << "/fgc_simulate.{csv,json"
         << (a.no_plot ? "" : "," + JoinedFigureFormats()) << "}\n";
  return 0;
}

void RegisterSimulate(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<SimulateArgs>();
  auto* c = app.add_subcommand(
      "simulate",
      "Predict body roll, pitch and CoM height over a gait cycle with the whole-robot sag "
      "model, with and without FGC (stance feet anchored at the gait's desired positions). "
      "Writes DIR/fgc_simulate.csv (t_s,phase,stance,roll_nofgc_deg,pitch_nofgc_deg,"
      "com_dz_nofgc_mm,roll_fgc_deg,pitch_fgc_deg,com_dz_fgc_mm), fgc_simulate.json "
      "(peak-to-peak summary) and fgc_simulate.png (all or nothing: a failed figure fails the "
      "run; --no-plot skips it).");
  AddRobotFlag(c, &a->robot);
  a->gait.Add(c);
  c->add_option("--samples-per-phase", a->samples_per_phase,
                "FGC sampling instants per phase (default 1)");
  c->add_flag("--no-fgc", a->no_fgc,
              "predict only the uncompensated robot (FGC columns repeat the No-FGC values)");
  c->add_option("--tick", a->tick_s, "prediction step (s, default 0.05)");
  c->add_option("--out", a->out, "output directory")->required();
  c->add_flag("--no-plot", a->no_plot, "no figure (no python3/matplotlib needed)");
  AddFigureFormatFlag(c);
  a->qp.Add(c);
  c->callback([a, &ctx] { ctx.run = [a] { return RunSimulate(*a); }; });
}

// ---------------------------------------------------------------- sweep

struct SweepArgs {
  std::string robot = DefaultRobotPath(), out;
  std::string s_values = "1,10,100,500", dm_range_mm = "-30,30", swing = "LF";
  int points = 61;
  bool no_plot = false;
  QpFlags qp;
};

SweepOptions MakeSweepOptions(const SweepArgs& a) {
  SweepOptions so;
  so.compensator.forces = a.qp.Options();
  so.s_values = ParseListFlag("--s-values", a.s_values);
  for (double s : so.s_values)
    if (!(s > 0)) throw UsageError("--s-values: expected positive numbers");
  std::vector<double> rg = ParseListFlag("--dm-range-mm", a.dm_range_mm, 2);
  if (!(rg[0] < rg[1])) throw UsageError("--dm-range-mm: expected MIN < MAX");
  if (a.points < 2) throw UsageError("--points: expected an integer >= 2");
  CheckCount("--points", a.points, 1e5, "D_m samples");
  so.dm_min_m = rg[0] * 1e-3;
  so.dm_max_m = rg[1] * 1e-3;
  so.num_points = a.points;
  so.swing_leg = a.swing;
  ThrowIfInvalidOptions(so.Validate(), {{"s_values[]", "--s-values"},
                                        {"dm_min_m, dm_max_m", "--dm-range-mm"},
                                        {"num_points", "--points"},
                                        {"swing_leg", "--swing"}});
  return so;
}

int RunSweep(const SweepArgs& a) {
  const SweepOptions so = MakeSweepOptions(a);
  CheckOutputsAreNotInputs(
      {{"--robot", a.robot}},
      {{"--out", a.out}, {"--out", a.out + "/fgc_sweep.csv"}, {"--out", a.out + "/fgc_sweep.png"}});
  model::RobotModel r = LoadRobotOrThrow(a.robot);
  if (r.LegIndex(a.swing) < 0)
    throw UsageError("--swing: unknown leg '" + a.swing + "' (robot has " + r.LegNames() + ")");
  Outputs outputs;  // DIR's files are committed together at the end
  const std::string dir = outputs.Folder(a.out);
  std::vector<SweepRow> rows = ValueOrThrow(SweepCompensation(r, so));
  const std::string csv = dir + "/fgc_sweep.csv";
  outputs.Writing([&] {
    util::ThrowIfError(util::WriteFileAtomic(csv, SweepCsv(rows)));
    if (!a.no_plot) RunPlot("fgc_sweep", csv, dir, a.out);
  });
  outputs.Commit();
  Info() << "wrote " << a.out << "/fgc_sweep."
         << (a.no_plot ? "csv" : "{csv," + JoinedFigureFormats() + "}") << " (" << rows.size()
         << " rows)\n";
  return 0;
}

void RegisterSweep(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<SweepArgs>();
  auto* c = app.add_subcommand(
      "sweep",
      "Analogue of the paper's Fig. comp(b): z-compensation of the stance legs (rigid FK of "
      "q_cmd minus target z, mm, + = towards the body) vs D_m (CoM x relative to the stance "
      "diagonal's midpoint, mm) for several s. Writes DIR/fgc_sweep.csv "
      "(s,D_m_mm,leg,dz_mm,fz_N) and fgc_sweep.png (all or nothing: a failed figure fails the "
      "run; --no-plot skips it).");
  AddRobotFlag(c, &a->robot);
  c->add_option("--s-values", a->s_values, "comma list of s (default 1,10,100,500)");
  c->add_option("--dm-range-mm", a->dm_range_mm, "D_m range MIN,MAX (mm, default -30,30)");
  c->add_option("--points", a->points, "D_m samples (>= 2, default 61)");
  c->add_option("--swing", a->swing, "swing leg (default LF)");
  c->add_option("--out", a->out, "output directory")->required();
  c->add_flag("--no-plot", a->no_plot, "no figure (no python3/matplotlib needed)");
  AddFigureFormatFlag(c);
  a->qp.Add(c);
  c->callback([a, &ctx] { ctx.run = [a] { return RunSweep(*a); }; });
}

}  // namespace

void RegisterFgcCommands(CLI::App& app, Context& ctx) {
  RegisterDistribute(app, ctx);
  RegisterCompensate(app, ctx);
  RegisterSimulate(app, ctx);
  RegisterSweep(app, ctx);
}

}  // namespace fgc::cli
