#include "fgc/calib/report.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/json_text.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

nlohmann::json Num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
nlohmann::json Mm(const Eigen::Vector3d& v) { return {v.x() * 1e3, v.y() * 1e3, v.z() * 1e3}; }
nlohmann::json Deg(const Eigen::Vector3d& v) {
  const double d = util::kDegPerRad;
  return {v.x() * d, v.y() * d, v.z() * d};
}
std::string F(double v) { return std::isfinite(v) ? util::FormatDouble(v, 10) : "nan"; }

}  // namespace

nlohmann::json ParameterJson(const ParameterEstimate& p) {
  nlohmann::json q;
  q["name"] = p.name;
  q["value"] = p.value;
  q["unit"] = p.unit;
  q["std"] = Num(p.std);
  q["ci95_low"] = Num(p.ci95_low);
  q["ci95_high"] = Num(p.ci95_high);
  q["identifiable"] = p.identifiable;
  if (p.truth) {
    q["truth"] = *p.truth;
    q["error_pct"] = 100.0 * (p.value - *p.truth) / *p.truth;
    q["truth_in_ci95"] =
        !p.fixed && std::isfinite(p.ci95_low) && *p.truth >= p.ci95_low && *p.truth <= p.ci95_high;
  }
  q["fixed"] = p.fixed;
  q["initial"] = p.initial;
  q["start"] = p.start;
  q["start_from_data"] = p.start_from_data;
  q["std_log"] = Num(p.std_log);
  q["data_rel_std"] = Num(p.data_rel_std);
  q["has_prior"] = p.has_prior;
  if (p.unit == "N m^2") q["k_N_per_m"] = p.k_N_per_m;
  if (!p.note.empty()) q["note"] = p.note;
  return q;
}

nlohmann::json FitQualityJson(const FitQuality& fq, double max_chi2_per_dof) {
  nlohmann::json worst = nlohmann::json::array();
  for (const FitQuality::Component& w : fq.worst)
    worst.push_back(
        {{"case", w.name}, {"component", w.component}, {"whitened_residual", w.whitened}});
  return {{"chi2", fq.chi2},
          {"dof", fq.dof},
          {"chi2_per_dof", fq.chi2_per_dof},
          {"p_value", fq.p_value},
          {"ok", fq.ok},
          {"max_chi2_per_dof", max_chi2_per_dof},
          {"worst_cases", worst},
          {"chi2_per_dof_joints_free", Num(fq.chi2_per_dof_joints_free)},
          {"diagnosis", fq.diagnosis}};
}

std::string ParametersCsv(const std::vector<ParameterEstimate>& parameters) {
  std::ostringstream ps;
  ps << "name,value,unit,std,ci95_low,ci95_high,identifiable,fixed,truth,error_pct\n";
  for (const ParameterEstimate& p : parameters)
    ps << util::CsvField(p.name) << "," << F(p.value) << "," << util::CsvField(p.unit) << ","
       << F(p.std) << "," << F(p.ci95_low) << "," << F(p.ci95_high) << ","
       << (p.identifiable ? 1 : 0) << "," << (p.fixed ? 1 : 0) << ","
       << (p.truth ? F(*p.truth) : "nan") << ","
       << (p.truth ? F(100.0 * (p.value - *p.truth) / *p.truth) : "nan") << "\n";
  return ps.str();
}

nlohmann::json ReportJson(const IdentifyResult& r, const Experiment& ex,
                          const IdentifyOptions& opt) {
  nlohmann::json j;
  j["experiment"] = ex.source_path;
  j["robot_name"] = r.fitted.name;
  nlohmann::json params = nlohmann::json::array();
  for (const ParameterEstimate& p : r.parameters) params.push_back(ParameterJson(p));
  j["parameters"] = params;
  j["correlation"] = {{"names", r.free_names}, {"matrix", nlohmann::json::array()}};
  for (int a = 0; a < r.correlation.rows(); ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (int b = 0; b < r.correlation.cols(); ++b) row.push_back(Num(r.correlation(a, b)));
    j["correlation"]["matrix"].push_back(row);
  }
  nlohmann::json dirs = nlohmann::json::array();
  for (const SensitivityDirection& d : r.directions) {
    nlohmann::json c = nlohmann::json::object();
    for (const auto& [name, coef] : d.components) c[name] = coef;
    dirs.push_back({{"singular_value", d.singular_value},
                    {"log_std", Num(d.rel_std)},
                    {"identifiable", d.rel_std <= opt.identifiable_max_rel_std},
                    {"direction", c}});
  }
  j["jacobian_singular_values"] = dirs;
  j["warnings"] = r.warnings;
  nlohmann::json cases = nlohmann::json::array();
  double max_mm = 0.0;
  for (const CaseFit& c : r.cases) {
    const Eigen::Vector3d e = c.predicted_m - c.measured_m;
    max_mm = std::max(max_mm, e.norm() * 1e3);
    nlohmann::json cj = {{"name", c.name},
                         {"leg", c.leg},
                         {"force_N", {c.force_N.x(), c.force_N.y(), c.force_N.z()}},
                         {"measured_mm", Mm(c.measured_m)},
                         {"predicted_mm", Mm(c.predicted_m)},
                         {"residual_mm", Mm(e)},
                         {"residual_norm_mm", e.norm() * 1e3},
                         {"sigma_mm", Mm(c.sigma_m)},
                         {"whitened_norm", c.whitened_norm}};
    if (c.has_rotation) {
      cj["measured_rotation_deg"] = Deg(c.measured_rotation_rad);
      cj["predicted_rotation_deg"] = Deg(c.predicted_rotation_rad);
      cj["residual_rotation_deg"] = Deg(c.predicted_rotation_rad - c.measured_rotation_rad);
      cj["sigma_deg"] = Deg(c.sigma_rotation_rad);
    }
    cases.push_back(cj);
  }
  j["cases"] = cases;
  j["fit_quality"] = FitQualityJson(r.fit_quality, opt.max_chi2_per_dof);
  nlohmann::json sag = nlohmann::json::array();
  for (const SagCaseFit& c : r.sag_cases) {
    auto split = [](const Eigen::Matrix<double, 6, 1>& v, const char* t, const char* rot) {
      const double d = util::kDegPerRad;
      return nlohmann::json{{t, {v[0] * 1e3, v[1] * 1e3, v[2] * 1e3}},
                            {rot, {v[3] * d, v[4] * d, v[5] * d}}};
    };
    const Eigen::Matrix<double, 6, 1> e = c.predicted - c.measured;
    sag.push_back({{"name", c.name},
                   {"climbing_angle_deg", c.climbing_angle_rad * util::kDegPerRad},
                   {"payload_kg", c.payload_kg},
                   {"reference_payload_kg", c.reference_payload_kg},
                   {"measured", split(c.measured, "translation_mm", "rotation_deg")},
                   {"predicted", split(c.predicted, "translation_mm", "rotation_deg")},
                   {"residual", split(e, "translation_mm", "rotation_deg")},
                   {"sigma", split(c.sigma, "translation_mm", "rotation_deg")},
                   {"whitened_norm", c.whitened_norm}});
  }
  j["sag_cases"] = sag;
  const IdentifySummary& s = r.summary;
  j["residual_statistics"] = {{"rms_mm", s.rms_residual_mm},
                              {"max_case_norm_mm", max_mm},
                              {"chi2", s.chi2},
                              {"dof", s.dof},
                              {"chi2_per_dof", s.dof > 0 ? s.chi2 / s.dof : 0.0},
                              {"covariance_scale", s.covariance_scale}};
  j["static_bias_scale"] = {{"estimated", s.static_bias_estimated},
                            {"displacement", s.static_bias_scale_displacement},
                            {"rotation", s.static_bias_scale_rotation}};
  j["solver"] = {{"converged", s.converged},       {"iterations", s.iterations},
                 {"initial_cost", s.initial_cost}, {"final_cost", s.final_cost},
                 {"time_s", s.solve_time_s},       {"message", s.message}};
  j["options"] = {{"scope", ToString(opt.scope)},
                  {"joints", ToString(opt.joints)},
                  {"loss", ToString(opt.loss)},
                  {"loss_scale_mm", opt.loss_scale_mm},
                  {"prior_weight", opt.prior_weight >= 0 ? opt.prior_weight : ex.prior_weight},
                  {"priors", ex.priors.size()},
                  {"scale_covariance_by_chi2", opt.scale_covariance_by_chi2},
                  {"identifiable_max_rel_std", opt.identifiable_max_rel_std},
                  {"intervals",
                   "log-parameterised: ci95 = exp(log(value) -+ 1.96 std_log); positivity "
                   "is built in, no bounds are active"}};
  return j;
}

util::Status WriteReport(const IdentifyResult& r, const Experiment& ex, const IdentifyOptions& opt,
                         const std::string& dir, const util::Provenance& provenance) {
  FGC_RETURN_IF_ERROR(util::EnsureDirectory(dir));
  nlohmann::json report = ReportJson(r, ex, opt);
  if (!provenance.empty()) report["provenance"] = util::ProvenanceJson(provenance);
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/report.json", util::JsonText(report)));
  std::ostringstream cs;
  // Displacement rows (axis x, y, z; mm) and, for cases with a rotation, rotation rows
  // (axis rx, ry, rz) whose values are in degrees (unit column).
  cs << "case,leg,axis,measured_mm,predicted_mm,sigma_mm,force_x_N,force_y_N,force_z_N,unit\n";
  const char* axes[6] = {"x", "y", "z", "rx", "ry", "rz"};
  const double deg = util::kDegPerRad;
  for (const CaseFit& c : r.cases)
    for (int a = 0; a < (c.has_rotation ? 6 : 3); ++a) {
      const bool rot = a >= 3;
      const double meas = rot ? c.measured_rotation_rad[a - 3] * deg : c.measured_m[a] * 1e3;
      const double pred = rot ? c.predicted_rotation_rad[a - 3] * deg : c.predicted_m[a] * 1e3;
      const double sig = rot ? c.sigma_rotation_rad[a - 3] * deg : c.sigma_m[a] * 1e3;
      cs << util::CsvField(c.name) << "," << util::CsvField(c.leg) << "," << axes[a] << ","
         << F(meas) << "," << F(pred) << "," << F(sig) << "," << F(c.force_N.x()) << ","
         << F(c.force_N.y()) << "," << F(c.force_N.z()) << "," << (rot ? "deg" : "mm") << "\n";
    }
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/cases.csv", cs.str()));
  if (!r.sag_cases.empty()) {
    std::ostringstream ss;
    ss << "case,quantity,unit,measured,predicted,sigma,climbing_angle_deg,payload_kg,"
          "reference_payload_kg\n";
    const char* q[6] = {"dx", "dy", "dz", "droll", "dpitch", "dyaw"};
    for (const SagCaseFit& c : r.sag_cases)
      for (int a = 0; a < 6; ++a) {
        const double f = a < 3 ? 1e3 : util::kDegPerRad;
        ss << util::CsvField(c.name) << "," << q[a] << "," << (a < 3 ? "mm" : "deg") << ","
           << F(c.measured[a] * f) << "," << F(c.predicted[a] * f) << "," << F(c.sigma[a] * f)
           << "," << F(c.climbing_angle_rad * util::kDegPerRad) << "," << F(c.payload_kg) << ","
           << F(c.reference_payload_kg) << "\n";
      }
    FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/sag_cases.csv", ss.str()));
  }
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/parameters.csv", ParametersCsv(r.parameters)));
  std::ostringstream cc;
  cc << "name";
  for (const std::string& n : r.free_names) cc << "," << util::CsvField(n);
  cc << "\n";
  for (int a = 0; a < r.correlation.rows(); ++a) {
    cc << util::CsvField(r.free_names[a]);
    for (int b = 0; b < r.correlation.cols(); ++b) cc << "," << F(r.correlation(a, b));
    cc << "\n";
  }
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/correlation.csv", cc.str()));
  std::ostringstream sv;
  sv << "index,singular_value,log_std,main_parameter,main_component\n";
  for (std::size_t d = 0; d < r.directions.size(); ++d) {
    const SensitivityDirection& s = r.directions[d];
    sv << d << "," << F(s.singular_value) << "," << F(s.rel_std) << ","
       << util::CsvField(s.components.empty() ? "" : s.components[0].first) << ","
       << (s.components.empty() ? "nan" : F(s.components[0].second)) << "\n";
  }
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(dir + "/singular_values.csv", sv.str()));
  return util::Status::Ok();
}

util::Expected<std::map<std::string, double>> ReadParameterStdLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) return util::IoError(path + ": cannot open the prior report");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("parameters") ||
      !j["parameters"].is_array())
    return util::InvalidArgument(
        path + ": not a calibration report (expected JSON with a parameters list)");
  std::map<std::string, double> out;
  for (const nlohmann::json& p : j["parameters"])
    if (p.is_object() && p.contains("name") && p["name"].is_string() && p.contains("std_log") &&
        p["std_log"].is_number())
      out[p["name"].get<std::string>()] = p["std_log"].get<double>();
  return out;
}

}  // namespace fgc::calib
