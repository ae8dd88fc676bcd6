// fgc.RobotModel and the model module: robot files, leg statics (forward / inverse / foot
// force), rigid IK and FK, whole-robot sag.
#include <memory>
#include <string>
#include <vector>

#include "fgc/model/leg_ik.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/model/leg_statics.h"
#include "fgc/model/robot_model.h"
#include "fgc/model/robot_sag.h"
#include "fgc/python/common.h"

namespace fgc::python {
namespace {

using Vector3 = Eigen::Vector3d;

std::string BendingName(const model::RobotModel& r) { return model::ToString(r.bending); }
void SetBending(model::RobotModel& r, const std::string& s) {
  if (!model::FromString(s, &r.bending))
    throw py::value_error("bending: expected paper_atan or euler_bernoulli, got '" + s + "'");
}

Eigen::VectorXd Joints(const model::LegModel& leg, const Eigen::VectorXd& q, const char* what) {
  if (q.size() != leg.num_joints())
    throw py::value_error(std::string(what) + ": expected " + std::to_string(leg.num_joints()) +
                          " joint angles for leg " + leg.name + ", got " +
                          std::to_string(q.size()));
  return q;
}

// A leg's statics solver with its own copy of the robot (the solver points into it; later edits
// of the Python robot do not reach a solver already built) and the state it warm-starts from.
class LegSolver {
 public:
  LegSolver(const model::RobotModel& robot, const py::object& leg,
            const model::LegStaticsOptions& options)
      : robot_(std::make_shared<const model::RobotModel>(robot)),
        solver_((CheckOptions(options), *robot_), LegIndex(*robot_, leg), options) {}

  py::dict Inverse(const Vector3& target_m, const Vector3& force_N, bool warm_start) {
    if (!warm_start) state_ = {};
    model::LegStaticsSummary s;
    {
      py::gil_scoped_release free;
      s = solver_.SolveInverse(target_m, force_N, &state_);
    }
    return Result(s);
  }
  py::dict Forward(const Eigen::VectorXd& q_cmd_rad, const Vector3& force_N, bool warm_start) {
    const Eigen::VectorXd q = Joints(solver_.leg(), q_cmd_rad, "q_cmd_rad");
    if (!warm_start) state_ = {};
    const model::LegStaticsSummary s = solver_.SolveForward(q, force_N, &state_);
    return Result(s);
  }
  py::dict FootForce(const Eigen::VectorXd& q_cmd_rad, const Vector3& foot_m, bool warm_start) {
    const Eigen::VectorXd q = Joints(solver_.leg(), q_cmd_rad, "q_cmd_rad");
    if (!warm_start) state_ = {};
    const model::LegStaticsSummary s = solver_.SolveFootForce(q, foot_m, &state_);
    py::dict d = Result(s);
    d["foot_force_jacobian_N_per_m"] = Eigen::Matrix3d(solver_.foot_force_jacobian());
    return d;
  }
  // The inverse solve alone, for timing loops: q_cmd (rad) or fgc.Error when not converged.
  Eigen::VectorXd QCmd(const Vector3& target_m, const Vector3& force_N) {
    const model::LegStaticsSummary s = solver_.SolveInverse(target_m, force_N, &state_);
    if (!s.converged)
      Check(s.status.ok() ? util::Status(util::StatusCode::kNoConvergence, s.BriefReport())
                          : s.status);
    return state_.q_cmd_rad;
  }
  void Reset() { state_ = {}; }
  const model::LegStaticsSolver& solver() const { return solver_; }
  const model::RobotModel& robot() const { return *robot_; }

 private:
  py::dict Result(const model::LegStaticsSummary& s) const {
    py::dict d;
    d["converged"] = s.converged;
    d["valid"] = s.valid;
    d["iterations"] = s.iterations;
    d["residual_m"] = s.residual_m;
    d["balance_residual"] = s.balance_residual;
    d["status"] = s.status.ToString();
    d["q_cmd_rad"] = Eigen::VectorXd(state_.q_cmd_rad);
    d["q_actual_rad"] = Eigen::VectorXd(state_.q_actual_rad);
    d["deflection_m"] = Eigen::VectorXd(state_.deflection_m);
    d["force_N"] = state_.force_N;
    d["body_p_foot_m"] = state_.body_p_foot_m;
    return d;
  }
  std::shared_ptr<const model::RobotModel> robot_;
  model::LegStaticsSolver solver_;
  model::LegState state_;
};

// `fgc leg-solve --json`: inverse statics + the rigid IK of the same target.
py::dict LegSolve(const model::RobotModel& robot, const py::object& leg, const Vector3& target_m,
                  const Vector3& force_N, const model::LegStaticsOptions& options) {
  LegSolver solver(robot, leg, options);
  py::dict d = solver.Inverse(target_m, force_N, /*warm_start=*/false);
  const model::LegModel& lm = solver.solver().leg();
  d["leg"] = lm.name;
  d["bending_model"] = model::ToString(robot.bending);
  d["target_m"] = target_m;
  const Eigen::VectorXd q_cmd = d["q_cmd_rad"].cast<Eigen::VectorXd>();
  d["foot_cmd_rigid_m"] =
      Vector3(model::BodyFootPosition<double>(lm, robot.bending, q_cmd.data(), nullptr));
  d["foot_deflected_m"] = d["body_p_foot_m"];
  Eigen::VectorXd q_rigid = lm.q_nominal_rad;
  if (model::SolveRigidIk(lm, target_m, {}, &q_rigid).ok()) {
    d["q_rigid_rad"] = q_rigid;
    d["dq_rad"] = Eigen::VectorXd(q_cmd - q_rigid);
  }
  return d;
}

py::dict SolveSag(const model::RobotModel& robot, const py::object& q_cmd, const py::object& stance,
                  const py::object& anchors, double payload_kg, const model::SagOptions& options) {
  model::SagProblem prob;
  const StanceSet st = ToStance(robot, stance);
  for (int i = 0; i < robot.num_legs(); ++i) prob.stance.push_back(st.Has(i));
  if (q_cmd.is_none()) {
    for (const model::LegModel& l : robot.legs) prob.q_cmd_rad.push_back(l.q_nominal_rad);
  } else {
    const auto rows = q_cmd.cast<std::vector<Eigen::VectorXd>>();
    if (static_cast<int>(rows.size()) != robot.num_legs())
      throw py::value_error("q_cmd_rad: expected one row per leg (" + robot.LegNames() + ")");
    for (int i = 0; i < robot.num_legs(); ++i)
      prob.q_cmd_rad.push_back(Joints(robot.legs[i], rows[i], "q_cmd_rad"));
  }
  if (!anchors.is_none()) {
    const LegRows a = anchors.cast<LegRows>();
    const LegVectors v = ToLegVectors(robot, a, "anchors_m");
    prob.nominal_body_p_anchor_m.assign(v.begin(), v.begin() + robot.num_legs());
  }
  prob.payload_kg = payload_kg;
  CheckOptions(options);
  util::Expected<model::SagResult> res = [&] {
    py::gil_scoped_release free;
    return model::SolveSag(robot, prob, options);
  }();
  const model::SagResult s = Value(std::move(res));
  LegRows forces = LegRows::Zero(robot.num_legs(), 3), feet = forces;
  for (int i = 0; i < robot.num_legs(); ++i) {
    forces.row(i) = s.foot_forces_N[i].transpose();
    feet.row(i) = s.legs[i].body_p_foot_m.transpose();
  }
  py::dict d;
  d["converged"] = s.converged;
  d["iterations"] = s.iterations;
  d["residual"] = s.residual;
  d["status"] = s.status.ToString();
  d["rpy_rad"] = s.rpy_rad;
  d["com_offset_m"] = s.com_offset_m;
  d["nominal_R_body"] = s.nominal_R_body;
  d["nominal_p_body_m"] = s.nominal_p_body_m;
  d["stance"] = StanceNames(robot, st);
  d["foot_forces_N"] = forces;
  d["body_p_foot_m"] = feet;
  return d;
}

}  // namespace

void BindModel(py::module_& m) {
  py::class_<model::Link>(m, "Link", "One compliant link of a leg chain.")
      .def_readwrite("name", &model::Link::name)
      .def_readwrite("length_m", &model::Link::length_m, "link length L (m)")
      .def_readwrite("k_x_N_per_m", &model::Link::k_x_N_per_m,
                     "tip stiffness 3 EI / L^3 for bending in x (N/m)")
      .def_readwrite("k_z_N_per_m", &model::Link::k_z_N_per_m,
                     "tip stiffness 3 EI / L^3 for bending in z (N/m)")
      .def_property_readonly("EI_x_Nm2", &model::Link::EI_x_Nm2, "flexural rigidity, x (N m^2)")
      .def_property_readonly("EI_z_Nm2", &model::Link::EI_z_Nm2, "flexural rigidity, z (N m^2)");
  py::class_<model::Joint>(m, "Joint", "One active joint (servo) of a leg.")
      .def_readwrite("name", &model::Joint::name)
      .def_readwrite("stiffness_Nm_per_rad", &model::Joint::stiffness_Nm_per_rad,
                     "servo stiffness (N m/rad); inf = rigid")
      .def_readwrite("lower_rad", &model::Joint::lower_rad, "lower limit (rad)")
      .def_readwrite("upper_rad", &model::Joint::upper_rad, "upper limit (rad)");
  py::class_<model::LegModel>(m, "LegModel",
                              "One leg: a modified-DH chain with compliant links (body frame).")
      .def_readwrite("name", &model::LegModel::name)
      .def_readwrite("body_p_shoulder_m", &model::LegModel::body_p_shoulder_m,
                     "shoulder position in the body frame (m)")
      .def_readwrite("body_R_shoulder", &model::LegModel::body_R_shoulder)
      .def_readwrite("q_nominal_rad", &model::LegModel::q_nominal_rad, "nominal joint angles (rad)")
      .def_readwrite("ankle_stiffness_Nm_per_rad", &model::LegModel::ankle_stiffness_Nm_per_rad)
      .def_property_readonly("num_joints", &model::LegModel::num_joints)
      .def_property_readonly("num_links", &model::LegModel::num_links)
      .def(
          "link", [](model::LegModel& l, int i) -> model::Link& { return l.links.at(i); },
          py::return_value_policy::reference_internal, "Link i (a live reference: edit in place).")
      .def(
          "joint", [](model::LegModel& l, int i) -> model::Joint& { return l.joints.at(i); },
          py::return_value_policy::reference_internal, "Joint i (a live reference: edit in place).")
      .def_property_readonly(
          "links", [](const model::LegModel& l) { return l.links; },
          "copies of the links (edit through link(i))")
      .def_property_readonly(
          "joints", [](const model::LegModel& l) { return l.joints; },
          "copies of the joints (edit through joint(i))");

  py::class_<model::RobotModel, RobotPtr>(
      m, "RobotModel",
      "A robot description (docs/robot-format.md). Solvers built from it take their own copy, so "
      "edits made later do not reach them.")
      .def(py::init(
               [](const model::RobotModel& r) { return std::make_shared<model::RobotModel>(r); }),
           "A copy.")
      .def_readwrite("name", &model::RobotModel::name)
      .def_readonly("source_path", &model::RobotModel::source_path)
      .def_readwrite("mass_kg", &model::RobotModel::mass_kg, "total mass (kg)")
      .def_readwrite("gravity_mps2", &model::RobotModel::gravity_mps2, "g (m/s^2)")
      .def_readwrite("body_p_com_m", &model::RobotModel::body_p_com_m, "CoM, body frame (m)")
      .def_readwrite("body_size_m", &model::RobotModel::body_size_m)
      .def_property("bending", &BendingName, &SetBending,
                    "bending model: 'paper_atan' (default) or 'euler_bernoulli'")
      .def_property_readonly("num_legs", &model::RobotModel::num_legs)
      .def_property_readonly("leg_names",
                             [](const model::RobotModel& r) {
                               std::vector<std::string> n;
                               for (const auto& l : r.legs) n.push_back(l.name);
                               return n;
                             })
      .def(
          "leg",
          [](model::RobotModel& r, const py::object& leg) -> model::LegModel& {
            return r.legs[LegIndex(r, leg)];
          },
          py::return_value_policy::reference_internal, py::arg("leg"),
          "Leg by name or index (a live reference: edit in place).")
      .def("leg_index", &model::RobotModel::LegIndex, py::arg("name"), "index of a leg, or -1")
      .def("to_yaml", &model::RobotToYaml, "The robot file text (docs/robot-format.md).")
      .def("copy",
           [](const model::RobotModel& r) { return std::make_shared<model::RobotModel>(r); })
      .def("__repr__", [](const model::RobotModel& r) {
        return "<fgc.RobotModel '" + r.name + "', legs " + r.LegNames() + ", " +
               std::to_string(r.mass_kg) + " kg>";
      });

  m.def(
      "load_robot",
      [](const std::string& path) {
        return std::make_shared<model::RobotModel>(Value(model::LoadRobot(path)));
      },
      py::arg("path"),
      "Loads and validates a robot YAML file; fgc.Error names the file and key path.");
  m.def(
      "parse_robot_yaml",
      [](const std::string& text, const std::string& source) {
        return std::make_shared<model::RobotModel>(Value(model::ParseRobotYaml(text, source)));
      },
      py::arg("text"), py::arg("source") = "<string>", "A robot from YAML text.");
  m.def(
      "save_robot",
      [](const model::RobotModel& r, const std::string& path) { Check(model::SaveRobot(r, path)); },
      py::arg("robot"), py::arg("path"), "Writes a robot file (atomically).");
  m.def("gravity_in_body", &model::GravityInBody, py::arg("climbing_angle_rad"),
        py::arg("g_mps2") = 9.8,
        "g in the body frame (m/s^2) for a climbing angle (rad): 0 floor, pi/2 wall, pi ceiling.");
  m.def(
      "foot_position",
      [](const model::RobotModel& r, const py::object& leg, const Eigen::VectorXd& q_rad) {
        const model::LegModel& lm = r.legs[LegIndex(r, leg)];
        const Eigen::VectorXd q = Joints(lm, q_rad, "q_rad");
        return Vector3(model::BodyFootPosition<double>(lm, r.bending, q.data(), nullptr));
      },
      py::arg("robot"), py::arg("leg"), py::arg("q_rad"),
      "Rigid forward kinematics: foot position (m, body frame) at joint angles q (rad).");

  OptionsClass<model::IkOptions>(m, "IkOptions", "Rigid inverse kinematics settings.")
      .def_readwrite("prefer_closed_form", &model::IkOptions::prefer_closed_form,
                     "use the robot file's closed form when valid (default True)")
      .def_readwrite("tolerance_m", &model::IkOptions::tolerance_m,
                     "numeric IK residual (m, default 1e-12)")
      .def_readwrite("max_iterations", &model::IkOptions::max_iterations, "default 100");
  m.def(
      "rigid_ik",
      [](const model::RobotModel& r, const py::object& leg, const Vector3& target_m,
         const model::IkOptions& options) {
        const model::LegModel& lm = r.legs[LegIndex(r, leg)];
        CheckOptions(options);
        Eigen::VectorXd q = lm.q_nominal_rad;
        Check(model::SolveRigidIk(lm, target_m, options, &q));
        return q;
      },
      py::arg("robot"), py::arg("leg"), py::arg("target_m"),
      py::arg("options") = model::IkOptions{},
      "Joint angles (rad) putting the rigid foot at target_m (m, body frame); fgc.Error when "
      "unreachable.");

  OptionsClass<model::LegStaticsOptions>(m, "LegStaticsOptions", "Leg statics (Newton) settings.")
      .def_readwrite("tolerance_m", &model::LegStaticsOptions::tolerance_m,
                     "position residual (m, default 1e-11)")
      .def_readwrite("tolerance_N", &model::LegStaticsOptions::tolerance_N,
                     "spring-balance residual (N, N m, default 1e-9)")
      .def_readwrite("max_iterations", &model::LegStaticsOptions::max_iterations, "default 30")
      .def_readwrite("max_deflection_ratio", &model::LegStaticsOptions::max_deflection_ratio,
                     "validity: |w| / L at most this (default 0.5; inf = off)");

  py::class_<LegSolver>(
      m, "LegSolver",
      "Compliant statics of one leg (paper eq. 6/7). Forces are applied TO the foot BY the "
      "surface (N, body axes); positions in m, body frame. Keeps the last state as the warm "
      "start of the next solve. Results are dicts: converged, valid, iterations, residual_m, "
      "balance_residual, status, q_cmd_rad, q_actual_rad, deflection_m (per link [wx, wz], m), "
      "force_N, body_p_foot_m.")
      .def(py::init<const model::RobotModel&, const py::object&, const model::LegStaticsOptions&>(),
           py::arg("robot"), py::arg("leg"), py::arg("options") = model::LegStaticsOptions{})
      .def("solve_inverse", &LegSolver::Inverse, py::arg("target_m"),
           py::arg("force_N") = Vector3::Zero(), py::arg("warm_start") = true,
           "Command angles that put the DEFLECTED foot at target_m under force_N.")
      .def("solve_forward", &LegSolver::Forward, py::arg("q_cmd_rad"),
           py::arg("force_N") = Vector3::Zero(), py::arg("warm_start") = true,
           "Deflected foot for command angles q_cmd_rad under force_N.")
      .def("solve_foot_force", &LegSolver::FootForce, py::arg("q_cmd_rad"),
           py::arg("body_p_foot_m"), py::arg("warm_start") = true,
           "Force the surface must apply to hold the foot at body_p_foot_m; also "
           "foot_force_jacobian_N_per_m (3x3).")
      .def("q_cmd", &LegSolver::QCmd, py::arg("target_m"), py::arg("force_N") = Vector3::Zero(),
           "Inverse statics returning only q_cmd (rad), warm-started: the fast path for loops.")
      .def("reset", &LegSolver::Reset, "Forget the warm start.")
      .def_property_readonly("leg_index", [](const LegSolver& s) { return s.solver().leg_index(); })
      .def_property_readonly("leg_name", [](const LegSolver& s) { return s.solver().leg().name; });

  m.def("leg_solve", &LegSolve, py::arg("robot"), py::arg("leg"), py::arg("target_m"),
        py::arg("force_N") = Vector3::Zero(), py::arg("options") = model::LegStaticsOptions{},
        "`fgc leg-solve --json`: the LegSolver result plus leg, bending_model, target_m, "
        "foot_cmd_rigid_m (rigid FK at q_cmd), foot_deflected_m and, when the rigid IK of the "
        "target exists, q_rigid_rad and dq_rad = q_cmd - q_rigid (rad).");

  OptionsClass<model::SagOptions>(m, "SagOptions", "Whole-robot sag settings.")
      .def_readwrite("climbing_angle_rad", &model::SagOptions::climbing_angle_rad,
                     "0 floor, pi/2 wall, pi ceiling (rad, default pi)")
      .def_readwrite("tolerance", &model::SagOptions::tolerance,
                     "force (N) and moment (N m) balance (default 1e-10)")
      .def_readwrite("max_iterations", &model::SagOptions::max_iterations, "default 50");
  m.def("solve_sag", &SolveSag, py::arg("robot"), py::arg("q_cmd_rad") = py::none(),
        py::arg("stance") = py::none(), py::arg("anchors_m") = py::none(),
        py::arg("payload_kg") = 0.0, py::arg("options") = model::SagOptions{},
        "`fgc sag`: body pose at the static equilibrium with the stance feet fixed. q_cmd_rad: "
        "one row of joint angles per leg (rad; None = each leg's q_nominal_rad); stance: leg "
        "names or one bool per leg (None = all); anchors_m: (n, 3) anchors in the nominal body "
        "frame (m; None = rigid FK of q_cmd). Returns a dict: rpy_rad (ZYX roll, pitch, yaw of "
        "the body relative to the nominal pose), com_offset_m, nominal_R_body, "
        "nominal_p_body_m, foot_forces_N (n, 3), body_p_foot_m (n, 3), stance, iterations, "
        "residual, converged. fgc.Error as the CLI when there is no equilibrium.");
}

}  // namespace fgc::python
