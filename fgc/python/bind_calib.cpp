// The calib module: experiment files and the stiffness identification (`fgc calibrate`).
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "fgc/calib/experiment.h"
#include "fgc/calib/identify.h"
#include "fgc/calib/report.h"
#include "fgc/calib/stiffness_parameters.h"
#include "fgc/calib/video_measurement.h"
#include "fgc/python/common.h"
#include "fgc/util/csv.h"

namespace fgc::python {
namespace {

std::string DefaultRobotPath() {
  return py::module_::import("fgc._fgc").attr("data_dir")().cast<std::string>() +
         "/robots/ef1.yaml";
}

calib::Experiment ExperimentArg(const py::object& e) {
  if (py::isinstance<calib::Experiment>(e)) return e.cast<calib::Experiment>();
  return Value(calib::LoadExperiment(py::str(e)));
}

// A robot argument: a RobotModel, a path, or None (then `fallback_path`, unless empty).
std::optional<model::RobotModel> RobotArg(const py::object& r, const std::string& fallback_path) {
  if (py::isinstance<model::RobotModel>(r)) return r.cast<model::RobotModel>();
  const std::string path = r.is_none() ? fallback_path : std::string(py::str(r));
  if (path.empty()) return std::nullopt;
  return Value(model::LoadRobot(path));
}

py::tuple Calibrate(const py::object& experiment, const py::object& robot, const py::object& truth,
                    const calib::IdentifyOptions& options, const std::string& body_pose,
                    bool allow_unidentifiable) {
  CheckOptions(options);
  calib::VideoMeasurementOptions vm;
  if (body_pose == "per-frame")
    vm.body_pose = calib::VideoMeasurementOptions::BodyPose::kPerFrame;
  else if (body_pose != "per-case")
    throw py::value_error("body_pose: expected per-case or per-frame, got '" + body_pose + "'");
  CheckOptions(vm);
  calib::Experiment ex = ExperimentArg(experiment);
  const std::string robot_path = ex.robot_path.empty() ? DefaultRobotPath() : ex.robot_path;
  const model::RobotModel initial = *RobotArg(robot, robot_path);
  const std::optional<model::RobotModel> truth_robot = RobotArg(truth, ex.truth_robot_path);
  util::Expected<calib::IdentifyResult> res = [&]() -> util::Expected<calib::IdentifyResult> {
    py::gil_scoped_release free;
    FGC_RETURN_IF_ERROR(calib::ResolveExperiment(initial, &ex));
    if (calib::NeedsVideoMeasurement(ex)) FGC_RETURN_IF_ERROR(calib::MeasureFromTracks(vm, &ex));
    return calib::Identify(initial, ex, options, truth_robot ? &*truth_robot : nullptr);
  }();
  calib::IdentifyResult r = Value(std::move(res));
  if (!allow_unidentifiable) Check(calib::CheckIdentifiable(ex.source_path, ex, options, r));
  py::object report = JsonToPy(calib::ReportJson(r, ex, options));
  return py::make_tuple(std::make_shared<model::RobotModel>(std::move(r.fitted)), report);
}

template <typename Enum>
void EnumProperty(py::class_<calib::IdentifyOptions>& c, const char* name,
                  Enum calib::IdentifyOptions::*field, const char* expected, const char* doc) {
  c.def_property(
      name,
      [field](const calib::IdentifyOptions& o) { return std::string(calib::ToString(o.*field)); },
      [field, name, expected](calib::IdentifyOptions& o, const std::string& s) {
        if (!calib::FromString(s, &(o.*field)))
          throw py::value_error(std::string(name) + ": expected " + expected + ", got '" + s + "'");
      },
      doc);
}

}  // namespace

void BindCalib(py::module_& m) {
  py::class_<calib::Experiment>(m, "Experiment",
                                "A load-test experiment file (docs/calibration.md).")
      .def_readonly("name", &calib::Experiment::name)
      .def_readonly("source_path", &calib::Experiment::source_path)
      .def_readonly("type", &calib::Experiment::type)
      .def_readonly("robot_path", &calib::Experiment::robot_path)
      .def_readonly("truth_robot_path", &calib::Experiment::truth_robot_path)
      .def_readonly("camera_path", &calib::Experiment::camera_path)
      .def_readonly("gravity_mps2", &calib::Experiment::gravity_mps2)
      .def_readonly("default_sigma_mm", &calib::Experiment::default_sigma_mm)
      .def_readonly("default_sigma_deg", &calib::Experiment::default_sigma_deg)
      .def_property_readonly("case_names",
                             [](const calib::Experiment& e) {
                               std::vector<std::string> n;
                               for (const auto& c : e.cases) n.push_back(c.name);
                               for (const auto& c : e.sag_cases) n.push_back(c.name);
                               return n;
                             })
      .def("to_yaml", [](const calib::Experiment& e) { return calib::ExperimentToYaml(e); })
      .def("__repr__", [](const calib::Experiment& e) {
        return "<fgc.Experiment '" + e.name + "', " + std::to_string(e.cases.size()) + " bench + " +
               std::to_string(e.sag_cases.size()) + " sag cases>";
      });
  m.def(
      "load_experiment", [](const std::string& path) { return Value(calib::LoadExperiment(path)); },
      py::arg("path"), "Loads an experiment YAML file (paths in it resolved against its folder).");
  m.def(
      "parse_experiment_yaml",
      [](const std::string& text, const std::string& source, const std::string& base_dir) {
        return Value(calib::ParseExperimentYaml(text, source, base_dir));
      },
      py::arg("text"), py::arg("source") = "<string>", py::arg("base_dir") = ".");
  m.def(
      "save_experiment",
      [](const calib::Experiment& e, const std::string& path) {
        Check(calib::SaveExperiment(e, path));
      },
      py::arg("experiment"), py::arg("path"));

  auto o = OptionsClass<calib::IdentifyOptions>(m, "IdentifyOptions",
                                                "Stiffness identification settings (`fgc "
                                                "calibrate` flags).");
  o.def_property(
      "scope",
      [](const calib::IdentifyOptions& x) { return std::string(calib::ToString(x.scope)); },
      [](calib::IdentifyOptions& x, const std::string& s) {
        if (!calib::FromString(s, &x.scope))
          throw py::value_error("scope: expected shared or per-leg, got '" + s + "'");
      },
      "'shared' (one set for identical legs, default) or 'per-leg'");
  EnumProperty(o, "joints", &calib::IdentifyOptions::joints, "auto, fix or fit",
               "'auto' (default), 'fix' or 'fit'");
  EnumProperty(o, "loss", &calib::IdentifyOptions::loss, "huber, cauchy or none",
               "robust loss: 'huber' (default), 'cauchy' or 'none'");
  o.def_readwrite("joint_prior_rel_sigma", &calib::IdentifyOptions::joint_prior_rel_sigma,
                  "joints='fit': 1-sigma of log(k_q) (default 1.0; 0 = no prior)")
      .def_readwrite("loss_scale_mm", &calib::IdentifyOptions::loss_scale_mm,
                     "robust-loss scale (mm, default 0.5)")
      .def_readwrite("prior_weight", &calib::IdentifyOptions::prior_weight,
                     "section/material prior weight (< 0 = the file's, default -1)")
      .def_readwrite("scale_covariance_by_chi2", &calib::IdentifyOptions::scale_covariance_by_chi2)
      .def_readwrite("identifiable_max_rel_std", &calib::IdentifyOptions::identifiable_max_rel_std,
                     "identifiable below this relative std (default 0.05)")
      .def_readwrite("linear_start", &calib::IdentifyOptions::linear_start)
      .def_readwrite("linear_start_max_rel_std", &calib::IdentifyOptions::linear_start_max_rel_std)
      .def_readwrite("max_chi2_per_dof", &calib::IdentifyOptions::max_chi2_per_dof,
                     "fit_quality.ok threshold (default 4)")
      .def_readwrite("diagnose", &calib::IdentifyOptions::diagnose)
      .def_readwrite("estimate_static_bias", &calib::IdentifyOptions::estimate_static_bias)
      .def_readwrite("max_static_bias_scale", &calib::IdentifyOptions::max_static_bias_scale)
      .def_readwrite("static_bias_iterations", &calib::IdentifyOptions::static_bias_iterations)
      .def_readwrite("max_iterations", &calib::IdentifyOptions::max_iterations,
                     "Levenberg-Marquardt iterations (default 100)")
      .def_readwrite("function_tolerance", &calib::IdentifyOptions::function_tolerance)
      .def_readwrite("parameter_tolerance", &calib::IdentifyOptions::parameter_tolerance);

  m.def("calibrate", &Calibrate, py::arg("experiment"), py::arg("robot") = py::none(),
        py::arg("truth") = py::none(), py::arg("options") = calib::IdentifyOptions{},
        py::arg("body_pose") = "per-case", py::arg("allow_unidentifiable") = false,
        "`fgc calibrate`: fits link EI (and joint stiffness) to the experiment (a path or an "
        "Experiment). robot / truth: RobotModel, path or None (the experiment's robot: / "
        "truth_robot:, the robot defaulting to data/robots/ef1.yaml). Returns (fitted "
        "RobotModel, report dict = `fgc calibrate --json`). fgc.Error with the CLI's message "
        "when the fit fails or is not identifiable (unless allow_unidentifiable).");
}

}  // namespace fgc::python
