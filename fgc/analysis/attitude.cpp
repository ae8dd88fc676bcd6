#include "fgc/analysis/attitude.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"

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

// ---------------------------------------------------------------- step 1: resampling

AttitudeResampler::AttitudeResampler(double dt_s, AttitudeSummary* out) : out_(out) {
  out_->grid = UniformGrid{};
  out_->grid.dt_s = dt_s;
  for (auto& v : out_->zeroed_rad) v.clear();
  out_->gyro_norm_rad_s.clear();
}

void AttitudeResampler::Reserve(std::size_t samples_left) {
  std::vector<double>& g = out_->gyro_norm_rad_s;
  if (g.size() < g.capacity()) return;
  // Grid points still to come: the samples left at the rate seen so far, plus 2 %.
  const double per_sample = static_cast<double>(g.size()) / static_cast<double>(samples_);
  const auto left = static_cast<std::size_t>(per_sample * static_cast<double>(samples_left));
  const std::size_t want = std::max(g.size() + left + left / 50 + 64, g.size() + g.size() / 8 + 64);
  g.reserve(want);
  for (auto& v : out_->zeroed_rad) v.reserve(want);
}

void AttitudeResampler::Push(const std::array<double, 3>& angle_rad,
                             const std::array<double, 3>& gyro_rad_s) {
  for (int a = 0; a < 3; ++a) out_->zeroed_rad[a].push_back(angle_rad[a]);
  out_->gyro_norm_rad_s.push_back(std::sqrt(gyro_rad_s[0] * gyro_rad_s[0] +
                                            gyro_rad_s[1] * gyro_rad_s[1] +
                                            gyro_rad_s[2] * gyro_rad_s[2]));
}

// Grid points up to t_s (the newest sample's time): ResampleLinear's value for each, from the
// two samples around it.
void AttitudeResampler::Emit(double t_s) {
  UniformGrid& grid = out_->grid;
  for (double ti = grid.Time(grid.n); ti <= t_s; ti = grid.Time(++grid.n)) {
    if (ti <= first_.time_s) {
      Push(first_.angle_rad, first_.gyro_rad_s);
      continue;
    }
    // The previous and the newest sample bracket ti.
    const ImuSample& b = next_;
    const double w = (ti - prev_.time_s) / (b.time_s - prev_.time_s);
    std::array<double, 3> ang{}, gyr{};
    for (int a = 0; a < 3; ++a) {
      ang[a] = prev_.angle_rad[a] + w * (b.angle_rad[a] - prev_.angle_rad[a]);
      gyr[a] = prev_.gyro_rad_s[a] + w * (b.gyro_rad_s[a] - prev_.gyro_rad_s[a]);
    }
    Push(ang, gyr);
  }
}

void AttitudeResampler::Add(const ImuSample& sample, std::size_t samples_left) {
  if (samples_ == 0) {
    first_ = sample;
    out_->grid.t0_s = sample.time_s;
  }
  ++samples_;
  Reserve(samples_left);
  next_ = sample;
  Emit(sample.time_s);
  prev_ = sample;
}

void AttitudeResampler::Finish() {
  FGC_CHECK(samples_ > 0, "no samples to resample");
  UniformGrid& grid = out_->grid;
  // MakeGrid's length: the last stamp is inside when it falls on the grid (up to rounding).
  const std::size_t n =
      static_cast<std::size_t>(std::floor((prev_.time_s - first_.time_s) / grid.dt_s + 1e-9)) + 1;
  for (std::size_t i = grid.n; i < n; ++i) Push(prev_.angle_rad, prev_.gyro_rad_s);
  for (auto& v : out_->zeroed_rad) v.resize(n);
  out_->gyro_norm_rad_s.resize(n);
  grid.n = n;
}

// ---------------------------------------------------------------- steps 2-6

namespace {

// Step 2: gait onset and end (grid indices) from |gyro| and the logged roll/pitch.
util::Status FindGaitSegment(AttitudeSummary& s, const AttitudeOptions& o, std::size_t* on,
                             std::size_t* end) {
  const std::size_t n = s.grid.n;
  const auto& ang = s.zeroed_rad;  // as resampled: not zeroed yet
  std::size_t first = n, last = n;
  for (std::size_t i = 0; i < n; ++i)
    if (s.gyro_norm_rad_s[i] > o.gyro_threshold_rad_s) {
      if (first == n) first = i;
      last = i;
    }
  if (first == n)
    return util::InvalidArgument(s.source + ": no gait onset: the gyro magnitude never exceeds " +
                                 util::FormatDouble(o.gyro_threshold_rad_s / util::kRadPerDeg, 4) +
                                 " deg/s");
  *on = first;
  *end = last;
  s.end_reason = EndReason::kGyroQuiet;
  for (std::size_t i = first; i < last; ++i)
    if (std::abs(ang[kRoll][i]) > o.attitude_limit_rad ||
        std::abs(ang[kPitch][i]) > o.attitude_limit_rad) {
      *end = i;
      s.end_reason = EndReason::kAttitudeLimit;
      break;
    }
  s.onset_s = s.grid.Time(*on);
  s.end_s = s.grid.Time(*end);
  return util::Status::Ok();
}

// DetectPeriod over the segment [on, end] of the series, in place.
util::Expected<double> DetectPeriodIn(const std::array<const double*, 3>& seg, std::size_t n,
                                      double dt_s, double min_s, double max_s, double* acf_peak) {
  const std::size_t kmin = static_cast<std::size_t>(std::ceil(min_s / dt_s - 1e-9));
  const std::size_t kmax = static_cast<std::size_t>(std::floor(max_s / dt_s + 1e-9));
  if (n <= kmax + 1)
    return util::InvalidArgument("gait segment (" + std::to_string(n * dt_s) +
                                 " s) too short to detect a period up to " + std::to_string(max_s) +
                                 " s; give the period (--period)");
  std::vector<double> acf(kmax - kmin + 1, 0.0);
  for (int a = 0; a < 3; ++a) {
    const std::vector<double> r = DetrendedAutocorrelation(seg[a], n, kmin, kmax);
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

// Step 3: the period, given or detected on the segment; step 4: the complete cycles in it.
util::Status FindCycles(AttitudeSummary& s, const AttitudeOptions& o, std::size_t on,
                        std::size_t end) {
  if (o.period_s > 0) {
    s.period_s = o.period_s;
  } else {
    const std::array<const double*, 3> seg{
        {s.zeroed_rad[0].data() + on, s.zeroed_rad[1].data() + on, s.zeroed_rad[2].data() + on}};
    auto p =
        DetectPeriodIn(seg, end - on + 1, s.grid.dt_s, o.period_min_s, o.period_max_s, &s.acf_peak);
    if (!p.ok()) return util::InvalidArgument(s.source + ": " + p.status().message());
    s.period_s = *p;
    s.period_detected = true;
  }
  while (s.onset_s + (s.cycles + 1) * s.period_s <= s.end_s) ++s.cycles;
  if (s.cycles == 0)
    return util::InvalidArgument(s.source + ": gait segment " + util::FormatDouble(s.onset_s, 6) +
                                 "-" + util::FormatDouble(s.end_s, 6) +
                                 " s is shorter than one period (" +
                                 util::FormatDouble(s.period_s, 6) + " s): no complete cycle");
  return util::Status::Ok();
}

// Step 5: the rest attitude and the yaw line, then the series zeroed in place.
void ZeroAttitude(AttitudeSummary& s, const AttitudeOptions& o, std::size_t on) {
  const std::size_t n = s.grid.n;
  auto& ang = s.zeroed_rad;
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
  const double t_cycles_end = s.onset_s + s.cycles * s.period_s;
  std::size_t m = on;
  while (m < n && s.grid.Time(m) < t_cycles_end) ++m;
  const UniformGrid& grid = s.grid;
  const double* yaw = ang[kYaw].data() + on;
  FGC_CHECK(m >= on + 2, "a line needs at least 2 samples");
  s.yaw_line = FitLineOf([&grid, on](std::size_t i) { return grid.Time(on + i); },
                         [yaw](std::size_t i) { return yaw[i]; }, m - on);
  const double rest_roll = o.zero_rest ? s.rest_rad[kRoll] : 0.0;
  const double rest_pitch = o.zero_rest ? s.rest_rad[kPitch] : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ang[kRoll][i] = ang[kRoll][i] - rest_roll;
    ang[kPitch][i] = ang[kPitch][i] - rest_pitch;
    ang[kYaw][i] = ang[kYaw][i] - s.yaw_line.At(s.grid.Time(i));
  }
}

// Step 6: per-cycle extremes of the zeroed series, and their means.
void CycleStatistics(AttitudeSummary& s, std::size_t on) {
  const std::size_t n = s.grid.n;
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
}

}  // namespace

util::Expected<double> DetectPeriod(const std::array<std::vector<double>, 3>& seg, double dt_s,
                                    double min_s, double max_s, double* acf_peak) {
  FGC_CHECK(seg[1].size() == seg[0].size() && seg[2].size() == seg[0].size(),
            "segment axes differ in length");
  return DetectPeriodIn({{seg[0].data(), seg[1].data(), seg[2].data()}}, seg[0].size(), dt_s, min_s,
                        max_s, acf_peak);
}

util::Expected<AttitudeSummary> AnalyseResampled(AttitudeSummary s, const AttitudeOptions& o) {
  FGC_RETURN_IF_ERROR(o.Validate());
  std::size_t on = 0, end = 0;
  FGC_RETURN_IF_ERROR(FindGaitSegment(s, o, &on, &end));
  FGC_RETURN_IF_ERROR(FindCycles(s, o, on, end));
  ZeroAttitude(s, o, on);
  CycleStatistics(s, on);
  return s;
}

util::Expected<AttitudeSummary> AnalyseAttitude(const ImuLog& log, const AttitudeOptions& o) {
  FGC_RETURN_IF_ERROR(o.Validate());
  if (log.time_s.size() < 2) return util::InvalidArgument(log.source + ": fewer than 2 samples");
  AttitudeSummary s;
  s.source = log.source;
  AttitudeResampler resampler(1.0 / o.sample_rate_hz, &s);
  const std::size_t n = log.time_s.size();
  ImuSample sample;
  for (std::size_t i = 0; i < n; ++i) {
    sample.time_s = log.time_s[i];
    for (int a = 0; a < 3; ++a) {
      sample.angle_rad[a] = log.angle_rad[a][i];
      sample.gyro_rad_s[a] = log.gyro_rad_s[a][i];
    }
    resampler.Add(sample, n - i - 1);
  }
  resampler.Finish();
  return AnalyseResampled(std::move(s), o);
}

util::Expected<AttitudeSummary> AnalyseAttitudeFile(const std::string& path,
                                                    const AttitudeOptions& o, ImuLogInfo* info,
                                                    const ImuReadOptions& read) {
  FGC_RETURN_IF_ERROR(o.Validate());
  FGC_ASSIGN_OR_RETURN(util::CsvReader reader, OpenImuLog(path));
  FGC_ASSIGN_OR_RETURN(const ImuColumns columns, FindImuColumns(reader, read));
  ImuSampleReader samples(reader, columns);
  AttitudeSummary s;
  s.source = reader.source();
  AttitudeResampler resampler(1.0 / o.sample_rate_hz, &s);
  ImuSample sample;
  while (samples.Next(&sample)) resampler.Add(sample, reader.EstimatedRowsLeft());
  FGC_RETURN_IF_ERROR(samples.status());
  resampler.Finish();
  if (info) {
    info->layout = columns.layout;
    info->attitude = columns.attitude;
    if (columns.attitude == ImuAttitude::kQuaternion) info->quat_order = columns.quat_order;
    info->gyro_from_angles = columns.gyro_from_angles;
    info->samples = samples.samples();
    info->dropped_samples = samples.dropped_samples();
    info->midnight_wraps = samples.midnight_wraps();
  }
  return AnalyseResampled(std::move(s), o);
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

nlohmann::json ImuLogInfoJson(const ImuLogInfo& info) {
  nlohmann::json j = {
      {"layout", ToString(info.layout)},           {"attitude", ToString(info.attitude)},
      {"gyro_from_angles", info.gyro_from_angles}, {"samples", info.samples},
      {"dropped_samples", info.dropped_samples},   {"midnight_wraps", info.midnight_wraps}};
  if (info.attitude == ImuAttitude::kQuaternion) j["quat_order"] = ToString(info.quat_order);
  return j;
}

}  // namespace fgc::analysis
