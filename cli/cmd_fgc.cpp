// Subcommands of the fgc module: distribute, compensate, simulate, sweep.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/fgc_flags.h"
#include "fgc/compensation_table.h"
#include "fgc/force_distribution.h"
#include "fgc/gait.h"
#include "fgc/simulate.h"
#include "model/robot_model.h"
#include "model/util/atomic_file.h"
#include "model/util/csv.h"
#include "model/util/units.h"

namespace fgc::cli {

namespace {

model::RobotModel LoadRobotOrThrow(const std::string& path) {
  return util::ValueOrThrow(model::LoadRobot(path));
}

// Work limits of flags that multiply the run time (a typo like --tick 1e-7 must not run for hours
// or exhaust the memory): UsageError naming the flag when `count` exceeds `max`.
void CheckCount(const std::string& flag, double count, double max, const std::string& what) {
  if (count > max)
    throw UsageError(flag + ": " + what + " = " + util::FormatDouble(count, 3) +
                     "; expected at most " + util::FormatDouble(max, 3));
}

std::string AxisName(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

}  // namespace

void RegisterFgcCommands(CLI::App& app, Context& ctx) {
  // ---------------------------------------------------------------- distribute
  {
    auto* c = app.add_subcommand(
        "distribute",
        "Force distribution QP (paper eq. 5) over the stance feet: forces applied TO the feet BY "
        "the surface, body axes (N); moments about the CoM.");
    auto robot = std::make_shared<std::string>(DefaultRobotPath());
    auto stance = std::make_shared<std::string>();
    auto feet = std::make_shared<std::string>();
    auto nominal = std::make_shared<bool>(false);
    auto json = std::make_shared<bool>(false);
    auto qp = std::make_shared<QpFlags>();
    c->add_option("--robot", *robot, "robot file (default bundled EF-I)")
        ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
    c->add_option("--stance", *stance, "stance legs, e.g. RF,LH,RH")->required();
    c->add_option("--feet", *feet, "CSV with header leg,x_m,y_m,z_m (body frame, m)")
        ->check(InputFile(InputKind::kCsvTable, "a CSV file"));
    c->add_flag("--nominal", *nominal, "use the nominal feet (rigid FK at q_nominal)");
    c->add_flag("--json", *json,
                "print JSON: forces_N {leg: [fx,fy,fz]}, wrench_residual (|A f + F_c|, N / N m), "
                "wrench_residual_vector, kkt_residual, active_bounds, status");
    qp->Add(c);
    c->callback([=, &ctx]() {
      ctx.run = [=]() {
        if (feet->empty() == !*nominal)
          throw UsageError("--feet/--nominal: give exactly one of --feet FILE or --nominal");
        model::RobotModel r = LoadRobotOrThrow(*robot);
        ForceDistributionOptions opt = qp->Options();
        StanceSet st;
        for (const std::string& name : ParseNamesFlag("--stance", *stance)) {
          const int i = r.LegIndex(name);
          if (i < 0)
            throw UsageError("--stance: unknown leg '" + name + "' (robot has " + r.LegNames() +
                             ")");
          st.Set(i);
        }
        LegVectors p = ZeroLegVectors();
        std::vector<Eigen::Vector3d> nom = NominalFeet(r);
        for (int i = 0; i < r.num_legs(); ++i) p[i] = nom[i];
        if (!feet->empty()) {
          util::CsvTable t = util::ValueOrThrow(util::ReadCsv(*feet));
          const int cl = util::ValueOrThrow(t.Require("leg")),
                    cx = util::ValueOrThrow(t.Require("x_m")),
                    cy = util::ValueOrThrow(t.Require("y_m")),
                    cz = util::ValueOrThrow(t.Require("z_m"));
          std::vector<bool> given(r.num_legs(), false);
          for (std::size_t row = 0; row < t.rows.size(); ++row) {
            const std::string& name = t.rows[row][cl];
            const int i = r.LegIndex(name);
            if (i < 0)
              throw util::Error(*feet + ":" + std::to_string(t.line_numbers[row]) +
                                ": unknown leg '" + name + "' (robot has " + r.LegNames() + ")");
            p[i] = Eigen::Vector3d(util::ValueOrThrow(t.Number(row, cx)),
                                   util::ValueOrThrow(t.Number(row, cy)),
                                   util::ValueOrThrow(t.Number(row, cz)));
            given[i] = true;
          }
          for (int i = 0; i < r.num_legs(); ++i) {
            if (st.Has(i) && !given[i])
              throw util::Error(*feet + ": no row for stance leg " + r.legs[i].name);
          }
        }
        ForceDistributor dist(r, opt);
        LegVectors f;
        ForceDistributionSummary sum = dist.Solve(st, p, &f);
        if (*json) {
          nlohmann::json j;
          nlohmann::json forces = nlohmann::json::object();
          nlohmann::json active = nlohmann::json::array();
          for (int i = 0; i < r.num_legs(); ++i) {
            if (!st.Has(i)) continue;
            forces[r.legs[i].name] = {f[i].x(), f[i].y(), f[i].z()};
            for (int a = 0; a < 3; ++a) {
              if (sum.active[i][a] == BoundState::kFree) continue;
              const bool lower = sum.active[i][a] == BoundState::kLower;
              active.push_back({{"leg", r.legs[i].name},
                                {"axis", AxisName(a)},
                                {"bound", lower ? "lower" : "upper"},
                                {"value_N", lower ? opt.lower_N(a) : opt.upper_N(a)}});
            }
          }
          j["forces_N"] = forces;
          j["wrench_residual"] = sum.wrench_residual_norm;
          j["wrench_residual_vector"] =
              std::vector<double>(sum.wrench_residual.data(), sum.wrench_residual.data() + 6);
          j["kkt_residual"] = sum.kkt_residual;
          j["active_bounds"] = active;
          j["qp_iterations"] = sum.qp.iterations;
          j["status"] = sum.status.ok() ? "ok" : util::ToString(sum.status.code());
          if (!sum.status.ok()) j["message"] = sum.status.message();
          PrintJson(j);
        } else {
          for (int i = 0; i < r.num_legs(); ++i) {
            if (!st.Has(i)) continue;
            std::cout << r.legs[i].name << ": f = [" << f[i].transpose() << "] N\n";
          }
          std::cout << sum.BriefReport() << "\n";
        }
        if (!sum.status.ok()) {
          std::cerr << "fgc distribute: " << sum.status.message() << "\n";
          return 1;
        }
        return 0;
      };
    });
  }

  // ---------------------------------------------------------------- compensate
  {
    auto* c = app.add_subcommand(
        "compensate",
        "Offline FGC table (paper Fig. 2): at each sampling instant distribute the weight, solve "
        "every stance leg's inverse compliant statics, dq = q_cmd - q_rigid, zero-order hold.\n"
        "CSV columns: sample,t_s,phase,leg,stance,dq1_rad..dqm_rad,q_rigid1_rad..,q_cmd1_rad..,"
        "fx_N,fy_N,fz_N,foot_rigid_x_m,foot_rigid_y_m,foot_rigid_z_m,foot_cmd_x_m,foot_cmd_y_m,"
        "foot_cmd_z_m (body frame; foot_rigid = desired foot, foot_cmd = rigid FK of q_cmd).");
    auto robot = std::make_shared<std::string>(DefaultRobotPath());
    auto out = std::make_shared<std::string>();
    auto format = std::make_shared<std::string>("csv");
    auto spp = std::make_shared<int>(1);
    auto no_fgc = std::make_shared<bool>(false);
    auto online = std::make_shared<bool>(false);
    auto tick = std::make_shared<double>(0.05);
    auto gait = std::make_shared<GaitFlags>();
    auto qp = std::make_shared<QpFlags>();
    c->add_option("--robot", *robot, "robot file (default bundled EF-I)")
        ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
    gait->Add(c);
    c->add_option("--samples-per-phase", *spp,
                  "sampling instants per gait phase (>= 1, default 1)");
    c->add_flag("--no-fgc", *no_fgc, "basic controller: same pipeline, all offsets zero");
    c->add_option("--out", *out, "output file")->required();
    c->add_option("--format", *format, "csv|json|c-header (default csv)");
    c->add_flag("--online", *online,
                "replay the whole cycle through the online compensator, one row per tick");
    c->add_option("--tick", *tick, "online replay tick (s, default 0.05)");
    qp->Add(c);
    c->callback([=, &ctx]() {
      ctx.run = [=]() {
        if (*format != "csv" && *format != "json" && *format != "c-header")
          throw UsageError("--format: expected csv, json or c-header, got '" + *format + "'");
        if (*spp < 1) throw UsageError("--samples-per-phase: expected an integer >= 1");
        if (!(*tick > 0)) throw UsageError("--tick: expected a positive time (s)");
        CheckCount("--samples-per-phase", *spp, 1e4, "sampling instants per phase");
        if (*online)
          CheckCount("--tick", gait->period_s / *tick, 1e5, "ticks per cycle (--period / --tick)");
        CompensationTableOptions to;
        to.compensator.forces = qp->Options();
        to.compensator.enabled = !*no_fgc;
        to.samples_per_phase = *spp;
        to.online = *online;
        to.tick_s = *tick;
        CheckOutputsAreNotInputs({{"--robot", *robot}}, {{"--out", *out}});
        model::RobotModel r = LoadRobotOrThrow(*robot);
        Gait g = gait->Make(r);
        CompensationTable table = util::ValueOrThrow(BuildCompensationTable(r, g, to));
        const std::string text = *format == "csv"    ? CompensationTableCsv(table)
                                 : *format == "json" ? CompensationTableJson(table)
                                                     : CompensationTableCHeader(table);
        util::ThrowIfError(util::WriteFileAtomic(*out, text));
        for (const std::string& w : table.warnings) std::cerr << "warning: " << w << "\n";
        std::cout << "wrote " << *out << " (" << table.samples.size() << " samples x "
                  << r.num_legs() << " legs, " << (table.fgc_enabled ? "FGC" : "No FGC") << ")\n";
        return 0;
      };
    });
  }

  // ---------------------------------------------------------------- simulate
  {
    auto* c = app.add_subcommand(
        "simulate",
        "Predict body roll, pitch and CoM height over a gait cycle with the whole-robot sag "
        "model, with and without FGC (stance feet anchored at the gait's desired positions). "
        "Writes DIR/fgc_simulate.csv (t_s,phase,stance,roll_nofgc_deg,pitch_nofgc_deg,"
        "com_dz_nofgc_mm,roll_fgc_deg,pitch_fgc_deg,com_dz_fgc_mm), fgc_simulate.json "
        "(peak-to-peak summary) and fgc_simulate.png (all or nothing: a failed figure fails the "
        "run; --no-plot skips it).");
    auto robot = std::make_shared<std::string>(DefaultRobotPath());
    auto out = std::make_shared<std::string>();
    auto spp = std::make_shared<int>(1);
    auto no_fgc = std::make_shared<bool>(false);
    auto no_plot = std::make_shared<bool>(false);
    auto tick = std::make_shared<double>(0.05);
    auto gait = std::make_shared<GaitFlags>();
    auto qp = std::make_shared<QpFlags>();
    c->add_option("--robot", *robot, "robot file (default bundled EF-I)")
        ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
    gait->Add(c);
    c->add_option("--samples-per-phase", *spp, "FGC sampling instants per phase (default 1)");
    c->add_flag("--no-fgc", *no_fgc,
                "predict only the uncompensated robot (FGC columns repeat the No-FGC values)");
    c->add_option("--tick", *tick, "prediction step (s, default 0.05)");
    c->add_option("--out", *out, "output directory")->required();
    c->add_flag("--no-plot", *no_plot, "no figure (no python3/matplotlib needed)");
    qp->Add(c);
    c->callback([=, &ctx]() {
      ctx.run = [=]() {
        if (*spp < 1) throw UsageError("--samples-per-phase: expected an integer >= 1");
        if (!(*tick > 0)) throw UsageError("--tick: expected a positive time (s)");
        CheckCount("--samples-per-phase", *spp, 1e4, "sampling instants per phase");
        CheckCount("--tick", gait->period_s / *tick, 1e5, "steps per cycle (--period / --tick)");
        CheckOutputsAreNotInputs({{"--robot", *robot}}, {{"--out", *out},
                                                         {"--out", *out + "/fgc_simulate.csv"},
                                                         {"--out", *out + "/fgc_simulate.json"},
                                                         {"--out", *out + "/fgc_simulate.png"}});
        Outputs outputs;  // DIR's files are committed together at the end
        const std::string dir = outputs.Folder(*out);
        model::RobotModel r = LoadRobotOrThrow(*robot);
        Gait g = gait->Make(r);
        SimulationOptions so;
        so.table.compensator.forces = qp->Options();
        so.table.samples_per_phase = *spp;
        so.tick_s = *tick;
        SimulationResult res = util::ValueOrThrow(SimulateGait(r, g, so));
        if (*no_fgc) {
          for (SimulationRow& row : res.rows) {
            row.rpy_rad[1] = row.rpy_rad[0];
            row.com_offset_m[1] = row.com_offset_m[0];
          }
          res.roll_p2p_rad[1] = res.roll_p2p_rad[0];
          res.pitch_p2p_rad[1] = res.pitch_p2p_rad[0];
          res.com_z_p2p_m[1] = res.com_z_p2p_m[0];
        }
        const std::string csv = dir + "/fgc_simulate.csv";
        outputs.Writing([&] { util::ThrowIfError(util::WriteFileAtomic(csv, res.Csv())); });
        nlohmann::json j;
        j["robot"] = r.name;
        j["gait"] = g.options().type == GaitType::kAmbling ? "ambling" : "trot";
        j["period_s"] = g.period_s();
        j["angle_deg"] = qp->angle_deg;
        const double k = util::kDegPerRad;
        j["no_fgc"] = {{"roll_p2p_deg", res.roll_p2p_rad[0] * k},
                       {"pitch_p2p_deg", res.pitch_p2p_rad[0] * k},
                       {"com_z_p2p_mm", res.com_z_p2p_m[0] * 1e3}};
        j["fgc"] = {{"roll_p2p_deg", res.roll_p2p_rad[1] * k},
                    {"pitch_p2p_deg", res.pitch_p2p_rad[1] * k},
                    {"com_z_p2p_mm", res.com_z_p2p_m[1] * 1e3}};
        outputs.Writing([&] {
          WriteJsonFile(dir + "/fgc_simulate.json", j);
          if (!*no_plot)
            RunPython(ScriptsDir() + "/plots/fgc_simulate.py", {csv, dir + "/fgc_simulate.png"},
                      *out + "/fgc_simulate.png", "; nothing written (--no-plot skips the figure)");
        });
        outputs.Commit();
        std::cout << res.BriefReport() << "\nwrote " << *out << "/fgc_simulate.{csv,json"
                  << (*no_plot ? "" : ",png") << "}\n";
        return 0;
      };
    });
  }

  // ---------------------------------------------------------------- sweep
  {
    auto* c = app.add_subcommand(
        "sweep",
        "Analogue of the paper's Fig. comp(b): z-compensation of the stance legs (rigid FK of "
        "q_cmd minus target z, mm, + = towards the body) vs D_m (CoM x relative to the stance "
        "diagonal's midpoint, mm) for several s. Writes DIR/fgc_sweep.csv "
        "(s,D_m_mm,leg,dz_mm,fz_N) and fgc_sweep.png (all or nothing: a failed figure fails the "
        "run; --no-plot skips it).");
    auto robot = std::make_shared<std::string>(DefaultRobotPath());
    auto out = std::make_shared<std::string>();
    auto s_values = std::make_shared<std::string>("1,10,100,500");
    auto range = std::make_shared<std::string>("-30,30");
    auto points = std::make_shared<int>(61);
    auto swing = std::make_shared<std::string>("LF");
    auto no_plot = std::make_shared<bool>(false);
    auto qp = std::make_shared<QpFlags>();
    c->add_option("--robot", *robot, "robot file (default bundled EF-I)")
        ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
    c->add_option("--s-values", *s_values, "comma list of s (default 1,10,100,500)");
    c->add_option("--dm-range-mm", *range, "D_m range MIN,MAX (mm, default -30,30)");
    c->add_option("--points", *points, "D_m samples (>= 2, default 61)");
    c->add_option("--swing", *swing, "swing leg (default LF)");
    c->add_option("--out", *out, "output directory")->required();
    c->add_flag("--no-plot", *no_plot, "no figure (no python3/matplotlib needed)");
    qp->Add(c);
    c->callback([=, &ctx]() {
      ctx.run = [=]() {
        SweepOptions so;
        so.compensator.forces = qp->Options();
        so.s_values = ParseListFlag("--s-values", *s_values);
        for (double s : so.s_values)
          if (!(s > 0)) throw UsageError("--s-values: expected positive numbers");
        std::vector<double> rg = ParseListFlag("--dm-range-mm", *range, 2);
        if (!(rg[0] < rg[1])) throw UsageError("--dm-range-mm: expected MIN < MAX");
        if (*points < 2) throw UsageError("--points: expected an integer >= 2");
        CheckCount("--points", *points, 1e5, "D_m samples");
        so.dm_min_m = rg[0] * 1e-3;
        so.dm_max_m = rg[1] * 1e-3;
        so.num_points = *points;
        so.swing_leg = *swing;
        CheckOutputsAreNotInputs({{"--robot", *robot}}, {{"--out", *out},
                                                         {"--out", *out + "/fgc_sweep.csv"},
                                                         {"--out", *out + "/fgc_sweep.png"}});
        model::RobotModel r = LoadRobotOrThrow(*robot);
        if (r.LegIndex(*swing) < 0)
          throw UsageError("--swing: unknown leg '" + *swing + "' (robot has " + r.LegNames() +
                           ")");
        Outputs outputs;  // DIR's files are committed together at the end
        const std::string dir = outputs.Folder(*out);
        std::vector<SweepRow> rows = util::ValueOrThrow(SweepCompensation(r, so));
        const std::string csv = dir + "/fgc_sweep.csv";
        outputs.Writing([&] {
          util::ThrowIfError(util::WriteFileAtomic(csv, SweepCsv(rows)));
          if (!*no_plot)
            RunPython(ScriptsDir() + "/plots/fgc_sweep.py", {csv, dir + "/fgc_sweep.png"},
                      *out + "/fgc_sweep.png", "; nothing written (--no-plot skips the figure)");
        });
        outputs.Commit();
        std::cout << "wrote " << *out << "/fgc_sweep." << (*no_plot ? "csv" : "{csv,png}") << " ("
                  << rows.size() << " rows)\n";
        return 0;
      };
    });
  }
}

}  // namespace fgc::cli
