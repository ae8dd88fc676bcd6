#include "fgc/analysis/displacement.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fgc::analysis {

util::Status DisplacementOptions::Validate() const {
  if (!(period_s > 0)) return util::InvalidArgument("period must be positive");
  if (!(spread_low_percent >= 0 && spread_high_percent <= 100 &&
        spread_low_percent < spread_high_percent))
    return util::InvalidArgument("spread percentiles must satisfy 0 <= low < high <= 100");
  return util::Status::Ok();
}

int DisplacementSummary::CycleOf(std::size_t i, double period_s) const {
  const int c = static_cast<int>(std::floor(time_s[i] / period_s));
  return c < cycles ? c : -1;
}

std::string DisplacementSummary::BriefReport() const {
  std::ostringstream s;
  s.precision(3);
  s << source << ": " << valid_frames << " valid frames from frame " << run_start_frame << ", "
    << cycles << " cycles; speed " << speed_m_s * 1e3 << " mm/s, vertical spread "
    << vertical_spread_m * 1e3 << " mm, p2p " << vertical_p2p_m * 1e3 << " mm";
  return s.str();
}

util::Expected<DisplacementSummary> AnalyseDisplacement(const Track& tr,
                                                        const DisplacementOptions& o) {
  if (auto st = o.Validate(); !st.ok()) return st;
  DisplacementSummary s;
  s.source = tr.source;
  // Longest run of consecutive valid frames (the first one on ties).
  std::size_t best_begin = 0, best_len = 0, begin = 0;
  bool in_run = false;
  for (std::size_t i = 0; i <= tr.frame.size(); ++i) {
    const bool v = i < tr.frame.size() && tr.Valid(i);
    if (v && !in_run) {
      begin = i;
      in_run = true;
    } else if (!v && in_run) {
      if (i - begin > best_len) {
        best_begin = begin;
        best_len = i - begin;
      }
      in_run = false;
    }
  }
  if (best_len < 2) {
    std::size_t valid = 0;
    for (std::size_t i = 0; i < tr.frame.size(); ++i) valid += tr.Valid(i) ? 1 : 0;
    return util::InvalidArgument(tr.source + ": no run of at least 2 valid frames (" +
                                 std::to_string(tr.frame.size()) + " frames, " +
                                 std::to_string(tr.frame.size() - valid) +
                                 " of them NaN); expected at least 2 consecutive tracked frames");
  }
  s.run_start_frame = tr.frame[best_begin];
  s.valid_frames = static_cast<int>(best_len);
  const double t0 = tr.time_s[best_begin];
  for (std::size_t i = best_begin; i < best_begin + best_len; ++i) {
    s.frame.push_back(tr.frame[i]);
    s.time_s.push_back(tr.time_s[i] - t0);
    s.x_m.push_back(tr.x_m[i]);
    s.y_up_m.push_back(tr.y_up_m[i]);
  }
  for (std::size_t i = 1; i < s.time_s.size(); ++i)
    if (!(s.time_s[i] > s.time_s[i - 1]))
      return util::InvalidArgument(tr.source + ": frame " + std::to_string(s.frame[i]) +
                                   ": time does not increase");
  const Line lx = FitLine(s.time_s, s.x_m);
  s.speed_m_s = std::abs(lx.slope);
  s.direction = lx.slope < 0 ? -1.0 : 1.0;
  const double duration = s.time_s.back();
  while ((s.cycles + 1) * o.period_s <= duration) ++s.cycles;
  double t_end = s.cycles * o.period_s;
  if (s.cycles == 0) {
    s.warnings.push_back("run of " + util::FormatDouble(duration, 4) +
                         " s is shorter than one period; vertical statistics over the whole run");
    t_end = duration + 1.0;  // every sample
  }
  std::size_t m = 0;
  while (m < s.time_s.size() && s.time_s[m] < t_end) ++m;
  if (m < 2) return util::InvalidArgument(tr.source + ": fewer than 2 samples in the cycles");
  s.vertical_line = FitLine(s.time_s.data(), s.y_up_m.data(), m);
  std::vector<double> detr(m);
  for (std::size_t i = 0; i < s.time_s.size(); ++i) {
    const double d = s.y_up_m[i] - s.vertical_line.At(s.time_s[i]);
    s.vertical_detrended_m.push_back(d);
    s.forward_m.push_back((s.x_m[i] - s.x_m[0]) * s.direction);
    if (i < m) detr[i] = d;
  }
  s.vertical_spread_m =
      Percentile(detr, o.spread_high_percent) - Percentile(detr, o.spread_low_percent);
  s.vertical_p2p_m =
      *std::max_element(detr.begin(), detr.end()) - *std::min_element(detr.begin(), detr.end());
  return s;
}

DisplacementBands ComputeBands(const std::vector<const DisplacementSummary*>& files,
                               double period_s, double step_s) {
  FGC_CHECK(period_s > 0 && step_s > 0, "period and step must be positive");
  DisplacementBands b;
  const std::size_t np = static_cast<std::size_t>(std::ceil(period_s / step_s - 1e-9));
  for (std::size_t k = 0; k < np; ++k) b.phase_s.push_back(static_cast<double>(k) * step_s);
  std::vector<std::vector<double>> fw(np), vt(np);
  for (const DisplacementSummary* f : files)
    for (int c = 0; c < f->cycles; ++c) {
      const double start = c * period_s;
      const double f0 = InterpolateAt(f->time_s, f->forward_m, start);
      for (std::size_t k = 0; k < np; ++k) {
        const double t = start + b.phase_s[k];
        fw[k].push_back(InterpolateAt(f->time_s, f->forward_m, t) - f0);
        vt[k].push_back(InterpolateAt(f->time_s, f->vertical_detrended_m, t));
      }
      ++b.cycles;
    }
  for (std::size_t k = 0; k < np; ++k) {
    b.forward_mean_m.push_back(Mean(fw[k]));
    b.forward_std_m.push_back(StdDev(fw[k]));
    b.vertical_mean_m.push_back(Mean(vt[k]));
    b.vertical_std_m.push_back(StdDev(vt[k]));
  }
  return b;
}

}  // namespace fgc::analysis
