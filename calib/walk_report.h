#pragma once
// Report of a walking-log fit (`fgc calibrate-walk --report DIR`) and of a
// validation (`fgc validate`). report.json contract keys: `parameters` (the
// bench report's entries, calib/report.h ParameterJson), `fit_quality`
// (FitQualityJson), `phase_rms_deg: {roll, pitch}`; plus
// `stiffness_combinations`, `logs`, `warnings`, `solver`, `options`, `inputs`.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fgc/calib/walk_fit.h"
#include "fgc/util/provenance.h"
#include "fgc/util/status.h"

namespace fgc::calib {

// Provenance written into the report (paths as given).
struct WalkReportInputs {
  std::string robot_path, table_robot_path, prior_robot_path, prior_report_path;
  std::vector<std::string> imu_paths;
  std::string gait;
  double period_s = 0.0;
  bool period_detected = false;
};

nlohmann::json WalkReportJson(const WalkFitResult& result, const WalkFitOptions& options,
                              const WalkReportInputs& inputs);

// Per log: phase_rms_deg, p2p_error_deg (predicted - measured p2p of the bin means),
// measured_p2p_deg, predicted_p2p_deg, correlation, scatter_rms_deg, phase_shift_s,
// roll_offset_deg, pitch_offset_deg, condition ("fgc"/"no_fgc"), period_s, bins.
nlohmann::json WalkLogJson(const WalkLogFit& log);

// phase_fit.csv: file,condition,bin,phase_centre_s,axis,measured_deg,predicted_deg,model_deg,
// sigma_deg (one row per log, bin and axis roll/pitch/yaw; model = the model's bin mean before
// the offsets and the mounting yaw).
std::string PhaseFitCsv(const WalkFitResult& result);

// combinations.csv: index,singular_value,log_std,identifiable,fitted,shift_log,shift_log_std,
// factor,main_parameter,main_component.
std::string CombinationsCsv(const WalkFitResult& result);

// Writes DIR/report.json, parameters.csv, phase_fit.csv, combinations.csv and
// phase_attitude.csv (the folded logs), atomically; creates DIR.
util::Status WriteWalkReport(const WalkFitResult& result, const WalkFitOptions& options,
                             const WalkReportInputs& inputs, const std::vector<WalkLog>& logs,
                             const std::string& dir, const util::Provenance& provenance = {});

// The IMU mounting yaw, deg, of a calibrate-walk report.json (its imu_mount_yaw parameter):
// `fgc validate --walk-report`.
util::Expected<double> ReadWalkReportMountYawDeg(const std::string& path);

}  // namespace fgc::calib
