// The fgc module: force distribution, gait, offline compensation table (numpy arrays), online
// compensator.
#include <memory>
#include <string>
#include <vector>

#include "fgc/compensation_table.h"
#include "fgc/compensator.h"
#include "fgc/distribution_json.h"
#include "fgc/force_distribution.h"
#include "fgc/gait.h"
#include "fgc/python/common.h"
#include "fgc/util/sha256.h"
#include "fgc/util/version.h"

namespace fgc::python {
namespace {

using RobotConstPtr = std::shared_ptr<const model::RobotModel>;

// Gait built like the CLI's gait flags: the robot's legs around their nominal feet.
struct PyGait {
  RobotConstPtr robot;
  Gait gait;
};

PyGait MakeGait(const model::RobotModel& robot, const GaitOptions& options) {
  std::vector<std::string> names;
  for (const auto& l : robot.legs) names.push_back(l.name);
  return {std::make_shared<const model::RobotModel>(robot),
          Value(Gait::Create(options, names, NominalFeet(robot)))};
}

LegRows NominalFeetRows(const model::RobotModel& robot) {
  const std::vector<Eigen::Vector3d> feet = NominalFeet(robot);
  LegRows rows(robot.num_legs(), 3);
  for (int i = 0; i < robot.num_legs(); ++i) rows.row(i) = feet[i].transpose();
  return rows;
}

// `fgc distribute --json` plus the forces as an (n, 3) array ("forces").
py::dict Distribute(const model::RobotModel& robot, const py::object& stance,
                    const py::object& feet, const ForceDistributionOptions& options) {
  CheckOptions(options);
  const StanceSet st = ToStance(robot, stance);
  const LegVectors p = feet.is_none() ? ToLegVectors(robot, NominalFeetRows(robot), "feet_m")
                                      : ToLegVectors(robot, feet.cast<LegRows>(), "feet_m");
  ForceDistributor dist(robot, options);
  LegVectors f = ZeroLegVectors();
  const ForceDistributionSummary sum = dist.Solve(st, p, &f);
  py::dict d = JsonToPy(ToJson(sum, robot, st, f, options));
  d["forces"] = FromLegVectors(f, robot.num_legs());
  d["ok"] = sum.status.ok();
  return d;
}

// The table as arrays: S samples, n legs, m joints per leg.
py::dict TableArrays(const CompensationTable& t) {
  const py::ssize_t S = static_cast<py::ssize_t>(t.samples.size());
  const py::ssize_t n = static_cast<py::ssize_t>(t.leg_names.size()), m = t.num_joints;
  py::array_t<double> t_s(S), dq({S, n, m}), q_rigid({S, n, m}), q_cmd({S, n, m}),
      force({S, n, py::ssize_t{3}}), foot_rigid({S, n, py::ssize_t{3}}),
      foot_cmd({S, n, py::ssize_t{3}});
  py::array_t<int> phase(S);
  py::array_t<bool> stance({S, n}), balanced(S);
  auto ts = t_s.mutable_unchecked<1>();
  auto ph = phase.mutable_unchecked<1>();
  auto ba = balanced.mutable_unchecked<1>();
  auto st = stance.mutable_unchecked<2>();
  auto a_dq = dq.mutable_unchecked<3>(), a_qr = q_rigid.mutable_unchecked<3>(),
       a_qc = q_cmd.mutable_unchecked<3>(), a_f = force.mutable_unchecked<3>(),
       a_fr = foot_rigid.mutable_unchecked<3>(), a_fc = foot_cmd.mutable_unchecked<3>();
  for (py::ssize_t k = 0; k < S; ++k) {
    const TableSample& s = t.samples[k];
    ts(k) = s.t_s;
    ph(k) = s.phase;
    ba(k) = s.balanced;
    for (py::ssize_t i = 0; i < n; ++i) {
      const TableLegEntry& e = s.legs[i];
      st(k, i) = e.stance;
      for (py::ssize_t j = 0; j < m; ++j) {
        a_dq(k, i, j) = e.dq_rad(j);
        a_qr(k, i, j) = e.q_rigid_rad(j);
        a_qc(k, i, j) = e.q_cmd_rad(j);
      }
      for (py::ssize_t a = 0; a < 3; ++a) {
        a_f(k, i, a) = e.force_N(a);
        a_fr(k, i, a) = e.foot_rigid_m(a);
        a_fc(k, i, a) = e.foot_cmd_m(a);
      }
    }
  }
  py::dict d;
  d["t_s"] = t_s;
  d["phase"] = phase;
  d["balanced"] = balanced;
  d["stance"] = stance;
  d["dq_rad"] = dq;
  d["q_rigid_rad"] = q_rigid;
  d["q_cmd_rad"] = q_cmd;
  d["force_N"] = force;
  d["foot_rigid_m"] = foot_rigid;
  d["foot_cmd_m"] = foot_cmd;
  return d;
}

// Online compensator with numpy in and out.
class PyCompensator {
 public:
  PyCompensator(const model::RobotModel& robot, const CompensatorOptions& options)
      : comp_((CheckOptions(options), std::make_shared<const model::RobotModel>(robot)), options) {}

  CompensatorSummary Update(const py::object& stance, const LegRows& feet_m) {
    const model::RobotModel& r = comp_.robot();
    const StanceSet st = ToStance(r, stance);
    const LegVectors p = ToLegVectors(r, feet_m, "feet_m");
    return comp_.Update(st, p);
  }
  // Stance as a bit mask (bit i = leg i): the cheapest call from a control loop.
  CompensatorSummary UpdateMask(unsigned mask, const LegRows& feet_m) {
    StanceSet st;
    for (int i = 0; i < comp_.robot().num_legs(); ++i) st.Set(i, (mask >> i) & 1u);
    return comp_.Update(st, ToLegVectors(comp_.robot(), feet_m, "feet_m"));
  }
  Eigen::MatrixXd Joints(int which) const {
    const model::RobotModel& r = comp_.robot();
    const int m = r.num_legs() ? r.legs[0].num_joints() : 0;
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(r.num_legs(), m);
    for (int i = 0; i < r.num_legs(); ++i) {
      const LegCommand& c = comp_.command(i);
      const JointVector& v = which == 0 ? c.q_cmd_rad : which == 1 ? c.q_rigid_rad : c.dq_rad;
      out.row(i).head(v.size()) = v.transpose();
    }
    return out;
  }
  LegRows Forces() const {
    LegRows f(comp_.robot().num_legs(), 3);
    for (int i = 0; i < comp_.robot().num_legs(); ++i)
      f.row(i) = comp_.command(i).force_N.transpose();
    return f;
  }
  py::dict Command(const py::object& leg) const {
    const LegCommand& c = comp_.command(LegIndex(comp_.robot(), leg));
    py::dict d;
    d["stance"] = c.stance;
    d["q_rigid_rad"] = Eigen::VectorXd(c.q_rigid_rad);
    d["q_cmd_rad"] = Eigen::VectorXd(c.q_cmd_rad);
    d["dq_rad"] = Eigen::VectorXd(c.dq_rad);
    d["force_N"] = c.force_N;
    d["body_p_target_m"] = c.body_p_target_m;
    return d;
  }
  OnlineCompensator& comp() { return comp_; }

 private:
  OnlineCompensator comp_;
};

}  // namespace

void BindFgc(py::module_& m) {
  m.def("nominal_feet", &NominalFeetRows, py::arg("robot"),
        "Rigid FK at each leg's q_nominal_rad: (n, 3) feet, body frame (m).");
  m.def(
      "stance_mask",
      [](const model::RobotModel& r, const py::object& stance) {
        return ToStance(r, stance).bits();
      },
      py::arg("robot"), py::arg("stance"),
      "Leg names / bools -> the bit mask of OnlineCompensator.update_mask (bit i = leg i).");

  OptionsClass<BoxQpOptions>(m, "BoxQpOptions", "Active-set box QP settings.")
      .def_readwrite("max_iterations", &BoxQpOptions::max_iterations, "default 200")
      .def_readwrite("pivot_tolerance", &BoxQpOptions::pivot_tolerance, "default 1e-14")
      .def_readwrite("dual_tolerance", &BoxQpOptions::dual_tolerance, "default 1e-13");
  OptionsClass<ForceDistributionOptions>(m, "ForceDistributionOptions",
                                         "Force distribution QP (paper eq. 5) settings.")
      .def_readwrite("climbing_angle_rad", &ForceDistributionOptions::climbing_angle_rad,
                     "0 floor, pi/2 wall, pi ceiling (rad, default pi)")
      .def_readwrite("S", &ForceDistributionOptions::S,
                     "6x6 wrench-balance weight (default 500 I6)")
      .def_readwrite("W_diagonal", &ForceDistributionOptions::W_diagonal,
                     "per-foot force weight (x, y, z), default (1, 1, 1)")
      .def_readwrite("alpha", &ForceDistributionOptions::alpha, "regularisation, default 1")
      .def_readwrite("lower_N", &ForceDistributionOptions::lower_N, "box, default -5 N")
      .def_readwrite("upper_N", &ForceDistributionOptions::upper_N, "box, default +5 N")
      .def_readwrite("payload_kg", &ForceDistributionOptions::payload_kg, "extra mass (kg)")
      .def_readwrite("wrench_tolerance", &ForceDistributionOptions::wrench_tolerance,
                     "infeasible above this |A f + F_c|_inf (N, N m; default 1e-6)")
      .def_readwrite("check_feasibility", &ForceDistributionOptions::check_feasibility)
      .def_readwrite("warm_start", &ForceDistributionOptions::warm_start)
      .def_readwrite("qp", &ForceDistributionOptions::qp)
      .def("set_scalar_s", &ForceDistributionOptions::SetScalarS, py::arg("s"), "S = s I6");
  m.def("distribute", &Distribute, py::arg("robot"), py::arg("stance"),
        py::arg("feet_m") = py::none(), py::arg("options") = ForceDistributionOptions{},
        "`fgc distribute --json`: forces TO the feet BY the surface (N, body axes) for the "
        "stance legs (names or one bool per leg); feet_m (n, 3) in m, None = nominal feet. The "
        "dict has the CLI's keys (forces_N, wrench_residual, status, ...) plus 'forces' (n, 3; "
        "zero for swing legs) and 'ok'. An infeasible stance is a value (ok False), not an error.");

  OptionsClass<GaitOptions>(m, "GaitOptions", "Periodic gait settings (docs/ef1-facts.md §7).")
      .def_property(
          "type", [](const GaitOptions& o) { return std::string(ToString(o.type)); },
          [](GaitOptions& o, const std::string& s) {
            if (!FromString(s, &o.type))
              throw py::value_error("type: expected ambling or trot, got '" + s + "'");
          },
          "'ambling' (default) or 'trot'")
      .def_readwrite("period_s", &GaitOptions::period_s, "cycle time T (s, default 8)")
      .def_readwrite("duty_factor", &GaitOptions::duty_factor,
                     "stance fraction; <= 0 = gait default (ambling 0.8125, trot 0.5)")
      .def_readwrite("body_velocity_mps", &GaitOptions::body_velocity_mps,
                     "body velocity along +x (m/s, default 0.003)")
      .def_readwrite("step_length_m", &GaitOptions::step_length_m,
                     "stance stroke (m); > 0 overrides the velocity")
      .def_readwrite("step_height_m", &GaitOptions::step_height_m, "swing lift (m, default 0.015)")
      .def_readwrite("order", &GaitOptions::order, "swing order by leg index (empty = robot's)")
      .def_readwrite("trot_pairs", &GaitOptions::trot_pairs);

  py::class_<PyGait>(m, "Gait",
                     "Periodic gait in the body frame around the robot's nominal feet (as the "
                     "CLI builds it). Times in s, positions in m.")
      .def(py::init(&MakeGait), py::arg("robot"), py::arg("options") = GaitOptions{})
      .def_property_readonly("period_s", [](const PyGait& g) { return g.gait.period_s(); })
      .def_property_readonly("duty_factor", [](const PyGait& g) { return g.gait.duty_factor(); })
      .def_property_readonly("body_velocity_mps",
                             [](const PyGait& g) { return g.gait.body_velocity_mps(); })
      .def_property_readonly("stroke_m", [](const PyGait& g) { return g.gait.stroke_m(); })
      .def_property_readonly("leg_names", [](const PyGait& g) { return g.gait.leg_names(); })
      .def_property_readonly(
          "phases",
          [](const PyGait& g) {
            py::list out;
            for (const GaitPhase& p : g.gait.phases()) {
              py::dict d;
              d["start_s"] = p.start_s;
              d["end_s"] = p.end_s;
              d["stance"] = StanceNames(*g.robot, p.stance);
              out.append(d);
            }
            return out;
          },
          "[{start_s, end_s, stance: [names]}] covering [0, T)")
      .def(
          "feet",
          [](const PyGait& g, double t_s) {
            LegVectors v = ZeroLegVectors();
            g.gait.Feet(t_s, &v);
            return FromLegVectors(v, g.gait.num_legs());
          },
          py::arg("t_s"), "Desired feet at time t (n, 3; m, body frame; periodic).")
      .def(
          "stance",
          [](const PyGait& g, double t_s) {
            std::vector<bool> s;
            const StanceSet st = g.gait.Stance(t_s);
            for (int i = 0; i < g.gait.num_legs(); ++i) s.push_back(st.Has(i));
            return s;
          },
          py::arg("t_s"), "Stance flags per leg at time t.")
      .def(
          "stance_mask", [](const PyGait& g, double t_s) { return g.gait.Stance(t_s).bits(); },
          py::arg("t_s"), "Stance at time t as a bit mask (bit i = leg i).")
      .def("phase_index", [](const PyGait& g, double t_s) { return g.gait.PhaseIndex(t_s); })
      .def("swing_start_s",
           [](const PyGait& g, const py::object& leg) {
             return g.gait.SwingStart(LegIndex(*g.robot, leg));
           })
      .def_property_readonly("swing_duration_s",
                             [](const PyGait& g) { return g.gait.SwingDuration(); })
      .def(
          "sampling_instants", [](const PyGait& g, int k) { return g.gait.SamplingInstants(k); },
          py::arg("samples_per_phase") = 1, "Offline sampling instants in [0, T) (s).");

  OptionsClass<CompensatorOptions>(m, "CompensatorOptions", "Online compensator settings.")
      .def_readwrite("forces", &CompensatorOptions::forces)
      .def_readwrite("statics", &CompensatorOptions::statics)
      .def_readwrite("ik", &CompensatorOptions::ik)
      .def_readwrite("enabled", &CompensatorOptions::enabled,
                     "False: 'No FGC' (dq = 0), default True")
      .def_readwrite("fail_if_unbalanced", &CompensatorOptions::fail_if_unbalanced,
                     "fail instead of using the QP compromise (default False)");
  OptionsClass<CompensationTableOptions>(m, "CompensationTableOptions",
                                         "Offline compensation table settings.")
      .def_readwrite("compensator", &CompensationTableOptions::compensator)
      .def_readwrite("samples_per_phase", &CompensationTableOptions::samples_per_phase,
                     ">= 1 instants per gait phase (default 1)")
      .def_readwrite("online", &CompensationTableOptions::online,
                     "replay every tick_s through the online compensator instead")
      .def_readwrite("tick_s", &CompensationTableOptions::tick_s, "online tick (s, default 0.05)");

  py::class_<CompensationTable>(m, "CompensationTable",
                                "Offline FGC table (zero-order hold of dq between samples).")
      .def_readonly("robot_name", &CompensationTable::robot_name)
      .def_readonly("leg_names", &CompensationTable::leg_names)
      .def_readonly("num_joints", &CompensationTable::num_joints)
      .def_readonly("period_s", &CompensationTable::period_s)
      .def_readonly("fgc_enabled", &CompensationTable::fgc_enabled)
      .def_readonly("online", &CompensationTable::online)
      .def_readonly("warnings", &CompensationTable::warnings)
      .def_property_readonly("gait", [](const CompensationTable& t) { return ToString(t.gait); })
      .def("__len__", [](const CompensationTable& t) { return t.samples.size(); })
      .def("sample_at", &CompensationTable::SampleAt, py::arg("t_s"),
           "Index of the sample in force at time t (periodic).")
      .def("arrays", &TableArrays,
           "numpy arrays: t_s (S,), phase (S,), balanced (S,), stance (S, n), dq_rad, "
           "q_rigid_rad, q_cmd_rad (S, n, m; rad), force_N, foot_rigid_m, foot_cmd_m (S, n, 3).")
      .def("csv", &CompensationTableCsv, "The `fgc compensate --format csv` text.")
      .def("json", &CompensationTableJson, "The `fgc compensate --format json` text.")
      .def(
          "c_header",
          [](const CompensationTable& t, bool int16, bool degrees, const std::string& robot_file) {
            CHeaderOptions o;
            o.int16 = int16;
            o.degrees = degrees;
            if (!robot_file.empty()) {
              o.robot_file_sha256 = Value(util::Sha256OfFile(robot_file));
              o.tool_version = util::ToolVersion();
            }
            return Value(CompensationTableCHeader(t, o));
          },
          py::arg("int16") = false, py::arg("degrees") = false, py::arg("robot_file") = "",
          "The `fgc compensate --format c-header` text (--header-int16, --header-degrees; with "
          "robot_file, its SHA-256 and the tool version as macros).");
  m.def(
      "build_compensation_table",
      [](const model::RobotModel& robot, const PyGait& gait,
         const CompensationTableOptions& options) {
        CheckOptions(options);
        util::Expected<CompensationTable> t = [&] {
          py::gil_scoped_release free;
          return BuildCompensationTable(robot, gait.gait, options);
        }();
        return Value(std::move(t));
      },
      py::arg("robot"), py::arg("gait"), py::arg("options") = CompensationTableOptions{},
      "`fgc compensate`: the offline (or, options.online, replayed online) FGC table.");

  py::class_<CompensatorSummary>(m, "CompensatorSummary", "One OnlineCompensator.update().")
      .def_readonly("converged", &CompensatorSummary::converged)
      .def_readonly("balanced", &CompensatorSummary::balanced,
                    "the QP balanced the load within tolerance")
      .def_readonly("statics_iterations", &CompensatorSummary::statics_iterations)
      .def_readonly("max_statics_residual_m", &CompensatorSummary::max_statics_residual_m)
      .def_property_readonly("status",
                             [](const CompensatorSummary& s) { return s.status.ToString(); })
      .def_property_readonly("message",
                             [](const CompensatorSummary& s) { return s.status.message(); })
      .def("brief_report", &CompensatorSummary::BriefReport)
      .def("__bool__", [](const CompensatorSummary& s) { return s.converged; })
      .def("__repr__", &CompensatorSummary::BriefReport);

  py::class_<PyCompensator>(
      m, "OnlineCompensator",
      "Online FGC (paper Fig. 2): per tick, distribute the weight over the stance feet, solve "
      "each stance leg's inverse compliant statics; dq = q_cmd - q_rigid (rad). Owns a copy of "
      "the robot; warm-starts every solver from the previous update.")
      .def(py::init<const model::RobotModel&, const CompensatorOptions&>(), py::arg("robot"),
           py::arg("options") = CompensatorOptions{})
      .def("update", &PyCompensator::Update, py::arg("stance"), py::arg("feet_m"),
           "One control tick: stance (leg names, one bool per leg, or None = all) and the "
           "desired feet (n, 3; m, body frame). A failure is a value (summary.converged False).")
      .def("update_mask", &PyCompensator::UpdateMask, py::arg("stance_mask"), py::arg("feet_m"),
           "update() with the stance as a bit mask (Gait.stance_mask): the fast path.")
      .def_property_readonly(
          "q_cmd_rad", [](const PyCompensator& c) { return c.Joints(0); }, "(n, m) commands")
      .def_property_readonly(
          "q_rigid_rad", [](const PyCompensator& c) { return c.Joints(1); }, "(n, m) rigid IK")
      .def_property_readonly(
          "dq_rad", [](const PyCompensator& c) { return c.Joints(2); }, "(n, m) q_cmd - q_rigid")
      .def_property_readonly("force_N", &PyCompensator::Forces, "(n, 3) surface on foot (N)")
      .def("command", &PyCompensator::Command, py::arg("leg"), "One leg's command as a dict.")
      .def(
          "reset", [](PyCompensator& c) { c.comp().Reset(); }, "Forget the warm starts.");
}

}  // namespace fgc::python
