// Speed of the attitude analysis: a 100 s synthetic log at 100 Hz (issue 6: "well
// under a second"), with period detection, and reading + analysing the real 71 s log.
#include <benchmark/benchmark.h>

#include "fgc/analysis/attitude.h"
#include "fgc/analysis/displacement.h"
#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/track.h"
#include "tests/analysis/synthetic.h"

namespace an = fgc::analysis;

static void BM_Attitude100s(benchmark::State& state) {
  an::testing::SynthImu s;
  s.gait_s = 92.0;  // 5 s rest + 92 s gait + 3 s = 100 s
  const an::ImuLog log = an::testing::MakeImuLog(s);
  for (auto _ : state) {
    auto r = an::AnalyseAttitude(log, an::AttitudeOptions{});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Attitude100s)->Unit(benchmark::kMillisecond);

static void BM_ParseAndAnalyse100sWitMotionText(benchmark::State& state) {
  an::testing::SynthImu s;
  s.gait_s = 92.0;
  const std::string text = an::testing::MakeWitMotionEnglish(an::testing::MakeImuLog(s), 3600.0);
  for (auto _ : state) {
    auto log = an::ParseImuLogText(text, "bench.csv");
    auto r = an::AnalyseAttitude(*log, an::AttitudeOptions{});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ParseAndAnalyse100sWitMotionText)->Unit(benchmark::kMillisecond);

static void BM_RealFgcLog(benchmark::State& state) {
  const std::string path = std::string(FGC_TEST_DATA_DIR) + "/samples/imu/XYZ_forwardNew_2.csv";
  for (auto _ : state) {
    auto log = an::ReadImuLog(path);
    auto r = an::AnalyseAttitude(*log, an::AttitudeOptions{});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_RealFgcLog)->Unit(benchmark::kMillisecond);

static void BM_RealFgcTrack(benchmark::State& state) {
  const std::string path = std::string(FGC_TEST_DATA_DIR) + "/samples/dltdv/data_10xypts.csv";
  an::TrackReadOptions o;
  o.fps = 60;
  for (auto _ : state) {
    auto t = an::ReadTrack(path, o);
    auto r = an::AnalyseDisplacement(*t, an::DisplacementOptions{});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_RealFgcTrack)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
