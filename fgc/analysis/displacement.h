#pragma once
// Displacement analysis of a body track (the paper's Fig. 6e), the reference
// method of docs/analysis.md: on the longest run of valid frames,
//  - horizontal speed = |least-squares slope of x(t)|;
//  - vertical spread = 5-95 percentile range of the linearly detrended vertical
//    position (positive up) over the complete cycles of T from the run's start;
//  - vertical peak-to-peak over the same samples.

#include <string>
#include <vector>

#include "fgc/analysis/signal.h"
#include "fgc/analysis/track.h"
#include "fgc/util/status.h"

namespace fgc::analysis {

struct DisplacementOptions {
  double period_s = 8.04;             // gait period T, s (the logs' T, data README)
  double spread_low_percent = 5.0;    // vertical spread: low percentile, %
  double spread_high_percent = 95.0;  // vertical spread: high percentile, %
  util::Status Validate() const;
};

struct DisplacementSummary {
  std::string source;
  long run_start_frame = 0;  // first frame of the longest valid run
  int valid_frames = 0;      // its length
  int cycles = 0;            // complete cycles of T inside the run
  double speed_m_s = 0;      // |LS slope of x| over the run
  double direction = 1;      // sign of that slope (+1: walking towards +x)
  double vertical_spread_m = 0;
  double vertical_p2p_m = 0;
  Line vertical_line;  // LS line of y_up over the analysed samples (time from run start)
  std::vector<std::string> warnings;
  // The run (sample i is frame run_start_frame + i), time from its start, and the position.
  // Three doubles per frame; forward travel and the detrended vertical are computed from them.
  std::vector<double> time_s, x_m, y_up_m;
  long Frame(std::size_t i) const { return run_start_frame + static_cast<long>(i); }
  // Forward travel (x - x0) * direction.
  double Forward(std::size_t i) const { return (x_m[i] - x_m[0]) * direction; }
  // Vertical minus the cycles' line (over the whole run).
  double VerticalDetrended(std::size_t i) const { return y_up_m[i] - vertical_line.At(time_s[i]); }
  int CycleOf(std::size_t i, double period_s) const;  // -1 outside the complete cycles
  std::string BriefReport() const;
};

// Takes the track by value: move a big one in (std::move), and its arrays become the
// summary's (the run cut out in place), so a 10 M-frame track is not held twice.
util::Expected<DisplacementSummary> AnalyseDisplacement(Track track,
                                                        const DisplacementOptions& options);

// Mean +- std bands per cycle phase, pooled over all complete cycles of the given
// summaries: forward travel since the cycle start and detrended vertical position,
// sampled every step_s over [0, period_s).
struct DisplacementBands {
  std::vector<double> phase_s, forward_mean_m, forward_std_m, vertical_mean_m, vertical_std_m;
  int cycles = 0;
};
DisplacementBands ComputeBands(const std::vector<const DisplacementSummary*>& files,
                               double period_s, double step_s);

}  // namespace fgc::analysis
