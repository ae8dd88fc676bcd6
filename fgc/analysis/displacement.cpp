#include "fgc/analysis/displacement.h"
#include "fgc/util/options_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fgc::analysis {

util::Status DisplacementOptions::Validate() const {
  return util::OptionsCheck()
      .Positive("period_s", period_s, "s")
      .InRange("spread_low_percent", spread_low_percent, 0.0, 100.0, "%")
      .InRange("spread_high_percent", spread_high_percent, 0.0, 100.0, "%")
      .That(spread_low_percent < spread_high_percent, "spread_low_percent",
            "a percentile below spread_high_percent " + util::FormatNumber(spread_high_percent),
            util::FormatNumber(spread_low_percent));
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

namespace {

// Keeps [begin, begin + len) of v, in place (a short run is copied out to free the rest).
void CutRun(std::vector<double>& v, std::size_t begin, std::size_t len) {
  v.erase(v.begin() + static_cast<std::ptrdiff_t>(begin + len), v.end());
  v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(begin));
  if (v.size() < v.capacity() / 2) v.shrink_to_fit();
}

// InterpolateAt(t, v, at) over values given by value(i) (clamped to the ends), for times `at`
// that mostly increase from call to call: the interval is found by stepping on from the last
// one (a binary search when `at` went back), so a sweep over all cycles reads t once.
class Interpolator {
 public:
  explicit Interpolator(const std::vector<double>& t) : t_(t) {}
  template <typename F>
  double At(F value, double at) {
    const std::vector<double>& t = t_;
    if (at <= t.front()) return value(0);
    if (at >= t.back()) return value(t.size() - 1);
    if (at < t[j_])
      j_ = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), at) - t.begin()) - 1;
    while (t[j_ + 1] <= at) ++j_;  // the last j with t[j] <= at, as upper_bound - 1
    const double w = (at - t[j_]) / (t[j_ + 1] - t[j_]);
    const double a = value(j_);
    return a + w * (value(j_ + 1) - a);
  }

 private:
  const std::vector<double>& t_;
  std::size_t j_ = 0;
};

}  // namespace

util::Expected<DisplacementSummary> AnalyseDisplacement(Track tr, const DisplacementOptions& o) {
  FGC_RETURN_IF_ERROR(o.Validate());
  DisplacementSummary s;
  s.source = tr.source;
  // Longest run of consecutive valid frames (the first one on ties).
  std::size_t best_begin = 0, best_len = 0, begin = 0;
  bool in_run = false;
  for (std::size_t i = 0; i <= tr.size(); ++i) {
    const bool v = i < tr.size() && tr.Valid(i);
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
    for (std::size_t i = 0; i < tr.size(); ++i) valid += tr.Valid(i) ? 1 : 0;
    return util::InvalidArgument(tr.source + ": no run of at least 2 valid frames (" +
                                 std::to_string(tr.size()) + " frames, " +
                                 std::to_string(tr.size() - valid) +
                                 " of them NaN); expected at least 2 consecutive tracked frames");
  }
  s.run_start_frame = tr.Frame(best_begin);
  s.valid_frames = static_cast<int>(best_len);
  const double t0 = tr.time_s[best_begin];
  CutRun(tr.time_s, best_begin, best_len);
  CutRun(tr.x_m, best_begin, best_len);
  CutRun(tr.y_up_m, best_begin, best_len);
  for (double& t : tr.time_s) t -= t0;
  s.time_s = std::move(tr.time_s);
  s.x_m = std::move(tr.x_m);
  s.y_up_m = std::move(tr.y_up_m);
  for (std::size_t i = 1; i < s.time_s.size(); ++i)
    if (!(s.time_s[i] > s.time_s[i - 1]))
      return util::InvalidArgument(tr.source + ": frame " + std::to_string(s.Frame(i)) +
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
  for (std::size_t i = 0; i < m; ++i) detr[i] = s.VerticalDetrended(i);
  s.vertical_p2p_m =
      *std::max_element(detr.begin(), detr.end()) - *std::min_element(detr.begin(), detr.end());
  const double high = PercentileInPlace(detr, o.spread_high_percent);
  s.vertical_spread_m = high - PercentileInPlace(detr, o.spread_low_percent);
  return s;
}

DisplacementBands ComputeBands(const std::vector<const DisplacementSummary*>& files,
                               double period_s, double step_s) {
  FGC_CHECK(period_s > 0 && step_s > 0, "period and step must be positive");
  DisplacementBands b;
  const std::size_t np = static_cast<std::size_t>(std::ceil(period_s / step_s - 1e-9));
  for (std::size_t k = 0; k < np; ++k) b.phase_s.push_back(static_cast<double>(k) * step_s);
  // Mean and population std per phase over all cycles of all files, without storing the values
  // (cycles x phases: 10 M numbers for a 10 M-frame track): two sweeps over the cycles, the
  // first summing the values, the second their squared deviations from the mean, in the same
  // order as Mean()/StdDev() of the collected values would.
  std::vector<double> sum_fw(np, 0.0), sum_vt(np, 0.0), sq_fw(np, 0.0), sq_vt(np, 0.0);
  std::vector<double> mean_fw(np), mean_vt(np);
  for (int pass = 0; pass < 2; ++pass) {
    for (const DisplacementSummary* f : files) {
      if (f->cycles <= 0) continue;
      auto forward = [f](std::size_t i) { return f->Forward(i); };
      auto vertical = [f](std::size_t i) { return f->VerticalDetrended(i); };
      Interpolator fi(f->time_s), vi(f->time_s);
      for (int c = 0; c < f->cycles; ++c) {
        const double start = c * period_s;
        const double f0 = fi.At(forward, start);
        for (std::size_t k = 0; k < np; ++k) {
          const double t = start + b.phase_s[k];
          const double fw = fi.At(forward, t) - f0, vt = vi.At(vertical, t);
          if (pass == 0) {
            sum_fw[k] += fw;
            sum_vt[k] += vt;
          } else {
            sq_fw[k] += (fw - mean_fw[k]) * (fw - mean_fw[k]);
            sq_vt[k] += (vt - mean_vt[k]) * (vt - mean_vt[k]);
          }
        }
      }
      if (pass == 0) b.cycles += f->cycles;
    }
    const double n = static_cast<double>(b.cycles);
    for (std::size_t k = 0; k < np && pass == 0; ++k) {
      mean_fw[k] = b.cycles > 0 ? sum_fw[k] / n : std::nan("");
      mean_vt[k] = b.cycles > 0 ? sum_vt[k] / n : std::nan("");
    }
  }
  const double n = static_cast<double>(b.cycles);
  for (std::size_t k = 0; k < np; ++k) {
    b.forward_mean_m.push_back(mean_fw[k]);
    b.forward_std_m.push_back(b.cycles > 0 ? std::sqrt(sq_fw[k] / n) : std::nan(""));
    b.vertical_mean_m.push_back(mean_vt[k]);
    b.vertical_std_m.push_back(b.cycles > 0 ? std::sqrt(sq_vt[k] / n) : std::nan(""));
  }
  return b;
}

}  // namespace fgc::analysis
