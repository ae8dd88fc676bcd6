#pragma once
// Phase-resolved attitude of a walking log: the analysed cycles of
// AnalyseAttitude (onset, period, rest-zeroed roll/pitch, detrended yaw) folded
// onto the gait phase [0, T) and averaged in equal bins. Method
// (docs/analysis.md, "Phase-resolved attitude"):
//  1. every grid sample inside an analysed cycle c gets the phase
//     phi = t - (onset + c T) in [0, T) and the bin floor(phi / (T / bins));
//  2. per bin and axis: mean over all its samples (`mean_rad`), their standard
//     deviation about it (`spread_rad`: the per-phase spread over cycles and
//     within the bin), and the cycle-to-cycle standard error of the mean
//     (`sem_rad` = std of the per-cycle bin means / sqrt(cycles), >= 2 cycles);
//  3. the sigma a fit should give the bin mean (`sigma_rad`): the per-bin
//     variance shrunk towards the variance pooled over all bins,
//       sigma^2 = ((n_c - 1) sem^2 + nu0 pooled^2) / (n_c - 1 + nu0) + floor^2,
//     nu0 = prior_dof (a per-bin variance from 3 cycles has 2 degrees of
//     freedom and is often 10x off; the pooled value keeps a lucky bin from
//     dominating a fit); one cycle only: spread^2 / samples + floor^2 (warned);
//  4. `mean_time_s`: mean of t - (centre of the analysed cycles) over the bin's
//     samples; a linear yaw drift d shows in the yaw bin means as d * mean_time_s;
//  5. `window_start_s`, `window_end_s`: the phase interval the bin's samples
//     stand for, [first sample - dt/2, last sample + dt/2], averaged over the
//     cycles (differs from [start_s, end_s) by up to half a sample at each end).
//     A model prediction of the bin mean averages the model over this window.
// Rest zeroing follows AttitudeOptions::zero_rest (default on, as the analysis).

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fgc/analysis/attitude.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc::analysis {

struct PhaseFoldOptions {
  int bins = 64;  // bins over the cycle (>= 4); T / bins wide
  double sigma_floor_rad =
      0.02 * util::kRadPerDeg;  // added in quadrature to every bin sigma (IMU: 0.01 deg resolution)
  double prior_dof = 2.0;       // nu0 of step 3 (>= 0; 0 = per-bin sigma only)
  util::Status Validate() const;  // names the field and the allowed range
};

struct PhaseBin {
  double start_s = 0, end_s = 0;  // phase interval, s from the cycle start
  double centre_s() const { return 0.5 * (start_s + end_s); }
  int samples = 0;  // grid samples (all cycles)
  int cycles = 0;   // cycles contributing samples
  std::array<double, 3> mean_rad{}, spread_rad{}, sem_rad{}, sigma_rad{};  // roll, pitch, yaw
  double mean_time_s = 0;                       // yaw-drift regressor (step 4)
  double window_start_s = 0, window_end_s = 0;  // step 5
};

struct PhaseAttitude {
  std::string source;
  double period_s = 0, onset_s = 0;
  int cycles = 0;
  double cycles_centre_s = 0;              // centre of the analysed cycles (log time)
  double yaw_drift_rad_s = 0;              // the analysis' yaw line slope (removed from the yaw)
  std::array<double, 3> pooled_sem_rad{};  // sqrt(mean over bins of sem^2)
  std::vector<PhaseBin> bins;
  std::vector<std::string> warnings;
  double bin_width_s() const { return bins.empty() ? 0.0 : period_s / bins.size(); }
  std::string BriefReport() const;
};

// Folds the analysed cycles of `summary`. Errors: options out of range; a bin
// without samples (more bins than samples per cycle).
util::Expected<PhaseAttitude> FoldAttitude(const AttitudeSummary& summary,
                                           const PhaseFoldOptions& options = {});

// CSV, one row per file and bin: file,bin,phase_start_s,phase_end_s,phase_centre_s,samples,
// cycles, then per axis (roll, pitch, yaw) <axis>_mean_deg,<axis>_spread_deg,<axis>_sem_deg,
// <axis>_sigma_deg, then mean_time_s. `names` (file names) parallel to `folds`.
std::string PhaseAttitudeCsv(const std::vector<std::string>& names,
                             const std::vector<const PhaseAttitude*>& folds);
// JSON of one fold: period_s, onset_s, cycles, bin_width_s, yaw_drift_deg_per_min,
// pooled_sem_deg {roll, pitch, yaw}, warnings, bins [{phase_centre_s, samples, cycles,
// mean_deg [3], spread_deg [3], sem_deg [3], sigma_deg [3]}].
nlohmann::json PhaseAttitudeJson(const PhaseAttitude& fold);

}  // namespace fgc::analysis
