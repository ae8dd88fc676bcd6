// Attitude analysis on synthetic logs with known period, rest offset, extremes and
// a detachment spike (expected values from the formulas in synthetic.h).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "fgc/analysis/attitude.h"
#include "fgc/analysis/signal.h"
#include "fgc/util/units.h"
#include "tests/analysis/synthetic.h"

namespace fgc::analysis {
namespace {

using testing::MakeImuLog;
using testing::SynthImu;
constexpr double kTolDeg = 0.02;  // yaw: discrete LS-line bias ~0.004 deg; rest exact

TEST(AttitudeSynthetic, KnownPeriodRestAndExtremes) {
  SynthImu s;
  auto r = AnalyseAttitude(MakeImuLog(s), AttitudeOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->onset_s, s.Onset(), 1e-9);
  EXPECT_EQ(r->end_reason, EndReason::kGyroQuiet);
  EXPECT_NEAR(r->end_s, s.rest_s + s.gait_s - s.dt_s, 1e-9);  // last moving sample
  EXPECT_TRUE(r->period_detected);
  EXPECT_NEAR(r->period_s, s.period_s, 0.011);  // grid resolution
  EXPECT_EQ(r->cycles, 3);                      // floor(30 / 8)
  EXPECT_NEAR(r->rest_rad[kRoll] / util::kRadPerDeg, s.r0_deg, 1e-9);
  EXPECT_NEAR(r->rest_rad[kPitch] / util::kRadPerDeg, s.p0_deg, 1e-9);
  ASSERT_EQ(r->cycle.size(), 3u);
  for (const CycleExtremes& c : r->cycle) {
    EXPECT_NEAR(c.max_rad[kRoll] / util::kRadPerDeg, s.a_deg, kTolDeg);
    EXPECT_NEAR(c.min_rad[kRoll] / util::kRadPerDeg, -s.a_deg, kTolDeg);
    EXPECT_NEAR(c.max_rad[kPitch] / util::kRadPerDeg, s.b_deg, kTolDeg);
    EXPECT_NEAR(c.min_rad[kPitch] / util::kRadPerDeg, -s.b_deg, kTolDeg);
    EXPECT_NEAR(c.max_rad[kYaw] / util::kRadPerDeg, s.y_deg, kTolDeg);
    EXPECT_NEAR(c.min_rad[kYaw] / util::kRadPerDeg, -s.y_deg, kTolDeg);
  }
  EXPECT_NEAR(r->axes[kRoll].mean_p2p_rad() / util::kRadPerDeg, 2 * s.a_deg, kTolDeg);
  EXPECT_NEAR(r->axes[kPitch].mean_p2p_rad() / util::kRadPerDeg, 2 * s.b_deg, kTolDeg);
  // The line is fitted over the detected cycles (T within one grid step): a 0.01 s
  // mismatch leaves a partial cosine in the fit, worth ~1e-3 deg/s of slope.
  EXPECT_NEAR(r->yaw_line.slope / util::kRadPerDeg, s.drift_deg_s, 3e-3);
  EXPECT_TRUE(r->warnings.empty());
}

// Boundaries on an exactly representable grid (8 Hz, dt = 0.125 s, so every
// time below is exact in binary): onset at 5.0 s, the last moving sample at
// 29.0 s = onset + 3 T with T = 8 s (the last cycle ends exactly on the gait
// end: it counts), rest exclusion 0.5 s (the rest mean uses t < 4.5 s only; the
// excluded samples 4.5-4.875 s hold a different attitude), and a 3 deg roll
// spike on the 29.0 s sample, which belongs to no cycle (cycles are [start,
// end)). Roll = 0.5 + 2 sin(2 pi phi) deg, pitch = -0.3 + 3 cos(2 pi phi) deg,
// phi = (t - 5) / 8: sampled at 64 per period the extremes fall on samples
// (roll at 16 and 48, pitch at 0 = the cycle's first sample, and 32), so the
// zeroed per-cycle extremes are exactly +-2 and +-3 deg. Values by hand.
ImuLog BoundaryLog() {
  const double d = util::kRadPerDeg;
  ImuLog log;
  log.source = "boundary";
  for (int i = 0; i <= 320; ++i) {  // 0 .. 40 s
    const double t = 0.125 * i;
    double r = 0.5, p = -0.3, gx = 0.3;
    if (t >= 4.5 && t < 5.0) r = 3.0, p = 2.0;  // inside the rest exclusion
    if (t >= 5.0 && t <= 29.0) {
      const double phi = (t - 5.0) / 8.0;
      r = 0.5 + 2.0 * std::sin(2 * util::kPi * phi);
      p = -0.3 + 3.0 * std::cos(2 * util::kPi * phi);
      gx = 20.0;
    }
    if (t == 29.0) r = 0.5 + 3.0;  // spike on the gait end sample (above the +2 deg maxima)
    log.time_s.push_back(t);
    log.angle_rad[0].push_back(r * d);
    log.angle_rad[1].push_back(p * d);
    log.angle_rad[2].push_back(0.0);
    log.gyro_rad_s[0].push_back(gx * d);
    log.gyro_rad_s[1].push_back(0.0);
    log.gyro_rad_s[2].push_back(0.0);
  }
  return log;
}

void ExpectBoundaryResult(const AttitudeSummary& r) {
  EXPECT_EQ(r.onset_s, 5.0);
  EXPECT_EQ(r.end_s, 29.0);
  EXPECT_EQ(r.end_reason, EndReason::kGyroQuiet);
  EXPECT_EQ(r.cycles, 3);  // 5 + 3 * 8 == 29: the last cycle fits exactly
  EXPECT_NEAR(r.rest_rad[kRoll] / util::kRadPerDeg, 0.5, 1e-12);
  EXPECT_NEAR(r.rest_rad[kPitch] / util::kRadPerDeg, -0.3, 1e-12);
  ASSERT_EQ(r.cycle.size(), 3u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(r.cycle[c].start_s, 5.0 + 8.0 * c);
    EXPECT_EQ(r.cycle[c].end_s, 13.0 + 8.0 * c);
    EXPECT_NEAR(r.cycle[c].max_rad[kRoll] / util::kRadPerDeg, 2.0, 1e-12) << c;
    EXPECT_NEAR(r.cycle[c].min_rad[kRoll] / util::kRadPerDeg, -2.0, 1e-12) << c;
    EXPECT_NEAR(r.cycle[c].max_rad[kPitch] / util::kRadPerDeg, 3.0, 1e-12) << c;
    EXPECT_NEAR(r.cycle[c].min_rad[kPitch] / util::kRadPerDeg, -3.0, 1e-12) << c;
  }
  EXPECT_NEAR(r.axes[kRoll].mean_p2p_rad() / util::kRadPerDeg, 4.0, 1e-12);
  EXPECT_NEAR(r.axes[kPitch].mean_p2p_rad() / util::kRadPerDeg, 6.0, 1e-12);
  // CycleOf: [start, end): the 13.0 s sample (index 104) opens cycle 1, the
  // 29.0 s sample (232) is outside the cycles.
  EXPECT_EQ(r.CycleOf(40), 0);
  EXPECT_EQ(r.CycleOf(103), 0);
  EXPECT_EQ(r.CycleOf(104), 1);
  EXPECT_EQ(r.CycleOf(231), 2);
  EXPECT_EQ(r.CycleOf(232), -1);
  EXPECT_EQ(r.CycleOf(39), -1);
}

TEST(AttitudeSynthetic, RestWindowAndCyclesOnTheBoundaryGivenPeriod) {
  AttitudeOptions o;
  o.sample_rate_hz = 8.0;
  o.period_s = 8.0;
  auto r = AnalyseAttitude(BoundaryLog(), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectBoundaryResult(*r);
}

// The same log with the period detected: the ACF over the 5-29 s segment peaks
// at lag 64 = exactly 8 s (unbiased ACF of a sampled sine; the one spike sample
// lowers other lags as much as this one), inside the [6, 10] s window.
TEST(AttitudeSynthetic, RestWindowAndCyclesOnTheBoundaryDetectedPeriod) {
  AttitudeOptions o;
  o.sample_rate_hz = 8.0;
  auto r = AnalyseAttitude(BoundaryLog(), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->period_detected);
  EXPECT_EQ(r->period_s, 8.0);
  ExpectBoundaryResult(*r);
}

// DetectPeriod's window is inclusive of lags ceil(min / dt) .. floor(max / dt)
// and a maximum on either end is an error: a sine of period 6.25 s (lag 50) is
// found with the window [6, 10] s (lags 48-80) and [6.125, 10] s (49-80), and is
// an edge maximum with [6.25, 10] s (lag 50 is the window's first lag).
TEST(AttitudeSynthetic, DetectPeriodWindowEdges) {
  std::array<std::vector<double>, 3> seg;
  for (int i = 0; i < 400; ++i)
    for (int a = 0; a < 3; ++a) seg[a].push_back(std::sin(2 * util::kPi * (i / 50.0) + a));
  for (double lo : {6.0, 6.125}) {
    auto p = DetectPeriod(seg, 0.125, lo, 10.0);
    ASSERT_TRUE(p.ok()) << lo << " " << p.status().ToString();
    EXPECT_EQ(*p, 6.25) << lo;
  }
  EXPECT_FALSE(DetectPeriod(seg, 0.125, 6.25, 10.0).ok());
  // Upper edge: period 10 s (lag 80) with max 10 s is an edge maximum; with 10.125 s it is found.
  std::array<std::vector<double>, 3> slow;
  for (int i = 0; i < 400; ++i)
    for (int a = 0; a < 3; ++a) slow[a].push_back(std::sin(2 * util::kPi * (i / 80.0) + a));
  EXPECT_FALSE(DetectPeriod(slow, 0.125, 6.0, 10.0).ok());
  auto q = DetectPeriod(slow, 0.125, 6.0, 10.125);
  ASSERT_TRUE(q.ok()) << q.status().ToString();
  EXPECT_EQ(*q, 10.0);
}

TEST(AttitudeSynthetic, DetachmentSpikeEndsTheSegment) {
  SynthImu s;
  s.spike_at_s = 22.0;  // inside the gait, as in XYZ_no_1.csv at ~33 s
  AttitudeOptions o;
  o.period_s = 8.0;
  auto r = AnalyseAttitude(MakeImuLog(s), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->end_reason, EndReason::kAttitudeLimit);
  EXPECT_NEAR(r->end_s, 22.0, 1e-9);
  EXPECT_EQ(r->cycles, 2);  // floor((22 - 5) / 8)
  EXPECT_FALSE(r->period_detected);
  for (const CycleExtremes& c : r->cycle)
    EXPECT_LT(c.max_rad[kPitch] / util::kRadPerDeg, s.b_deg + kTolDeg);
  // A spike later than the last complete cycle does not change the statistics' count.
  o.attitude_limit_rad = 30 * util::kRadPerDeg;  // the 18 deg spike no longer counts as detachment
  auto r2 = AnalyseAttitude(MakeImuLog(s), o);
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(r2->end_reason, EndReason::kGyroQuiet);
  EXPECT_EQ(r2->cycles, 3);
  EXPECT_GT(r2->cycle[2].max_rad[kPitch] / util::kRadPerDeg,
            15.0);  // the spike is inside cycle 2 now
}

TEST(AttitudeSynthetic, RestExclusionAndThresholdsAreOptions) {
  SynthImu s;
  ImuLog log = MakeImuLog(s);
  // Tilt the last 0.4 s before onset: excluded by the default 0.5 s, included with 0.
  for (std::size_t i = 0; i < log.time_s.size(); ++i)
    if (log.time_s[i] >= s.rest_s - 0.4 - 1e-9 && log.time_s[i] < s.rest_s - 1e-9)
      log.angle_rad[kRoll][i] += 5 * util::kRadPerDeg;
  AttitudeOptions o;
  o.period_s = 8.0;
  auto r = AnalyseAttitude(log, o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->rest_rad[kRoll] / util::kRadPerDeg, s.r0_deg, 1e-9);
  o.rest_exclude_s = 0;
  auto r0 = AnalyseAttitude(log, o);
  ASSERT_TRUE(r0.ok());
  EXPECT_NEAR(r0->rest_rad[kRoll] / util::kRadPerDeg, s.r0_deg + 5.0 * 40.0 / 500.0, 1e-6);
  // A gyro threshold above the gait's 20+-3 deg/s finds no onset.
  o.gyro_threshold_rad_s = 40 * util::kRadPerDeg;
  auto none = AnalyseAttitude(log, o);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("no gait onset"), std::string::npos);
}

TEST(AttitudeSynthetic, ShortGaitAndEdgeCasesAreErrors) {
  SynthImu s;
  s.gait_s = 6.0;  // shorter than one period
  AttitudeOptions o;
  o.period_s = 8.0;
  auto r = AnalyseAttitude(MakeImuLog(s), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("shorter than one period"), std::string::npos);
  o.period_s = 0;  // detection needs a segment longer than the 10 s search window
  auto d = AnalyseAttitude(MakeImuLog(s), o);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("--period"), std::string::npos);
  SynthImu w;
  w.rest_s = 0.3;  // no rest samples before onset - 0.5 s
  o.period_s = 8.0;
  auto nr = AnalyseAttitude(MakeImuLog(w), o);
  ASSERT_TRUE(nr.ok());
  ASSERT_EQ(nr->warnings.size(), 1u);
  EXPECT_DOUBLE_EQ(nr->rest_rad[kRoll], 0.0);
  AttitudeOptions bad;
  bad.period_min_s = 12;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(AttitudeSynthetic, PeriodDetectionAcrossPeriods) {
  for (double T : {6.5, 7.3, 8.04, 9.5}) {
    SynthImu s;
    s.period_s = T;
    s.gait_s = 40;
    auto r = AnalyseAttitude(MakeImuLog(s), AttitudeOptions{});
    ASSERT_TRUE(r.ok()) << T;
    // Partial cycles and the linear detrend move the ACF peak by up to 2 grid steps.
    EXPECT_NEAR(r->period_s, T, 0.025) << T;
  }
}

TEST(AttitudeSynthetic, IrregularSamplingIsResampled) {
  SynthImu s;
  ImuLog log = MakeImuLog(s);
  // Drop every 7th sample and a 0.2 s gap, as the PC-stamped logs have.
  ImuLog g = log;
  for (auto* v : {&g.time_s, &g.angle_rad[0], &g.angle_rad[1], &g.angle_rad[2], &g.gyro_rad_s[0],
                  &g.gyro_rad_s[1], &g.gyro_rad_s[2]})
    v->clear();
  for (std::size_t i = 0; i < log.time_s.size(); ++i) {
    if (i % 7 == 3 || (log.time_s[i] > 12.0 && log.time_s[i] < 12.2)) continue;
    g.time_s.push_back(log.time_s[i]);
    for (int a = 0; a < 3; ++a) {
      g.angle_rad[a].push_back(log.angle_rad[a][i]);
      g.gyro_rad_s[a].push_back(log.gyro_rad_s[a][i]);
    }
  }
  auto r = AnalyseAttitude(g, AttitudeOptions{});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->grid.n, log.time_s.size());
  EXPECT_EQ(r->cycles, 3);
  EXPECT_NEAR(r->axes[kRoll].mean_p2p_rad() / util::kRadPerDeg, 2 * s.a_deg, 0.05);
  EXPECT_NEAR(r->axes[kPitch].mean_p2p_rad() / util::kRadPerDeg, 2 * s.b_deg, 0.05);
}

TEST(Signal, HelpersMatchHandValues) {
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4, 5}, 50), 3.0);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 25), 1.75);  // numpy: 1.75
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 100), 4.0);
  const Line l = FitLine(std::vector<double>{0, 1, 2, 3}, std::vector<double>{1, 3, 5, 7});
  EXPECT_NEAR(l.slope, 2.0, 1e-12);
  EXPECT_NEAR(l.intercept, 1.0, 1e-12);
  UniformGrid g = MakeGrid({0.0, 0.05, 0.1}, 0.01);
  EXPECT_EQ(g.n, 11u);
  auto v = ResampleLinear({0.0, 0.05, 0.1}, {0.0, 5.0, 0.0}, g);
  EXPECT_NEAR(v[3], 3.0, 1e-12);
  EXPECT_NEAR(v[7], 3.0, 1e-12);
  auto r = Autocorrelation({1, -1, 1, -1}, 1, 2);
  EXPECT_NEAR(r[0], -1.0, 1e-12);
  EXPECT_NEAR(r[1], 1.0, 1e-12);
}

}  // namespace
}  // namespace fgc::analysis
