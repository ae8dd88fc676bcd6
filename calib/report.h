#pragma once
// Calibration report: report.json (contract keys: parameters[] with name,
// value, unit, std, ci95_low, ci95_high, identifiable, truth), plus CSV tables
// the figure script scripts/plots/calib_fit.py reads.

#include <nlohmann/json.hpp>
#include <string>

#include "calib/experiment.h"
#include "calib/identify.h"

namespace fgc::calib {

nlohmann::json ReportJson(const IdentifyResult& result, const Experiment& experiment,
                          const IdentifyOptions& options);

// Writes DIR/report.json, DIR/cases.csv (measured vs predicted, mm),
// DIR/parameters.csv, DIR/correlation.csv, DIR/singular_values.csv (atomic
// files; creates DIR). The figure is made by the caller from cases.csv.
util::Status WriteReport(const IdentifyResult& result, const Experiment& experiment,
                         const IdentifyOptions& options, const std::string& dir);

}  // namespace fgc::calib
