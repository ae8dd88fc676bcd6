// Phase folding (fgc/analysis/phase_attitude.h) on synthetic logs with known onset,
// period and waveform (tests/analysis/synthetic.h): roll = r0 + A sin(2 pi phi) during
// the gait, so the rest-zeroed bin mean is the box average of A sin over the bin's
// sample window, in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fgc/analysis/attitude.h"
#include "fgc/analysis/phase_attitude.h"
#include "fgc/util/units.h"
#include "tests/analysis/synthetic.h"

namespace fgc::analysis {
namespace {

using testing::MakeImuLog;
using testing::SynthImu;

// Box average of A sin(2 pi t / T) over [a, b] (closed form).
double SinMean(double A, double T, double a, double b) {
  const double w = 2 * util::kPi / T;
  return A * (std::cos(w * a) - std::cos(w * b)) / (w * (b - a));
}

AttitudeSummary Analyse(const ImuLog& log, double period_s = 8.0, bool zero_rest = true) {
  AttitudeOptions o;
  o.period_s = period_s;
  o.zero_rest = zero_rest;
  return util::ValueOrThrow(AnalyseAttitude(log, o));
}

TEST(PhaseAttitude, FoldsKnownWaveformWithOnsetAndPeriod) {
  SynthImu s;  // onset 5 s, T 8 s, 30 s of gait: 3 cycles
  const AttitudeSummary a = Analyse(MakeImuLog(s));
  PhaseFoldOptions o;
  o.bins = 64;
  auto f = FoldAttitude(a, o);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_NEAR(f->onset_s, s.Onset(), 1e-9);
  EXPECT_DOUBLE_EQ(f->period_s, 8.0);
  EXPECT_EQ(f->cycles, 3);
  ASSERT_EQ(f->bins.size(), 64u);
  EXPECT_NEAR(f->bin_width_s(), 0.125, 1e-12);
  EXPECT_NEAR(f->cycles_centre_s, 5.0 + 12.0, 1e-9);
  int samples = 0;
  for (std::size_t b = 0; b < f->bins.size(); ++b) {
    const PhaseBin& pb = f->bins[b];
    samples += pb.samples;
    EXPECT_EQ(pb.cycles, 3);
    EXPECT_NEAR(pb.start_s, 0.125 * b, 1e-12);
    // The sample window is the bin to within half a sample at each end.
    EXPECT_NEAR(pb.window_start_s, pb.start_s, 0.5 * s.dt_s + 1e-9);
    EXPECT_NEAR(pb.window_end_s, pb.end_s, 0.5 * s.dt_s + 1e-9);
    // Roll: rest-zeroed box average of A sin over the window (midpoint rule: A w^2 dt^2 / 24).
    EXPECT_NEAR(pb.mean_rad[kRoll] / util::kRadPerDeg,
                SinMean(s.a_deg, 8.0, pb.window_start_s, pb.window_end_s), 2e-5)
        << "bin " << b;
    // Pitch: B cos(4 pi phi), half-period sine shifted by T/8.
    const double w = 4 * util::kPi / 8.0;
    const double pitch = s.b_deg *
                         (std::sin(w * pb.window_end_s) - std::sin(w * pb.window_start_s)) /
                         (w * (pb.window_end_s - pb.window_start_s));
    EXPECT_NEAR(pb.mean_rad[kPitch] / util::kRadPerDeg, pitch, 5e-5)
        << "bin " << b;  // B w^2 dt^2 / 24 = 3e-5
    // Identical cycles (T = 800 samples): no cycle-to-cycle scatter, sigma = the floor.
    EXPECT_NEAR(pb.sem_rad[kRoll], 0.0, 1e-12);
    EXPECT_NEAR(pb.sigma_rad[kRoll], o.sigma_floor_rad, 1e-12);
    // Spread: the waveform's variation within the bin only (small, > 0 where it is steep).
    EXPECT_LT(pb.spread_rad[kRoll] / util::kRadPerDeg, 0.2);
    // Drift regressor: mean of t - centre over the bin's samples; cycles symmetric about the
    // centre.
    EXPECT_NEAR(pb.mean_time_s, pb.centre_s() - 4.0 + 0.0, 0.01);
  }
  EXPECT_EQ(samples, 3 * 800);
}

TEST(PhaseAttitude, RestZeroingCanBeOff) {
  SynthImu s;
  const AttitudeSummary a = Analyse(MakeImuLog(s), 8.0, /*zero_rest=*/false);
  auto f = FoldAttitude(a);
  ASSERT_TRUE(f.ok());
  for (const PhaseBin& pb : f->bins)
    EXPECT_NEAR(pb.mean_rad[kRoll] / util::kRadPerDeg,
                s.r0_deg + SinMean(s.a_deg, 8.0, pb.window_start_s, pb.window_end_s), 2e-5);
}

TEST(PhaseAttitude, NoiseGivesTheExpectedBinSigma) {
  SynthImu s;
  s.gait_s = 8.0 * 8 + 1.0;  // 8 cycles
  ImuLog log = MakeImuLog(s);
  std::mt19937 rng(7);
  const double sigma_deg = 0.3;
  std::normal_distribution<double> n(0.0, sigma_deg * util::kRadPerDeg);
  for (double& v : log.angle_rad[kRoll]) v += n(rng);
  const AttitudeSummary a = Analyse(log);
  PhaseFoldOptions o;
  o.bins = 32;  // 25 samples per bin and cycle
  auto f = FoldAttitude(a, o);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->cycles, 8);
  // sem of a bin mean = sigma / sqrt(25 samples x 8 cycles); the rest mean adds no scatter
  // between cycles (one offset for all).
  const double expect = sigma_deg / std::sqrt(25.0 * 8.0);
  EXPECT_NEAR(f->pooled_sem_rad[kRoll] / util::kRadPerDeg, expect, 0.15 * expect);
  double spread = 0;
  for (const PhaseBin& pb : f->bins) {
    spread += pb.spread_rad[kRoll] / util::kRadPerDeg / f->bins.size();
    EXPECT_GT(pb.sigma_rad[kRoll], o.sigma_floor_rad);
    // Shrinkage keeps every bin's sigma within a factor ~2 of the pooled value.
    EXPECT_LT(pb.sigma_rad[kRoll], 2.0 * f->pooled_sem_rad[kRoll] + o.sigma_floor_rad);
  }
  EXPECT_NEAR(spread, sigma_deg, 0.1);  // per-phase spread of the samples ~ the noise
}

TEST(PhaseAttitude, TooManyBinsAndBadOptionsAreErrors) {
  SynthImu s;
  const AttitudeSummary a = Analyse(MakeImuLog(s));
  PhaseFoldOptions o;
  o.bins = 2000;  // 4 ms bins at 10 ms sampling
  auto f = FoldAttitude(a, o);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("holds no sample"), std::string::npos)
      << f.status().message();
  o.bins = 2;
  EXPECT_NE(FoldAttitude(a, o).status().message().find("bins:"), std::string::npos);
  o = PhaseFoldOptions{};
  o.prior_dof = -1;
  EXPECT_NE(FoldAttitude(a, o).status().message().find("prior_dof"), std::string::npos);
}

TEST(PhaseAttitude, CsvAndJsonCarryEveryBin) {
  SynthImu s;
  const AttitudeSummary a = Analyse(MakeImuLog(s));
  PhaseFoldOptions o;
  o.bins = 16;
  const PhaseAttitude f = util::ValueOrThrow(FoldAttitude(a, o));
  const std::string csv = PhaseAttitudeCsv({"x.csv"}, {&f});
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
  EXPECT_EQ(
      csv.rfind("file,bin,phase_start_s,phase_end_s,phase_centre_s,samples,cycles,roll_mean_deg",
                0),
      0u);
  const nlohmann::json j = PhaseAttitudeJson(f);
  EXPECT_EQ(j["bins"].size(), 16u);
  EXPECT_EQ(j["cycles"], 3);
  EXPECT_NEAR(j["bin_width_s"].get<double>(), 0.5, 1e-12);
}

}  // namespace
}  // namespace fgc::analysis
