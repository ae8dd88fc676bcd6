// Subcommands of the model module: leg-solve (inverse compliant statics of one
// leg), sag (whole-robot static sag) and import-urdf (robot file from a URDF). Flags are parsed
// into options here; the work is done by model/leg_statics.h and model/robot_sag.h.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/model/leg_ik.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/model/leg_statics.h"
#include "fgc/model/robot_model.h"
#include "fgc/model/robot_sag.h"
#include "fgc/model/sag_csv.h"
#include "fgc/model/urdf_import.h"
#include "fgc/util/csv.h"
#include "fgc/util/units.h"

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
  model::RobotModel r = LoadRobotFile(path);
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

// ---------------------------------------------------------------- leg-solve

struct LegSolveArgs {
  std::string robot = DefaultRobotPath(), leg, target, force = "0,0,0", bending;
  bool json = false;
};

// One leg's inverse statics and the rigid IK of the same target (for dq).
struct LegSolveResult {
  model::LegStaticsSummary summary;
  model::LegState state;
  util::Status rigid_ik;
  Eigen::VectorXd q_rigid_rad;
  Eigen::Vector3d foot_cmd_rigid_m;
};

nlohmann::json LegSolveJson(const LegSolveArgs& a, const model::RobotModel& r,
                            const model::LegModel& lm, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& F, const LegSolveResult& res) {
  const model::LegState& st = res.state;
  const model::LegStaticsSummary& sum = res.summary;
  nlohmann::json j = {{"leg", lm.name},
                      {"robot", a.robot},
                      {"bending_model", model::ToString(r.bending)},
                      {"target_m", Array(p)},
                      {"force_N", Array(F)},
                      {"q_cmd_rad", Array(st.q_cmd_rad)},
                      {"q_actual_rad", Array(st.q_actual_rad)},
                      {"deflection_m", Array(st.deflection_m)},
                      {"foot_cmd_rigid_m", Array(res.foot_cmd_rigid_m)},
                      {"foot_deflected_m", Array(st.body_p_foot_m)},
                      {"residual_m", sum.residual_m},
                      {"balance_residual", sum.balance_residual},
                      {"iterations", sum.iterations},
                      {"converged", sum.converged},
                      {"status", sum.status.ToString()}};
  if (res.rigid_ik.ok()) {
    j["q_rigid_rad"] = Array(res.q_rigid_rad);
    j["dq_rad"] = Array(st.q_cmd_rad - res.q_rigid_rad);
  }
  return j;
}

void PrintLegSolve(const model::RobotModel& r, const model::LegModel& lm, const Eigen::Vector3d& p,
                   const Eigen::Vector3d& F, const LegSolveResult& res) {
  const model::LegState& st = res.state;
  std::cout << "leg " << lm.name << " (" << r.name << ", " << model::ToString(r.bending)
            << "), target " << VecText(p) << " m, force " << VecText(F) << " N\n"
            << res.summary.BriefReport() << "\n";
  if (!res.summary.converged) return;
  std::cout << "q_cmd_rad         " << VecText(st.q_cmd_rad) << "\n"
            << "q_actual_rad      " << VecText(st.q_actual_rad) << "\n"
            << "deflection_mm     " << VecText(st.deflection_m, 1e3) << "  (per link [wx, wz])\n"
            << "foot_cmd_rigid_m  " << VecText(res.foot_cmd_rigid_m)
            << "  (tell a rigid controller this)\n";
  if (res.rigid_ik.ok())
    std::cout << "q_rigid_rad       " << VecText(res.q_rigid_rad) << "\n"
              << "dq_rad            " << VecText(st.q_cmd_rad - res.q_rigid_rad) << "\n";
}

int RunLegSolve(const LegSolveArgs& a) {
  const Eigen::Vector3d p = Vec3OrUsage("--target", a.target);
  const Eigen::Vector3d F = Vec3OrUsage("--force", a.force);
  model::RobotModel r = LoadRobotForCli(a.robot, a.bending);
  const int li = LegOrUsage(r, "--leg", a.leg);
  const model::LegModel& lm = r.legs[li];
  model::LegStaticsSolver solver(r, li);
  LegSolveResult res;
  res.summary = solver.SolveInverse(p, F, &res.state);
  res.q_rigid_rad = lm.q_nominal_rad;
  res.rigid_ik = model::SolveRigidIk(lm, p, {}, &res.q_rigid_rad);
  res.foot_cmd_rigid_m =
      model::BodyFootPosition<double>(lm, r.bending, res.state.q_cmd_rad.data(), nullptr);
  if (a.json)
    PrintJson(LegSolveJson(a, r, lm, p, F, res));
  else
    PrintLegSolve(r, lm, p, F, res);
  const model::LegStaticsSummary& sum = res.summary;
  if (!sum.converged)
    throw util::Error("leg-solve: " + (sum.status.ok() ? sum.BriefReport() : sum.status.message()));
  return 0;
}

void RegisterLegSolve(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<LegSolveArgs>();
  auto* c = app.add_subcommand(
      "leg-solve",
      "Inverse compliant statics of one leg (paper eq. 6): the command angles q_cmd that put the "
      "DEFLECTED foot at --target under the foot force --force. SI units, body frame.");
  c->add_option("--robot", a->robot, "robot file (default: the bundled EF-I, data/robots/ef1.yaml)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
  c->add_option("--leg", a->leg, "leg name, e.g. RF")->required();
  c->add_option("--target", a->target, "target foot position X,Y,Z (m, body frame)")->required();
  c->add_option("--force", a->force,
                "force applied TO the foot BY the surface FX,FY,FZ (N, body axes; on the ceiling "
                "the surface pulls: FZ < 0). Default 0,0,0");
  c->add_option("--bending", a->bending,
                "override the robot file's bending model: paper_atan | euler_bernoulli");
  c->add_flag("--json", a->json,
              "print JSON: q_cmd_rad, q_actual_rad, deflection_m (per link [wx, wz], m), "
              "foot_cmd_rigid_m (rigid FK at q_cmd, body frame, m), residual_m, iterations, "
              "converged; also q_rigid_rad (rigid IK of the target), dq_rad = q_cmd - q_rigid, "
              "balance_residual, status");
  c->callback([a, &ctx] { ctx.run = [a] { return RunLegSolve(*a); }; });
}

// ---------------------------------------------------------------- sag

struct SagArgs {
  std::string robot = DefaultRobotPath(), q_cmd, stance, anchors, bending;
  bool nominal = false, json = false;
  double angle_deg = 180.0, payload_kg = 0.0;
};

// Flags and the CSVs they name -> the sag problem.
model::SagProblem SagProblemFromFlags(const SagArgs& a, const model::RobotModel& r) {
  model::SagProblem prob;
  prob.stance.assign(r.num_legs(), a.stance.empty());
  if (!a.stance.empty())
    for (const std::string& name : ParseNamesFlag("--stance", a.stance))
      prob.stance[LegOrUsage(r, "--stance", name)] = true;
  if (a.nominal) {
    for (const model::LegModel& l : r.legs) prob.q_cmd_rad.push_back(l.q_nominal_rad);
  } else {
    prob.q_cmd_rad = util::ValueOrThrow(model::ReadQCmdCsv(r, a.q_cmd));
  }
  if (!a.anchors.empty())
    prob.nominal_body_p_anchor_m =
        util::ValueOrThrow(model::ReadAnchorsCsv(r, a.anchors, prob.stance, prob.q_cmd_rad));
  prob.payload_kg = a.payload_kg;
  return prob;
}

nlohmann::json SagJson(const SagArgs& a, const model::RobotModel& r, const model::SagProblem& prob,
                       const model::SagResult& s) {
  nlohmann::json forces = nlohmann::json::object(), feet = nlohmann::json::object();
  nlohmann::json names = nlohmann::json::array();
  for (int i = 0; i < r.num_legs(); ++i) {
    if (!prob.stance[i]) continue;
    names.push_back(r.legs[i].name);
    forces[r.legs[i].name] = Array(s.foot_forces_N[i]);
    feet[r.legs[i].name] = Array(s.legs[i].body_p_foot_m);
  }
  return {{"robot", a.robot},
          {"bending_model", model::ToString(r.bending)},
          {"climbing_angle_deg", a.angle_deg},
          {"roll_deg", s.rpy_rad.x() * util::kDegPerRad},
          {"pitch_deg", s.rpy_rad.y() * util::kDegPerRad},
          {"yaw_deg", s.rpy_rad.z() * util::kDegPerRad},
          {"com_offset_m", Array(s.com_offset_m)},
          {"nominal_p_body_m", Array(s.nominal_p_body_m)},
          {"stance", names},
          {"foot_forces_N", forces},
          {"body_p_foot_m", feet},
          {"iterations", s.iterations},
          {"residual", s.residual},
          {"converged", s.converged}};
}

int RunSag(const SagArgs& a) {
  if (a.q_cmd.empty() == !a.nominal)
    throw UsageError("--q-cmd/--nominal: give exactly one of --q-cmd FILE or --nominal");
  if (!std::isfinite(a.angle_deg)) throw UsageError("--angle-deg: expected a finite angle (deg)");
  if (!(a.payload_kg >= 0) || !(a.payload_kg <= 1000))
    throw UsageError("--payload-kg: expected a mass in 0..1000 kg");
  model::RobotModel r = LoadRobotForCli(a.robot, a.bending);
  const model::SagProblem prob = SagProblemFromFlags(a, r);
  model::SagOptions opt;
  opt.climbing_angle_rad = a.angle_deg / util::kDegPerRad;
  ThrowIfInvalidOptions(opt.Validate(), {{"climbing_angle_rad", "--angle-deg"}});
  auto res = model::SolveSag(r, prob, opt);
  if (!res.ok()) {
    if (a.json) PrintJson({{"converged", false}, {"status", res.status().ToString()}});
    throw util::Error(res.status().message());
  }
  const model::SagResult& s = *res;
  if (a.json) {
    PrintJson(SagJson(a, r, prob, s));
  } else {
    std::cout << r.name << " (" << model::ToString(r.bending) << "), climbing angle "
              << Fmt(a.angle_deg, 6) << " deg\n"
              << s.BriefReport() << "\n";
    for (int i = 0; i < r.num_legs(); ++i)
      if (prob.stance[i])
        std::cout << "  " << r.legs[i].name << " foot force " << VecText(s.foot_forces_N[i])
                  << " N\n";
  }
  return 0;
}

void RegisterSag(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<SagArgs>();
  auto* c = app.add_subcommand(
      "sag",
      "Whole-robot static sag (paper Fig. 1a): stance feet fixed on the surface, legs held at "
      "their command angles, gravity on the CoM; solves the 6-DoF body pose at equilibrium.");
  c->add_option("--robot", a->robot, "robot file (default: the bundled EF-I, data/robots/ef1.yaml)")
      ->check(InputFile(InputKind::kYaml, "a robot file (YAML)"));
  c->add_option("--q-cmd", a->q_cmd,
                "CSV of command angles, header leg,q1_rad,q2_rad,q3_rad (one column per joint in "
                "chain order, rad), one row per leg")
      ->check(InputFile(InputKind::kCsvTable, "a CSV file"));
  c->add_flag("--nominal", a->nominal, "use each leg's q_nominal_rad as command angles");
  c->add_option("--stance", a->stance, "stance legs, e.g. RF,LH,RH (default: all legs)");
  c->add_option("--angle-deg", a->angle_deg,
                "climbing angle (deg): 0 floor, 90 wall, 180 ceiling (default 180)");
  c->add_option("--payload-kg", a->payload_kg, "extra mass at the CoM (kg, default 0)");
  c->add_option("--anchors", a->anchors,
                "CSV leg,x_m,y_m,z_m: stance foot anchors in the nominal body frame (m); default "
                "the rigid FK of the command angles")
      ->check(InputFile(InputKind::kCsvTable, "a CSV file"));
  c->add_option("--bending", a->bending,
                "override the robot file's bending model: paper_atan | euler_bernoulli");
  c->add_flag("--json", a->json,
              "print JSON: roll_deg, pitch_deg, yaw_deg (ZYX, body relative to the nominal "
              "pose), com_offset_m [x,y,z] (nominal frame, m), foot_forces_N {leg: [fx,fy,fz]} "
              "(on the feet by the surface, body axes, stance legs), converged; also "
              "iterations, residual, stance, nominal_p_body_m");
  c->callback([a, &ctx] { ctx.run = [a] { return RunSag(*a); }; });
}

// ---------------------------------------------------------------- import-urdf

struct ImportUrdfArgs {
  std::string urdf, stiffness, out;
  bool json = false;
};

int RunImportUrdf(const ImportUrdfArgs& a) {
  CheckOutputsAreNotInputs({{"ROBOT.urdf", a.urdf}, {"--stiffness", a.stiffness}},
                           {{"--out", a.out}});
  Outputs outputs;
  const std::string out_tmp = outputs.File(a.out);
  const model::RobotModel r = util::ValueOrThrow(model::ImportUrdf(a.urdf, a.stiffness));
  outputs.ThrowIfError(model::SaveRobot(r, out_tmp, RunProvenance()));
  outputs.Commit();
  if (a.json) {
    nlohmann::json legs = nlohmann::json::array();
    for (const model::LegModel& l : r.legs)
      legs.push_back({{"name", l.name},
                      {"joints", l.num_joints()},
                      {"links", l.num_links()},
                      {"chain_elements", l.chain.size()}});
    PrintJson({{"robot", r.name},
               {"out", a.out},
               {"mass_kg", r.mass_kg},
               {"body_p_com_m", Array(r.body_p_com_m)},
               {"legs", legs}});
    return 0;
  }
  Info() << TerminalSafe(r.name) << ": " << r.num_legs() << " legs (" << r.LegNames() << "), mass "
         << Fmt(r.mass_kg, 6) << " kg, CoM " << VecText(r.body_p_com_m, 1e3)
         << " mm (body frame)\n";
  for (const model::LegModel& l : r.legs)
    Info() << "  " << l.name << ": " << l.num_joints() << " joints, " << l.num_links() << " links, "
           << l.chain.size() << " chain elements\n";
  Info() << "wrote " << a.out << "\n";
  return 0;
}

void RegisterImportUrdf(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<ImportUrdfArgs>();
  auto* c = app.add_subcommand(
      "import-urdf",
      "Robot file from a URDF and a side file (docs/robot-format.md, \"Importing a URDF\"): "
      "legs are the chains from the base link to each foot link the side file names, joint "
      "origins and axes become transform and joint elements, mass and CoM come from the "
      "inertials; link lengths, bending placement, stiffnesses, q_nominal, closed-form IK signs, "
      "bending model and gravity from the side file.");
  c->add_option("urdf", a->urdf, "ROBOT.urdf: the URDF file (XML)")
      ->required()
      ->check(InputFile(InputKind::kYaml, "a URDF file (XML)"));
  c->add_option("--stiffness", a->stiffness,
                "SIDE.yaml: feet, link lengths, bending placement and stiffness (YAML)")
      ->required()
      ->check(InputFile(InputKind::kYaml, "a URDF side file (YAML)"));
  c->add_option("--out", a->out, "robot file to write (YAML, docs/robot-format.md)")->required();
  c->add_flag("--json", a->json,
              "print JSON: robot, out, mass_kg, body_p_com_m [x,y,z] (m), legs [{name, joints, "
              "links, chain_elements}]");
  c->callback([a, &ctx] { ctx.run = [a] { return RunImportUrdf(*a); }; });
}

}  // namespace

void RegisterModelCommands(CLI::App& app, Context& ctx) {
  RegisterLegSolve(app, ctx);
  RegisterSag(app, ctx);
  RegisterImportUrdf(app, ctx);
}

}  // namespace fgc::cli
