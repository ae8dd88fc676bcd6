#pragma once
// Attitude analysis of an IMU log (the paper's Fig. 6c/6d), the reference method
// of docs/analysis.md:
//  1. resample onto a uniform grid (linear, 100 Hz);
//  2. gait onset = first sample with |gyro| > 10 deg/s; gait end = the last such
//     sample, or the first sample from onset on with |roll| or |pitch| (as logged)
//     > 12 deg (detachment / hand intervention), whichever comes first;
//  3. period T given, or the peak in [6, 10] s of the autocorrelation of the
//     linearly detrended angles in the gait segment (mean of the three axes' ACFs);
//  4. cycles [onset + kT, onset + (k+1)T) lying completely inside the segment;
//  5. roll/pitch minus the rest attitude (mean before onset, excluding the last
//     0.5 s); yaw minus its least-squares line over the analysed cycles;
//  6. per cycle max and min of each angle; means over cycles.

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/signal.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc::analysis {

struct AttitudeOptions {
  double sample_rate_hz = 100.0;  // resampling rate, Hz
  double gyro_threshold_rad_s =
      10.0 * util::kRadPerDeg;  // onset/end: |gyro| above this (default 10 deg/s)
  double attitude_limit_rad =
      12.0 * util::kRadPerDeg;  // end: |roll| or |pitch| above this (default 12 deg)
  double period_s = 0.0;        // gait period; 0 = detect by autocorrelation
  double period_min_s = 6.0;    // autocorrelation search window, s
  double period_max_s = 10.0;
  double rest_exclude_s = 0.5;  // rest mean excludes this much time just before onset, s
  // Step 5 for roll/pitch: subtract the rest attitude (default). false: keep them as logged
  // (rest_rad is still reported), e.g. to see an IMU mounting offset of a log that was not
  // zeroed (the walking fit's synthetic check, calib/walk_fit.h).
  bool zero_rest = true;
  util::Status Validate() const;
};

enum class EndReason {
  kGyroQuiet,      // last sample with |gyro| above the threshold
  kAttitudeLimit,  // first sample with |roll| or |pitch| above the limit
};
const char* ToString(EndReason reason);

enum Axis { kRoll = 0, kPitch = 1, kYaw = 2 };
const char* AxisName(int axis);  // "roll", "pitch", "yaw"

struct CycleExtremes {
  double start_s = 0, end_s = 0;
  std::array<double, 3> max_rad{}, min_rad{};
};

struct AxisStats {
  double mean_max_rad = 0, mean_min_rad = 0;
  double mean_p2p_rad() const { return mean_max_rad - mean_min_rad; }
};

struct AttitudeSummary {
  std::string source;
  double onset_s = 0, end_s = 0;  // in the log's time base
  EndReason end_reason = EndReason::kGyroQuiet;
  double period_s = 0;
  bool period_detected = false;
  double acf_peak = 0;  // mean normalised ACF at the detected period (1 = perfectly periodic)
  int cycles = 0;
  std::array<double, 3> rest_rad{};  // mean before onset: roll, pitch, yaw (yaw not used)
  Line yaw_line;                     // yaw LS line over the analysed cycles (time in s)
  std::vector<CycleExtremes> cycle;
  std::array<AxisStats, 3> axes{};
  std::vector<std::string> warnings;
  // Resampled series: the grid, roll/pitch rest-zeroed, yaw detrended, |gyro|.
  UniformGrid grid;
  std::array<std::vector<double>, 3> zeroed_rad;
  std::vector<double> gyro_norm_rad_s;
  // Cycle index of a grid sample, or -1 outside the analysed cycles.
  int CycleOf(std::size_t i) const;
  std::string BriefReport() const;
};

util::Expected<AttitudeSummary> AnalyseAttitude(const ImuLog& log, const AttitudeOptions& options);

// Step 1 as the samples arrive: linear resampling onto the grid from the first sample's time
// with step dt_s, straight into a summary's series (zeroed_rad holding the angles as resampled,
// gyro_norm_rad_s), so that a log need not be held whole to be analysed. The values are
// ResampleLinear's over the whole log, and the grid is MakeGrid's.
class AttitudeResampler {
 public:
  AttitudeResampler(double dt_s, AttitudeSummary* out);
  // `samples_left`: about how many samples are still to come (0 = unknown), so the series is
  // reserved once rather than doubled.
  void Add(const ImuSample& sample, std::size_t samples_left = 0);
  void Finish();  // the grid's length set, points past the last sample hold its values

 private:
  void Emit(double t_s);
  void Push(const std::array<double, 3>& angle_rad, const std::array<double, 3>& gyro_rad_s);
  void Reserve(std::size_t samples_left);

  AttitudeSummary* out_;
  std::size_t samples_ = 0;
  ImuSample first_, prev_, next_;  // the first, the previous and the newest sample
};

// Steps 2-6 on a summary whose series AttitudeResampler filled (angles as resampled).
util::Expected<AttitudeSummary> AnalyseResampled(AttitudeSummary resampled,
                                                 const AttitudeOptions& options);

// What attitude.json reports of a log read as a stream.
struct ImuLogInfo {
  ImuLayout layout = ImuLayout::kWitMotionChinese;
  ImuAttitude attitude = ImuAttitude::kEulerDeg;
  QuatOrder quat_order = QuatOrder::kFromHeader;  // the column order read (quaternions only)
  bool gyro_from_angles = false;
  std::size_t samples = 0;
  int dropped_samples = 0, midnight_wraps = 0;
};
// attitude.json's files.*.log: layout, attitude, gyro_from_angles, samples, dropped_samples,
// midnight_wraps and, for quaternion logs, quat_order (the CLI and the Python binding).
nlohmann::json ImuLogInfoJson(const ImuLogInfo& info);
// ReadImuLog + AnalyseAttitude without holding the log: the file is read as a stream into the
// resampled series, so memory is the summary's series (4 doubles per grid sample) and no more
// per row. The same results and the same errors as the two calls; `read` as ReadImuLog's.
util::Expected<AttitudeSummary> AnalyseAttitudeFile(const std::string& path,
                                                    const AttitudeOptions& options,
                                                    ImuLogInfo* info = nullptr,
                                                    const ImuReadOptions& read = {});

// Pooled statistics: means over all cycles of all the given summaries.
std::array<AxisStats, 3> PoolCycles(const std::vector<const AttitudeSummary*>& files);

// Period detection alone (step 3) on resampled angles of a gait segment.
// Returns the lag (s) of the largest interior maximum of the mean ACF in
// [min_s, max_s], or an error when there is none (segment too short, edge maximum).
util::Expected<double> DetectPeriod(const std::array<std::vector<double>, 3>& segment_rad,
                                    double dt_s, double min_s, double max_s,
                                    double* acf_peak = nullptr);

}  // namespace fgc::analysis
