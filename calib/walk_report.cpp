#include "fgc/calib/walk_report.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "fgc/calib/report.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/json_text.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

const char* kAxes[3] = {"roll", "pitch", "yaw"};

nlohmann::json Num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
std::string F(double v) { return std::isfinite(v) ? util::FormatDouble(v, 10) : "nan"; }
nlohmann::json AxesDeg(const Eigen::Vector3d& v, int axes = 3) {
  nlohmann::json j = nlohmann::json::object();
  for (int a = 0; a < axes; ++a) j[kAxes[a]] = Num(v[a] * util::kDegPerRad);
  return j;
}

}  // namespace

nlohmann::json WalkLogJson(const WalkLogFit& l) {
  return {{"condition", l.fgc ? "fgc" : "no_fgc"},
          {"period_s", l.period_s},
          {"bins", l.bins.size()},
          {"phase_rms_deg", AxesDeg(l.phase_rms_rad)},
          {"p2p_error_deg", AxesDeg(l.predicted_p2p_rad - l.measured_p2p_rad)},
          {"measured_p2p_deg", AxesDeg(l.measured_p2p_rad)},
          {"predicted_p2p_deg", AxesDeg(l.predicted_p2p_rad)},
          {"correlation",
           {{"roll", Num(l.correlation[0])},
            {"pitch", Num(l.correlation[1])},
            {"yaw", Num(l.correlation[2])}}},
          {"scatter_rms_deg", AxesDeg(l.scatter_rms_rad)},
          {"phase_shift_s", l.phase_shift_s},
          {"roll_offset_deg", l.roll_offset_rad * util::kDegPerRad},
          {"pitch_offset_deg", l.pitch_offset_rad * util::kDegPerRad},
          {"yaw_offset_deg", l.yaw_offset_rad * util::kDegPerRad},
          {"yaw_drift_deg_per_min", l.yaw_drift_rad_s * util::kDegPerRad * 60.0}};
}

nlohmann::json WalkReportJson(const WalkFitResult& r, const WalkFitOptions& opt,
                              const WalkReportInputs& in) {
  nlohmann::json j;
  j["robot_name"] = r.fitted.name;
  j["inputs"] = {{"robot", in.robot_path},
                 {"table_robot", in.table_robot_path.empty() ? in.robot_path : in.table_robot_path},
                 {"prior_robot", in.prior_robot_path},
                 {"prior_report", in.prior_report_path},
                 {"imu", in.imu_paths},
                 {"gait", in.gait},
                 {"period_s", in.period_s},
                 {"period_detected", in.period_detected}};
  nlohmann::json params = nlohmann::json::array();
  for (const ParameterEstimate& p : r.parameters) params.push_back(ParameterJson(p));
  j["parameters"] = params;
  nlohmann::json combos = nlohmann::json::array();
  for (const StiffnessCombination& c : r.combinations) {
    nlohmann::json d = nlohmann::json::object();
    for (const auto& [name, coef] : c.components) d[name] = coef;
    nlohmann::json cj = {{"singular_value", c.singular_value},
                         {"log_std", Num(c.log_std)},
                         {"identifiable", c.identifiable},
                         {"fitted", c.fitted},
                         {"shift_log", c.shift_log},
                         {"shift_log_std", Num(c.shift_log_std)},
                         {"factor", std::exp(c.shift_log)},
                         {"factor_ci95",
                          {Num(std::exp(c.shift_log - 1.96 * c.shift_log_std)),
                           Num(std::exp(c.shift_log + 1.96 * c.shift_log_std))}},
                         {"direction", d}};
    if (c.has_truth) {
      cj["truth_shift_log"] = c.truth_shift_log;
      cj["truth_in_ci95"] = std::isfinite(c.shift_log_std) &&
                            std::abs(c.truth_shift_log - c.shift_log) <= 1.96 * c.shift_log_std;
    }
    combos.push_back(cj);
  }
  j["stiffness_combinations"] = combos;
  j["fit_quality"] = FitQualityJson(r.fit_quality, opt.max_chi2_per_dof);
  j["phase_rms_deg"] = AxesDeg(r.phase_rms_rad, 2);
  nlohmann::json logs = nlohmann::json::object();
  for (const WalkLogFit& l : r.logs) logs[l.name] = WalkLogJson(l);
  j["logs"] = logs;
  j["warnings"] = r.warnings;
  const WalkFitSummary& s = r.summary;
  j["solver"] = {{"converged", s.converged},
                 {"iterations", s.iterations},
                 {"initial_cost", s.initial_cost},
                 {"final_cost", s.final_cost},
                 {"chi2", s.chi2},
                 {"dof", s.dof},
                 {"covariance_scale", s.covariance_scale},
                 {"fitted_stiffness_directions", s.fitted_stiffness_directions},
                 {"prior", s.prior},
                 {"model_evaluations", s.model_evaluations},
                 {"time_s", s.solve_time_s},
                 {"message", s.message}};
  j["options"] = {{"loss", ToString(opt.loss)},
                  {"loss_scale_deg", opt.loss_scale_deg},
                  {"fit_stiffness", opt.fit_stiffness},
                  {"fit_yaw", opt.fit_yaw},
                  {"fit_mount_yaw", opt.fit_mount_yaw},
                  {"mount_yaw_deg", opt.mount_yaw_rad * util::kDegPerRad},
                  {"fit_phase_shift", opt.fit_phase_shift},
                  {"identifiable_max_rel_std", opt.identifiable_max_rel_std},
                  {"prior_rel_sigma", opt.prior_rel_sigma},
                  {"scale_covariance_by_chi2", opt.scale_covariance_by_chi2},
                  {"fd_log_step", opt.fd_log_step},
                  {"max_knot_spacing_s", opt.model.max_knot_spacing_s},
                  {"fgc_table_s", opt.model.table.compensator.forces.S(0, 0)},
                  {"fgc_table_samples_per_phase", opt.model.table.samples_per_phase},
                  {"model",
                   "quasi-static whole-robot sag per gait phase (model::SolveSag); no dynamics, "
                   "no slip, instant load transfer (docs/calibration.md, From walking logs)"}};
  return j;
}

std::string PhaseFitCsv(const WalkFitResult& r) {
  std::ostringstream os;
  os << "file,condition,bin,phase_centre_s,axis,measured_deg,predicted_deg,model_deg,sigma_deg\n";
  for (const WalkLogFit& l : r.logs)
    for (std::size_t b = 0; b < l.bins.size(); ++b) {
      const WalkBinFit& f = l.bins[b];
      for (int a = 0; a < 3; ++a)
        os << util::CsvField(l.name) << "," << (l.fgc ? "fgc" : "no_fgc") << "," << b << ","
           << F(f.phase_centre_s) << "," << kAxes[a] << ","
           << F(f.measured_rad[a] * util::kDegPerRad) << ","
           << F(f.predicted_rad[a] * util::kDegPerRad) << ","
           << F(f.model_rad[a] * util::kDegPerRad) << "," << F(f.sigma_rad[a] * util::kDegPerRad)
           << "\n";
    }
  return os.str();
}

std::string CombinationsCsv(const WalkFitResult& r) {
  std::ostringstream os;
  os << "index,singular_value,log_std,identifiable,fitted,shift_log,shift_log_std,factor,"
        "main_parameter,main_component\n";
  for (std::size_t d = 0; d < r.combinations.size(); ++d) {
    const StiffnessCombination& c = r.combinations[d];
    os << d << "," << F(c.singular_value) << "," << F(c.log_std) << "," << (c.identifiable ? 1 : 0)
       << "," << (c.fitted ? 1 : 0) << "," << F(c.shift_log) << "," << F(c.shift_log_std) << ","
       << F(std::exp(c.shift_log)) << ","
       << util::CsvField(c.components.empty() ? "" : c.components[0].first) << ","
       << (c.components.empty() ? "nan" : F(c.components[0].second)) << "\n";
  }
  return os.str();
}

util::Status WriteWalkReport(const WalkFitResult& r, const WalkFitOptions& opt,
                             const WalkReportInputs& in, const std::vector<WalkLog>& logs,
                             const std::string& dir, const util::Provenance& provenance) {
  FGC_RETURN_IF_ERROR(util::EnsureDirectory(dir));
  nlohmann::json report = WalkReportJson(r, opt, in);
  if (!provenance.empty()) report["provenance"] = util::ProvenanceJson(provenance);
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/report.json", util::JsonText(report)));
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/parameters.csv", ParametersCsv(r.parameters)));
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/phase_fit.csv", PhaseFitCsv(r)));
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/combinations.csv", CombinationsCsv(r)));
  std::vector<std::string> names;
  std::vector<const analysis::PhaseAttitude*> folds;
  for (const WalkLog& l : logs) {
    names.push_back(l.name);
    folds.push_back(&l.phases);
  }
  FGC_RETURN_IF_ERROR(
      util::WriteFileAtomic(dir + "/phase_attitude.csv", analysis::PhaseAttitudeCsv(names, folds)));
  return util::Status::Ok();
}

util::Expected<double> ReadWalkReportMountYawDeg(const std::string& path) {
  std::ifstream in(path);
  if (!in) return util::IoError(path + ": cannot open the calibrate-walk report");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("parameters") ||
      !j["parameters"].is_array())
    return util::InvalidArgument(
        path + ": not a calibrate-walk report (expected JSON with a parameters list)");
  for (const nlohmann::json& p : j["parameters"])
    if (p.is_object() && p.value("name", "") == "imu_mount_yaw" && p.contains("value") &&
        p["value"].is_number())
      return p["value"].get<double>();
  return util::NotFound(path + ": no imu_mount_yaw parameter (a calibrate-walk report.json?)");
}

}  // namespace fgc::calib
