#pragma once
// Synthetic IMU logs and tracks with known extremes, period, rest offset and an
// optional detachment spike, for the analysis tests and benchmarks. The expected
// values follow from the formulas below, not from the analysis code:
//   roll  = r0 + A sin(2 pi phi)            -> zeroed per-cycle max +A, min -A
//   pitch = p0 + B cos(4 pi phi)            -> zeroed per-cycle max +B, min -B
//   yaw   = y0 + drift t + Y cos(2 pi phi)  -> detrended max ~ +Y, min ~ -Y
// with phi = (t - onset) / T during the gait, the rest values before it.
#include <cmath>
#include <cstdio>
#include <string>

#include "fgc/analysis/imu_log.h"
#include "fgc/util/units.h"

namespace fgc::analysis::testing {

struct SynthImu {
  double dt_s = 0.01, rest_s = 5.0, gait_s = 30.0, after_s = 3.0, period_s = 8.0;
  double r0_deg = 0.7, p0_deg = -0.4, y0_deg = 0.2;
  double a_deg = 2.0, b_deg = 3.0, y_deg = 3.0, drift_deg_s = 0.05;
  double spike_at_s = -1;  // detachment: pitch +18 deg, gyro 200 deg/s for 0.3 s
  double Onset() const { return rest_s; }
};

inline ImuLog MakeImuLog(const SynthImu& s) {
  const double d = util::kRadPerDeg;
  ImuLog log;
  log.source = "synthetic";
  const long n = std::lround((s.rest_s + s.gait_s + s.after_s) / s.dt_s);
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * s.dt_s;
    const bool gait = t >= s.rest_s - 1e-9 && t < s.rest_s + s.gait_s - 1e-9;
    const double phi = (t - s.rest_s) / s.period_s;
    double r = s.r0_deg, p = s.p0_deg, y = s.y0_deg + s.drift_deg_s * t;
    double gx = 0.3, gy = -0.2, gz = 0.1;
    if (gait) {
      r += s.a_deg * std::sin(2 * util::kPi * phi);
      p += s.b_deg * std::cos(4 * util::kPi * phi);
      y += s.y_deg * std::cos(2 * util::kPi * phi);
      gx = 20.0 + 3.0 * std::sin(2 * util::kPi * phi);
      gy = 4.0;
      gz = -3.0;
    }
    if (s.spike_at_s > 0 && t >= s.spike_at_s - 1e-9 && t < s.spike_at_s + 0.3) {
      p += 18.0;
      gy = 200.0;
    }
    log.time_s.push_back(t);
    log.angle_rad[0].push_back(r * d);
    log.angle_rad[1].push_back(p * d);
    log.angle_rad[2].push_back(y * d);
    log.gyro_rad_s[0].push_back(gx * d);
    log.gyro_rad_s[1].push_back(gy * d);
    log.gyro_rad_s[2].push_back(gz * d);
  }
  return log;
}

// The same log as WitMotion CSV text with the English header, BOM, leading spaces,
// trailing empty fields and a time of day starting at start_tod_s (e.g. just
// before midnight to exercise the wrap). Values rounded as the logger does (3 decimals).
inline std::string MakeWitMotionEnglish(const ImuLog& log, double start_tod_s) {
  std::string out =
      "\xEF\xBB\xBFTime,Device name,Chip Time(),Acceleration X(g),Acceleration Y(g),"
      "Acceleration Z(g),Angular velocity X(°/s),Angular velocity Y(°/s),Angular velocity "
      "Z(°/s),Angle X(°),Angle Y(°),Angle Z(°),Magnetic field X(ʯt),Temperature(℃)\n";
  char buf[512];
  const double r = util::kDegPerRad;
  for (std::size_t i = 0; i < log.time_s.size(); ++i) {
    double tod = std::fmod(start_tod_s + log.time_s[i], 86400.0);
    const long ms = std::lround(tod * 1000.0);
    std::snprintf(buf, sizeof buf,
                  " %02ld:%02ld:%02ld.%03ld,COM9,, 0.001, -0.100, -0.967, %.3f, %.3f, %.3f, %.3f, "
                  "%.3f, %.3f, -384.9, 33.02,,,,,\n",
                  ms / 3600000 % 24, ms / 60000 % 60, ms / 1000 % 60, ms % 1000,
                  log.gyro_rad_s[0][i] * r, log.gyro_rad_s[1][i] * r, log.gyro_rad_s[2][i] * r,
                  log.angle_rad[0][i] * r, log.angle_rad[1][i] * r, log.angle_rad[2][i] * r);
    out += buf;
  }
  return out;
}

// DLTdv xypts text: x moves at speed_mm_s along -x, vertical (up) = a cos(2 pi t / T)
// + trend; NaN for frames < nan_head and in [gap_begin, gap_end).
struct SynthTrack {
  double fps = 60.0, period_s = 8.0, mm_per_px = 490.0 / 1733.0;
  double speed_mm_s = 2.5, amp_mm = 3.0, trend_mm_s = 0.2;
  int frames = 1600, nan_head = 10, gap_begin = 1510, gap_end = 1530;
};

inline std::string MakeXypts(const SynthTrack& s) {
  std::string out = "pt1_cam1_X,pt1_cam1_Y\n";
  char buf[128];
  for (int f = 0; f < s.frames; ++f) {
    if (f < s.nan_head || (f >= s.gap_begin && f < s.gap_end)) {
      out += "NaN,NaN\n";
      continue;
    }
    const double t = f / s.fps;
    const double x_mm = 300.0 - s.speed_mm_s * t;
    const double up_mm =
        s.amp_mm * std::cos(2 * util::kPi * (f - s.nan_head) / s.fps / s.period_s) +
        s.trend_mm_s * t;
    std::snprintf(buf, sizeof buf, "%.9f,%.9f\n", x_mm / s.mm_per_px, 700.0 - up_mm / s.mm_per_px);
    out += buf;
  }
  return out;
}

}  // namespace fgc::analysis::testing
