// The analysis on the real sample logs (data/samples, the paper's published data),
// compared with an independent numpy implementation of the same method:
// tests/analysis/reference/reference_analysis.py -> reference.json (see README.md there).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "fgc/analysis/attitude.h"
#include "fgc/analysis/displacement.h"
#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/track.h"
#include "fgc/util/units.h"

namespace fgc::analysis {
namespace {

using nlohmann::json;

const json& Reference() {
  static const json ref = [] {
    std::ifstream f(std::string(FGC_SOURCE_DIR) + "/tests/analysis/reference/reference.json");
    return json::parse(f);
  }();
  return ref;
}

std::string Sample(const std::string& rel) {
  return std::string(FGC_TEST_DATA_DIR) + "/samples/" + rel;
}

// Same grid, same interpolation: differences are rounding only. 1e-6 deg / 1e-6 mm
// leaves room for summation order without hiding a method difference (a boundary
// sample moved by one grid step changes extremes by ~1e-3 deg).
constexpr double kTolDeg = 1e-6;
constexpr double kTolMm = 1e-6;

class RealImu : public ::testing::TestWithParam<const char*> {};

TEST_P(RealImu, MatchesIndependentReference) {
  const std::string name = GetParam();
  const json& ref = Reference()["attitude"]["files"][name];
  auto log = ReadImuLog(Sample("imu/" + name));
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->layout, ImuLayout::kWitMotionChinese);
  auto r = AnalyseAttitude(*log, AttitudeOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->onset_s, ref["onset_s"].get<double>(), 1e-9);
  EXPECT_NEAR(r->end_s, ref["end_s"].get<double>(), 1e-9);
  EXPECT_EQ(ToString(r->end_reason), ref["end_reason"].get<std::string>());
  EXPECT_NEAR(r->period_s, ref["period_s"].get<double>(), 1e-9);
  ASSERT_EQ(r->cycles, ref["cycles"].get<int>());
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(r->rest_rad[a] / util::kRadPerDeg, ref["rest_deg"][a].get<double>(), kTolDeg);
  for (int c = 0; c < r->cycles; ++c)
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(r->cycle[c].max_rad[a] / util::kRadPerDeg,
                  ref["cycle_max_deg"][c][a].get<double>(), kTolDeg)
          << name << " cycle " << c << " " << AxisName(a);
      EXPECT_NEAR(r->cycle[c].min_rad[a] / util::kRadPerDeg,
                  ref["cycle_min_deg"][c][a].get<double>(), kTolDeg)
          << name << " cycle " << c << " " << AxisName(a);
    }
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(r->axes[a].mean_p2p_rad() / util::kRadPerDeg,
                ref[AxisName(a)]["mean_p2p_deg"].get<double>(), kTolDeg);
}

INSTANTIATE_TEST_SUITE_P(Samples, RealImu,
                         ::testing::Values("XYZ_forwardNew_2.csv", "XYZ_no_1.csv"));

TEST(RealImu, DetachmentAndGroupRatios) {
  auto fgc = AnalyseAttitude(ReadImuLog(Sample("imu/XYZ_forwardNew_2.csv")).value(), {});
  auto no = AnalyseAttitude(ReadImuLog(Sample("imu/XYZ_no_1.csv")).value(), {});
  ASSERT_TRUE(fgc.ok() && no.ok());
  // The data README: transient at ~33 s in XYZ_no_1.csv must end the gait segment.
  EXPECT_EQ(no->end_reason, EndReason::kAttitudeLimit);
  EXPECT_NEAR(no->end_s, 33.0, 0.1);
  const auto f = PoolCycles({&*fgc}), n = PoolCycles({&*no});
  const json& ratios = Reference()["attitude"]["ratios"];
  EXPECT_NEAR(n[kRoll].mean_p2p_rad() / f[kRoll].mean_p2p_rad(), ratios["roll_p2p"].get<double>(),
              1e-6);
  EXPECT_NEAR(n[kPitch].mean_p2p_rad() / f[kPitch].mean_p2p_rad(),
              ratios["pitch_p2p"].get<double>(), 1e-6);
  EXPECT_NEAR(n[kYaw].mean_p2p_rad() / f[kYaw].mean_p2p_rad(), ratios["yaw_p2p"].get<double>(),
              1e-6);
  EXPECT_NEAR(n[kRoll].mean_max_rad / f[kRoll].mean_max_rad, ratios["roll_max"].get<double>(),
              1e-6);
  EXPECT_NEAR(n[kPitch].mean_max_rad / f[kPitch].mean_max_rad, ratios["pitch_max"].get<double>(),
              1e-6);
  // What the data says (README): FGC cuts roll and pitch p2p by > 2x, yaw is not reduced.
  EXPECT_GT(ratios["roll_p2p"].get<double>(), 2.0);
  EXPECT_GT(ratios["pitch_p2p"].get<double>(), 2.0);
  EXPECT_LT(ratios["yaw_p2p"].get<double>(), 1.2);
}

class RealTrack : public ::testing::TestWithParam<const char*> {};

TEST_P(RealTrack, MatchesIndependentReference) {
  const std::string name = GetParam();
  const json& ref = Reference()["track"]["files"][name];
  TrackReadOptions o;
  o.fps = 60;
  auto tr = ReadTrack(Sample("dltdv/" + name), o);
  ASSERT_TRUE(tr.ok()) << tr.status().ToString();
  auto r = AnalyseDisplacement(*tr, DisplacementOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->valid_frames, ref["valid_frames"].get<int>());
  EXPECT_EQ(r->run_start_frame, ref["run_start_frame"].get<long>());
  EXPECT_EQ(r->cycles, ref["cycles"].get<int>());
  EXPECT_NEAR(r->speed_m_s * 1e3, ref["speed_mm_s"].get<double>(), 1e-9);
  EXPECT_NEAR(r->vertical_spread_m * 1e3, ref["vertical_spread_mm"].get<double>(), kTolMm);
  EXPECT_NEAR(r->vertical_p2p_m * 1e3, ref["vertical_p2p_mm"].get<double>(), kTolMm);
}

INSTANTIATE_TEST_SUITE_P(Samples, RealTrack,
                         ::testing::Values("data_10xypts.csv", "data_03_1xypts.csv"));

}  // namespace
}  // namespace fgc::analysis
