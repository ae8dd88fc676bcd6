#pragma once
// Calibration report: report.json (contract keys: parameters[] with name,
// value, unit, std, ci95_low, ci95_high, identifiable, truth), plus CSV tables
// the figure script scripts/plots/calib_fit.py reads.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fgc/calib/experiment.h"
#include "fgc/calib/identify.h"
#include "fgc/util/provenance.h"
#include "fgc/util/status.h"

namespace fgc::calib {

// One `parameters` entry (name, value, unit, std, ci95_low, ci95_high, identifiable,
// truth/error_pct/truth_in_ci95 when known, fixed, initial, start, start_from_data,
// std_log, data_rel_std, has_prior, k_N_per_m for links): shared by every fit's report.
nlohmann::json ParameterJson(const ParameterEstimate& p);
// `fit_quality`: chi2, dof, chi2_per_dof, p_value, ok, max_chi2_per_dof, worst_cases
// [{case, component, whitened_residual}], chi2_per_dof_joints_free, diagnosis.
nlohmann::json FitQualityJson(const FitQuality& q, double max_chi2_per_dof);
// parameters.csv: name,value,unit,std,ci95_low,ci95_high,identifiable,fixed,truth,error_pct.
std::string ParametersCsv(const std::vector<ParameterEstimate>& parameters);

nlohmann::json ReportJson(const IdentifyResult& result, const Experiment& experiment,
                          const IdentifyOptions& options);

// Writes DIR/report.json, DIR/cases.csv (measured vs predicted, mm),
// DIR/parameters.csv, DIR/correlation.csv, DIR/singular_values.csv (atomic
// files; creates DIR). The figure is made by the caller from cases.csv. A non-empty `provenance`
// becomes report.json's "provenance" object.
util::Status WriteReport(const IdentifyResult& result, const Experiment& experiment,
                         const IdentifyOptions& options, const std::string& dir,
                         const util::Provenance& provenance = {});

// Per-parameter std_log (parameters[].std_log, keyed by name) of a report.json as WriteReport
// writes it; entries without a name or a numeric std_log are left out. For priors from a bench
// fit (`fgc calibrate-walk --prior-report`).
util::Expected<std::map<std::string, double>> ReadParameterStdLog(const std::string& path);

}  // namespace fgc::calib
