// Subcommands of the model module: leg-solve (inverse compliant statics of one
// leg) and sag (whole-robot static sag). Flags are parsed into options here; the
// work is done by model/leg_statics.h and model/robot_sag.h.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "model/leg_ik.h"
#include "model/leg_kinematics.h"
#include "model/leg_statics.h"
#include "model/robot_model.h"
#include "model/robot_sag.h"
#include "model/util/csv.h"
#include "model/util/units.h"

namespace fgc::cli {
namespace {

nlohmann::json Array(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

Eigen::Vector3d Vec3OrUsage(const std::string& flag, const std::string& value) {
  const std::array<double, 3> a = ParseVec3Flag(flag, value);
  Eigen::Vector3d v(a[0], a[1], a[2]);
  if (!v.allFinite()) throw UsageError(flag + ": expected finite numbers, got '" + value + "'");
  return v;
}

// Loads the robot; applies --bending when given.
model::RobotModel LoadRobotForCli(const std::string& path, const std::string& bending) {
  model::RobotModel r = util::ValueOrThrow(model::LoadRobot(path));
  if (!bending.empty() && !model::FromString(bending, &r.bending))
    throw UsageError("--bending: expected paper_atan or euler_bernoulli, got '" + bending + "'");
  return r;
}

int LegOrUsage(const model::RobotModel& r, const std::string& flag, const std::string& name) {
  const int i = r.LegIndex(name);
  if (i < 0)
    throw UsageError(flag + ": unknown leg '" + name + "' (robot has " + r.LegNames() + ")");
  return i;
}

std::string Fmt(double v, int digits = 9) { return util::FormatDouble(v, digits); }

std::string VecText(const Eigen::Ref<const Eigen::VectorXd>& v, double scale = 1.0) {
  std::string s = "(";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Fmt(v[i] * scale, 7);
  return s + ")";
}

// --q-cmd CSV: header "leg,q1_rad,...,qm_rad", one row per leg of the robot.
std::vector<Eigen::VectorXd> ReadQCmdCsv(const model::RobotModel& r, const std::string& path) {
  util::CsvTable t = util::ValueOrThrow(util::ReadCsv(path));
  const int cl = util::ValueOrThrow(t.Require("leg"));
  std::vector<Eigen::VectorXd> q(r.num_legs());
  std::vector<int> line(r.num_legs(), 0);
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    const std::string& name = t.rows[row][cl];
    const int i = r.LegIndex(name);
    const std::string where = path + ":" + std::to_string(t.line_numbers[row]);
    if (i < 0)
      throw util::Error(where + ": unknown leg '" + name + "' (robot has " + r.LegNames() + ")");
    if (line[i])
      throw util::Error(where + ": leg " + name + " given twice (also line " +
                        std::to_string(line[i]) + ")");
    line[i] = t.line_numbers[row];
    const int m = r.legs[i].num_joints();
    q[i].resize(m);
    for (int j = 0; j < m; ++j) {
      const int c = util::ValueOrThrow(t.Require("q" + std::to_string(j + 1) + "_rad"));
      q[i][j] = util::ValueOrThrow(t.Number(row, c));
      if (!std::isfinite(q[i][j]))
        throw util::Error(where + ": column 'q" + std::to_string(j + 1) +
                          "_rad': expected a finite angle (rad)");
    }
  }
  for (int i = 0; i < r.num_legs(); ++i)
    if (!line[i]) throw util::Error(path + ": missing a row for leg " + r.legs[i].name);
  return q;
}

// --anchors CSV: header "leg,x_m,y_m,z_m" (nominal body frame), stance legs at least.
std::vector<Eigen::Vector3d> ReadAnchorsCsv(const model::RobotModel& r, const std::string& path,
                                            const std::vector<bool>& stance,
                                            const std::vector<Eigen::VectorXd>& q_cmd) {
  util::CsvTable t = util::ValueOrThrow(util::ReadCsv(path));
  const int cl = util::ValueOrThrow(t.Require("leg")), cx = util::ValueOrThrow(t.Require("x_m")),
            cy = util::ValueOrThrow(t.Require("y_m")), cz = util::ValueOrThrow(t.Require("z_m"));
  std::vector<Eigen::Vector3d> a(r.num_legs());
  std::vector<bool> given(r.num_legs(), false);
  for (int i = 0; i < r.num_legs(); ++i)  // swing legs: rigid FK (unused)
    a[i] = model::BodyFootPosition<double>(r.legs[i], r.bending, q_cmd[i].data(), nullptr);
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    const std::string& name = t.rows[row][cl];
    const int i = r.LegIndex(name);
    const std::string where = path + ":" + std::to_string(t.line_numbers[row]);
    if (i < 0) throw util::Error(where + ": unknown leg '" + name + "'");
    if (given[i]) throw util::Error(where + ": leg " + name + " given twice");
    given[i] = true;
    a[i] = Eigen::Vector3d(util::ValueOrThrow(t.Number(row, cx)),
                           util::ValueOrThrow(t.Number(row, cy)),
                           util::ValueOrThrow(t.Number(row, cz)));
  }
  for (int i = 0; i < r.num_legs(); ++i)
    if (stance[i] && !given[i])
      throw util::Error(path + ": missing an anchor for stance leg " + r.legs[i].name);
  return a;
}

void RegisterLegSolve(CLI::App& app, Context& ctx) {
  auto* c = app.add_subcommand(
      "leg-solve",
      "Inverse compliant statics of one leg (paper eq. 6): the command angles q_cmd that put the "
      "DEFLECTED foot at --target under the foot force --force. SI units, body frame.");
  auto robot = std::make_shared<std::string>(DefaultRobotPath());
  auto leg = std::make_shared<std::string>();
  auto target = std::make_shared<std::string>();
  auto force = std::make_shared<std::string>("0,0,0");
  auto bending = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  c->add_option("--robot", *robot, "robot file (default: the bundled EF-I, data/robots/ef1.yaml)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
  c->add_option("--leg", *leg, "leg name, e.g. RF")->required();
  c->add_option("--target", *target, "target foot position X,Y,Z (m, body frame)")->required();
  c->add_option("--force", *force,
                "force applied TO the foot BY the surface FX,FY,FZ (N, body axes; on the ceiling "
                "the surface pulls: FZ < 0). Default 0,0,0");
  c->add_option("--bending", *bending,
                "override the robot file's bending model: paper_atan | euler_bernoulli");
  c->add_flag("--json", *json,
              "print JSON: q_cmd_rad, q_actual_rad, deflection_m (per link [wx, wz], m), "
              "foot_cmd_rigid_m (rigid FK at q_cmd, body frame, m), residual_m, iterations, "
              "converged; also q_rigid_rad (rigid IK of the target), dq_rad = q_cmd - q_rigid, "
              "balance_residual, status");
  c->callback([=, &ctx]() {
    ctx.run = [=]() -> int {
      const Eigen::Vector3d p = Vec3OrUsage("--target", *target);
      const Eigen::Vector3d F = Vec3OrUsage("--force", *force);
      model::RobotModel r = LoadRobotForCli(*robot, *bending);
      const int li = LegOrUsage(r, "--leg", *leg);
      const model::LegModel& lm = r.legs[li];
      model::LegStaticsSolver solver(r, li);
      model::LegState st;
      model::LegStaticsSummary sum = solver.SolveInverse(p, F, &st);
      Eigen::VectorXd q_rigid = lm.q_nominal_rad;
      util::Status ik = model::SolveRigidIk(lm, p, {}, &q_rigid);
      const Eigen::Vector3d foot_cmd =
          model::BodyFootPosition<double>(lm, r.bending, st.q_cmd_rad.data(), nullptr);
      if (*json) {
        nlohmann::json j;
        j["leg"] = lm.name;
        j["robot"] = *robot;
        j["bending_model"] = model::ToString(r.bending);
        j["target_m"] = Array(p);
        j["force_N"] = Array(F);
        j["q_cmd_rad"] = Array(st.q_cmd_rad);
        j["q_actual_rad"] = Array(st.q_actual_rad);
        j["deflection_m"] = Array(st.deflection_m);
        j["foot_cmd_rigid_m"] = Array(foot_cmd);
        j["foot_deflected_m"] = Array(st.body_p_foot_m);
        if (ik.ok()) {
          j["q_rigid_rad"] = Array(q_rigid);
          j["dq_rad"] = Array(st.q_cmd_rad - q_rigid);
        }
        j["residual_m"] = sum.residual_m;
        j["balance_residual"] = sum.balance_residual;
        j["iterations"] = sum.iterations;
        j["converged"] = sum.converged;
        j["status"] = sum.status.ToString();
        PrintJson(j);
      } else {
        std::cout << "leg " << lm.name << " (" << r.name << ", " << model::ToString(r.bending)
                  << "), target " << VecText(p) << " m, force " << VecText(F) << " N\n"
                  << sum.BriefReport() << "\n";
        if (sum.converged) {
          std::cout << "q_cmd_rad         " << VecText(st.q_cmd_rad) << "\n"
                    << "q_actual_rad      " << VecText(st.q_actual_rad) << "\n"
                    << "deflection_mm     " << VecText(st.deflection_m, 1e3)
                    << "  (per link [wx, wz])\n"
                    << "foot_cmd_rigid_m  " << VecText(foot_cmd)
                    << "  (tell a rigid controller this)\n";
          if (ik.ok())
            std::cout << "q_rigid_rad       " << VecText(q_rigid) << "\n"
                      << "dq_rad            " << VecText(st.q_cmd_rad - q_rigid) << "\n";
        }
      }
      if (!sum.converged)
        throw util::Error("leg-solve: " +
                          (sum.status.ok() ? sum.BriefReport() : sum.status.message()));
      return 0;
    };
  });
}

void RegisterSag(CLI::App& app, Context& ctx) {
  auto* c = app.add_subcommand(
      "sag",
      "Whole-robot static sag (paper Fig. 1a): stance feet fixed on the surface, legs held at "
      "their command angles, gravity on the CoM; solves the 6-DoF body pose at equilibrium.");
  auto robot = std::make_shared<std::string>(DefaultRobotPath());
  auto q_cmd = std::make_shared<std::string>();
  auto nominal = std::make_shared<bool>(false);
  auto stance = std::make_shared<std::string>();
  auto angle = std::make_shared<double>(180.0);
  auto payload = std::make_shared<double>(0.0);
  auto anchors = std::make_shared<std::string>();
  auto bending = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  c->add_option("--robot", *robot, "robot file (default: the bundled EF-I, data/robots/ef1.yaml)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
  c->add_option("--q-cmd", *q_cmd,
                "CSV of command angles, header leg,q1_rad,q2_rad,q3_rad (one column per joint in "
                "chain order, rad), one row per leg")
      ->check(InputFile(InputKind::kCsvTable, "a CSV file"));
  c->add_flag("--nominal", *nominal, "use each leg's q_nominal_rad as command angles");
  c->add_option("--stance", *stance, "stance legs, e.g. RF,LH,RH (default: all legs)");
  c->add_option("--angle-deg", *angle,
                "climbing angle (deg): 0 floor, 90 wall, 180 ceiling (default 180)");
  c->add_option("--payload-kg", *payload, "extra mass at the CoM (kg, default 0)");
  c->add_option("--anchors", *anchors,
                "CSV leg,x_m,y_m,z_m: stance foot anchors in the nominal body frame (m); default "
                "the rigid FK of the command angles")
      ->check(InputFile(InputKind::kCsvTable, "a CSV file"));
  c->add_option("--bending", *bending,
                "override the robot file's bending model: paper_atan | euler_bernoulli");
  c->add_flag("--json", *json,
              "print JSON: roll_deg, pitch_deg, yaw_deg (ZYX, body relative to the nominal "
              "pose), com_offset_m [x,y,z] (nominal frame, m), foot_forces_N {leg: [fx,fy,fz]} "
              "(on the feet by the surface, body axes, stance legs), converged; also "
              "iterations, residual, stance, nominal_p_body_m");
  c->callback([=, &ctx]() {
    ctx.run = [=]() -> int {
      if (q_cmd->empty() == !*nominal)
        throw UsageError("--q-cmd/--nominal: give exactly one of --q-cmd FILE or --nominal");
      if (!std::isfinite(*angle)) throw UsageError("--angle-deg: expected a finite angle (deg)");
      if (!(*payload >= 0) || !(*payload <= 1000))
        throw UsageError("--payload-kg: expected a mass in 0..1000 kg");
      model::RobotModel r = LoadRobotForCli(*robot, *bending);
      model::SagProblem prob;
      prob.stance.assign(r.num_legs(), stance->empty());
      if (!stance->empty())
        for (const std::string& name : ParseNamesFlag("--stance", *stance))
          prob.stance[LegOrUsage(r, "--stance", name)] = true;
      if (*nominal) {
        for (const model::LegModel& l : r.legs) prob.q_cmd_rad.push_back(l.q_nominal_rad);
      } else {
        prob.q_cmd_rad = ReadQCmdCsv(r, *q_cmd);
      }
      if (!anchors->empty())
        prob.nominal_body_p_anchor_m = ReadAnchorsCsv(r, *anchors, prob.stance, prob.q_cmd_rad);
      prob.payload_kg = *payload;
      model::SagOptions opt;
      opt.climbing_angle_rad = *angle / util::kDegPerRad;
      auto res = model::SolveSag(r, prob, opt);
      if (!res.ok()) {
        if (*json) {
          nlohmann::json j;
          j["converged"] = false;
          j["status"] = res.status().ToString();
          PrintJson(j);
        }
        throw util::Error(res.status().message());
      }
      const model::SagResult& s = *res;
      if (*json) {
        nlohmann::json j;
        j["robot"] = *robot;
        j["bending_model"] = model::ToString(r.bending);
        j["climbing_angle_deg"] = *angle;
        j["roll_deg"] = s.rpy_rad.x() * util::kDegPerRad;
        j["pitch_deg"] = s.rpy_rad.y() * util::kDegPerRad;
        j["yaw_deg"] = s.rpy_rad.z() * util::kDegPerRad;
        j["com_offset_m"] = Array(s.com_offset_m);
        j["nominal_p_body_m"] = Array(s.nominal_p_body_m);
        nlohmann::json forces = nlohmann::json::object(), feet = nlohmann::json::object();
        nlohmann::json names = nlohmann::json::array();
        for (int i = 0; i < r.num_legs(); ++i) {
          if (!prob.stance[i]) continue;
          names.push_back(r.legs[i].name);
          forces[r.legs[i].name] = Array(s.foot_forces_N[i]);
          feet[r.legs[i].name] = Array(s.legs[i].body_p_foot_m);
        }
        j["stance"] = names;
        j["foot_forces_N"] = forces;
        j["body_p_foot_m"] = feet;
        j["iterations"] = s.iterations;
        j["residual"] = s.residual;
        j["converged"] = s.converged;
        PrintJson(j);
      } else {
        std::cout << r.name << " (" << model::ToString(r.bending) << "), climbing angle "
                  << Fmt(*angle, 6) << " deg\n"
                  << s.BriefReport() << "\n";
        for (int i = 0; i < r.num_legs(); ++i)
          if (prob.stance[i])
            std::cout << "  " << r.legs[i].name << " foot force " << VecText(s.foot_forces_N[i])
                      << " N\n";
      }
      return 0;
    };
  });
}

}  // namespace

void RegisterModelCommands(CLI::App& app, Context& ctx) {
  RegisterLegSolve(app, ctx);
  RegisterSag(app, ctx);
}

}  // namespace fgc::cli
