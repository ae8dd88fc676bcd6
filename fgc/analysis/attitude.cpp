#include "fgc/analysis/attitude.h"
#include "model/util/options_check.h"
#include "model/util/units.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fgc::analysis {

util::Status AttitudeOptions::Validate() const {
  return util::OptionsCheck()
      .Positive("sample_rate_hz", sample_rate_hz, "Hz")
      .Positive("gyro_threshold_rad_s", gyro_threshold_rad_s, "rad/s")
      .Positive("attitude_limit_rad", attitude_limit_rad, "rad")
      .NonNegative("period_s", period_s, "s (0 = detect)")
      .Positive("period_min_s", period_min_s, "s")
      .That(period_max_s > period_min_s && std::isfinite(period_max_s), "period_max_s",
            "a finite period > period_min_s " + util::FormatNumber(period_min_s) + " s",
            util::FormatNumber(period_max_s))
      .NonNegative("rest_exclude_s", rest_exclude_s, "s");
}

const char* ToString(EndReason reason) {
  return reason == EndReason::kGyroQuiet ? "gyro_quiet" : "attitude_limit";
}

const char* AxisName(int axis) {
  static const char* names[3] = {"roll", "pitch", "yaw"};
  return axis >= 0 && axis < 3 ? names[axis] : "?";
}

int AttitudeSummary::CycleOf(std::size_t i) const {
  const double t = grid.Time(i);
  for (std::size_t c = 0; c < cycle.size(); ++c)
    if (t >= cycle[c].start_s && t < cycle[c].end_s) return static_cast<int>(c);
  return -1;
}

std::string AttitudeSummary::BriefReport() const {
  std::ostringstream s;
  s.precision(3);
  s << source << ": onset " << onset_s << " s, end " << end_s << " s (" << ToString(end_reason)
    << "), T " << period_s << " s" << (period_detected ? " (detected)" : " (given)") << ", "
    << cycles << " cycles; p2p roll " << axes[kRoll].mean_p2p_rad() / util::kRadPerDeg << " pitch "
    << axes[kPitch].mean_p2p_rad() / util::kRadPerDeg << " yaw "
    << axes[kYaw].mean_p2p_rad() / util::kRadPerDeg << " deg";
  return s.str();
}

util::Expected<double> DetectPeriod(const std::array<std::vector<double>, 3>& seg, double dt_s,
                                    double min_s, double max_s, double* acf_peak) {
  const std::size_t kmin = static_cast<std::size_t>(std::ceil(min_s / dt_s - 1e-9));
  const std::size_t kmax = static_cast<std::size_t>(std::floor(max_s / dt_s + 1e-9));
  const std::size_t n = seg[0].size();
  if (n <= kmax + 1)
    return util::InvalidArgument("gait segment (" + std::to_string(n * dt_s) +
                                 " s) too short to detect a period up to " + std::to_string(max_s) +
                                 " s; give the period (--period)");
  std::vector<double> acf(kmax - kmin + 1, 0.0);
  for (int a = 0; a < 3; ++a) {
    const std::vector<double> r = Autocorrelation(DetrendLinear(seg[a]), kmin, kmax);
    for (std::size_t j = 0; j < acf.size(); ++j) acf[j] += r[j] / 3.0;
  }
  const std::size_t j =
      static_cast<std::size_t>(std::max_element(acf.begin(), acf.end()) - acf.begin());
  if (j == 0 || j + 1 == acf.size())
    return util::InvalidArgument("no autocorrelation peak inside [" + std::to_string(min_s) + ", " +
                                 std::to_string(max_s) +
                                 "] s (maximum at the window edge); give the period (--period)");
  if (acf_peak) *acf_peak = acf[j];
  return static_cast<double>(kmin + j) * dt_s;
}

util::Expected<AttitudeSummary> AnalyseAttitude(const ImuLog& log, const AttitudeOptions& o) {
  FGC_RETURN_IF_ERROR(o.Validate());
  AttitudeSummary s;
  s.source = log.source;
  if (log.time_s.size() < 2) return util::InvalidArgument(log.source + ": fewer than 2 samples");
  // 1. Resample.
  s.grid = MakeGrid(log.time_s, 1.0 / o.sample_rate_hz);
  const std::size_t n = s.grid.n;
  std::array<std::vector<double>, 3> ang, gyr;
  for (int a = 0; a < 3; ++a) {
    ang[a] = ResampleLinear(log.time_s, log.angle_rad[a], s.grid);
    gyr[a] = ResampleLinear(log.time_s, log.gyro_rad_s[a], s.grid);
  }
  s.gyro_norm_rad_s.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    s.gyro_norm_rad_s[i] =
        std::sqrt(gyr[0][i] * gyr[0][i] + gyr[1][i] * gyr[1][i] + gyr[2][i] * gyr[2][i]);
  // 2. Onset and end.
  std::size_t on = n, last = n;
  for (std::size_t i = 0; i < n; ++i)
    if (s.gyro_norm_rad_s[i] > o.gyro_threshold_rad_s) {
      if (on == n) on = i;
      last = i;
    }
  if (on == n)
    return util::InvalidArgument(log.source + ": no gait onset: the gyro magnitude never exceeds " +
                                 util::FormatDouble(o.gyro_threshold_rad_s / util::kRadPerDeg, 4) +
                                 " deg/s");
  std::size_t end = last;
  s.end_reason = EndReason::kGyroQuiet;
  for (std::size_t i = on; i < last; ++i)
    if (std::abs(ang[kRoll][i]) > o.attitude_limit_rad ||
        std::abs(ang[kPitch][i]) > o.attitude_limit_rad) {
      end = i;
      s.end_reason = EndReason::kAttitudeLimit;
      break;
    }
  s.onset_s = s.grid.Time(on);
  s.end_s = s.grid.Time(end);
  // 3. Period.
  if (o.period_s > 0) {
    s.period_s = o.period_s;
  } else {
    std::array<std::vector<double>, 3> seg;
    for (int a = 0; a < 3; ++a)
      seg[a].assign(ang[a].begin() + static_cast<std::ptrdiff_t>(on),
                    ang[a].begin() + static_cast<std::ptrdiff_t>(end) + 1);
    auto p = DetectPeriod(seg, s.grid.dt_s, o.period_min_s, o.period_max_s, &s.acf_peak);
    if (!p.ok()) return util::InvalidArgument(log.source + ": " + p.status().message());
    s.period_s = *p;
    s.period_detected = true;
  }
  // 4. Cycles inside [onset, end].
  while (s.onset_s + (s.cycles + 1) * s.period_s <= s.end_s) ++s.cycles;
  if (s.cycles == 0)
    return util::InvalidArgument(log.source + ": gait segment " + util::FormatDouble(s.onset_s, 6) +
                                 "-" + util::FormatDouble(s.end_s, 6) +
                                 " s is shorter than one period (" +
                                 util::FormatDouble(s.period_s, 6) + " s): no complete cycle");
  const double t_cycles_end = s.onset_s + s.cycles * s.period_s;
  // 5. Rest attitude and yaw trend.
  std::array<double, 3> rest_sum{};
  std::size_t rest_n = 0;
  for (std::size_t i = 0; i < on && s.grid.Time(i) < s.onset_s - o.rest_exclude_s; ++i) {
    for (int a = 0; a < 3; ++a) rest_sum[a] += ang[a][i];
    ++rest_n;
  }
  if (rest_n == 0) {
    s.warnings.push_back("no rest period before onset (onset at " +
                         util::FormatDouble(s.onset_s, 4) + " s); roll and pitch are not zeroed");
  } else {
    for (int a = 0; a < 3; ++a) s.rest_rad[a] = rest_sum[a] / static_cast<double>(rest_n);
  }
  std::vector<double> tc, yc;
  for (std::size_t i = on; i < n && s.grid.Time(i) < t_cycles_end; ++i) {
    tc.push_back(s.grid.Time(i));
    yc.push_back(ang[kYaw][i]);
  }
  s.yaw_line = FitLine(tc, yc);
  for (int a = 0; a < 3; ++a) s.zeroed_rad[a].resize(n);
  const double rest_roll = o.zero_rest ? s.rest_rad[kRoll] : 0.0;
  const double rest_pitch = o.zero_rest ? s.rest_rad[kPitch] : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s.zeroed_rad[kRoll][i] = ang[kRoll][i] - rest_roll;
    s.zeroed_rad[kPitch][i] = ang[kPitch][i] - rest_pitch;
    s.zeroed_rad[kYaw][i] = ang[kYaw][i] - s.yaw_line.At(s.grid.Time(i));
  }
  // 6. Per-cycle extremes.
  std::size_t i = on;
  for (int c = 0; c < s.cycles; ++c) {
    CycleExtremes ce;
    ce.start_s = s.onset_s + c * s.period_s;
    ce.end_s = s.onset_s + (c + 1) * s.period_s;
    ce.max_rad.fill(-HUGE_VAL);
    ce.min_rad.fill(HUGE_VAL);
    while (i < n && s.grid.Time(i) < ce.start_s) ++i;
    for (; i < n && s.grid.Time(i) < ce.end_s; ++i)
      for (int a = 0; a < 3; ++a) {
        ce.max_rad[a] = std::max(ce.max_rad[a], s.zeroed_rad[a][i]);
        ce.min_rad[a] = std::min(ce.min_rad[a], s.zeroed_rad[a][i]);
      }
    s.cycle.push_back(ce);
  }
  s.axes = PoolCycles({&s});
  return s;
}

std::array<AxisStats, 3> PoolCycles(const std::vector<const AttitudeSummary*>& files) {
  std::array<AxisStats, 3> out{};
  std::size_t count = 0;
  for (const AttitudeSummary* f : files)
    for (const CycleExtremes& c : f->cycle) {
      for (int a = 0; a < 3; ++a) {
        out[a].mean_max_rad += c.max_rad[a];
        out[a].mean_min_rad += c.min_rad[a];
      }
      ++count;
    }
  for (int a = 0; a < 3; ++a) {
    if (count == 0) {
      out[a].mean_max_rad = out[a].mean_min_rad = std::nan("");
    } else {
      out[a].mean_max_rad /= static_cast<double>(count);
      out[a].mean_min_rad /= static_cast<double>(count);
    }
  }
  return out;
}

}  // namespace fgc::analysis
