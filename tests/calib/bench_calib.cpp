// Benchmarks of the calib module (built, not run by ctest):
//  BM_Fit30Cases      -- Identify() on a 30-case simulated experiment (target <= 1 s).
//  BM_MonteCarloDemo  -- 20 repeats of the video chain with fresh noise seeds;
//                        counters: coverage of the 95 % intervals over
//                        parameter-runs (target >= 0.90), worst |error| %,
//                        worst compensation difference (mm).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "calib/bench_prediction.h"
#include "calib/demo.h"
#include "calib/identify.h"

namespace fgc::calib {
namespace {

model::RobotModel Ef1() {
  return util::ValueOrThrow(model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml"));
}

void BM_Fit30Cases(benchmark::State& state) {
  const model::RobotModel truth = Ef1();
  model::RobotModel start = truth;
  for (auto& leg : start.legs)
    for (auto& l : leg.links) l.k_x_N_per_m = l.k_z_N_per_m = 500.0;
  Experiment ex;
  ex.default_sigma_mm = 0.02;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.02e-3);
  for (int k = 0; k < 30; ++k) {
    BenchCase c;
    c.name = "c" + std::to_string(k);
    c.leg = "LF";
    c.leg_index = 0;
    c.q_cmd_rad = Eigen::Vector3d(0.35 * std::sin(1.3 * k), 0.4 * std::cos(0.7 * k + 0.3),
                                  0.45 * std::sin(0.9 * k + 1.0));
    c.force_N = ((k / 3) % 2 ? -1.0 : 1.0) * Eigen::Vector3d::Unit(k % 3);
    c.measured_displacement_m = util::ValueOrThrow(PredictBenchCase(truth, c)).displacement_m +
                                Eigen::Vector3d(n(rng), n(rng), n(rng));
    c.has_measurement = true;
    ex.cases.push_back(c);
  }
  int iterations = 0;
  for (auto _ : state) {
    IdentifyResult r = util::ValueOrThrow(Identify(start, ex));
    iterations = r.summary.iterations;
    benchmark::DoNotOptimize(r.parameters.data());
  }
  state.counters["lm_iterations"] = iterations;
}
BENCHMARK(BM_Fit30Cases)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_MonteCarloDemo(benchmark::State& state) {
  const int repeats = static_cast<int>(state.range(0));
  int covered = 0, total = 0;
  double worst_err = 0, worst_comp = 0;
  for (auto _ : state) {
    for (int r = 0; r < repeats; ++r) {
      DemoOptions o;
      o.truth_robot_path = std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml";
      o.out_dir =
          (std::filesystem::temp_directory_path() / ("fgc_mc_" + std::to_string(r))).string();
      o.video.render.seed = 1000 + 7919 * r;
      o.video.progress = false;
      DemoSummary s = util::ValueOrThrow(RunDemo(o));
      for (const auto& [name, in] : s.truth_in_ci95) {
        ++total;
        covered += in ? 1 : 0;
      }
      worst_err = std::max(worst_err, s.max_abs_error_pct);
      worst_comp = std::max(worst_comp, s.compensation_max_diff_mm);
      std::cerr << "repeat " << r << ": max |error| " << s.max_abs_error_pct << " %, comp diff "
                << s.compensation_max_diff_mm << " mm, covered " << covered << "/" << total << "\n";
      std::filesystem::remove_all(o.out_dir);
    }
  }
  state.counters["coverage"] = total ? static_cast<double>(covered) / total : 0.0;
  state.counters["parameter_runs"] = total;
  state.counters["worst_abs_error_pct"] = worst_err;
  state.counters["worst_compensation_diff_mm"] = worst_comp;
}
BENCHMARK(BM_MonteCarloDemo)->Arg(20)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace fgc::calib

BENCHMARK_MAIN();
