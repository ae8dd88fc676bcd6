// Benchmarks of the FGC hot paths. Run:
//   bench_fgc --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "fgc/compensator.h"
#include "fgc/force_distribution.h"
#include "fgc/gait.h"
#include "fgc/model/robot_model.h"

using namespace fgc;

namespace {
const model::RobotModel& Robot() {
  static const model::RobotModel r =
      util::ValueOrThrow(model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml"));
  return r;
}
const Gait& TheGait() {
  static const Gait g = [] {
    std::vector<std::string> names;
    for (const auto& l : Robot().legs) names.push_back(l.name);
    return util::ValueOrThrow(Gait::Create(GaitOptions{}, names, NominalFeet(Robot())));
  }();
  return g;
}
}  // namespace

// Force distribution with all four feet in stance: 12 variables, including
// the assembly of H, g and the feasibility certificate; cold or warm start.
static void ForceQp12(benchmark::State& state, bool warm) {
  ForceDistributionOptions o;
  o.warm_start = warm;
  ForceDistributor dist(Robot(), o);
  LegVectors feet = ZeroLegVectors(), f;
  TheGait().Feet(1.75, &feet);
  const StanceSet all = StanceSet::All(4);
  for (auto _ : state) {
    ForceDistributionSummary s = dist.Solve(all, feet, &f);
    benchmark::DoNotOptimize(s.wrench_residual_norm);
  }
}
static void BM_ForceQp12(benchmark::State& state) { ForceQp12(state, false); }
static void BM_ForceQp12Warm(benchmark::State& state) { ForceQp12(state, true); }
BENCHMARK(BM_ForceQp12Warm);
BENCHMARK(BM_ForceQp12);

// Bare 12-variable box QP solve (the solver alone, no problem assembly).
static void BM_BoxQpSolve12(benchmark::State& state) {
  ForceDistributor dist(Robot());
  LegVectors feet = ZeroLegVectors(), f;
  TheGait().Feet(1.75, &feet);
  // Assemble once through the distributor's own formulas.
  Eigen::Matrix<double, 6, 12> A = Eigen::Matrix<double, 6, 12>::Zero();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = feet[i];
    A.block<3, 3>(0, 3 * i).setIdentity();
    A.block<3, 3>(3, 3 * i) << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  }
  Eigen::Matrix<double, 6, 1> Fc;
  Fc << dist.weight_N(), Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 12, 12> H =
      2.0 * (500.0 * A.transpose() * A + Eigen::Matrix<double, 12, 12>::Identity());
  Eigen::Matrix<double, 12, 1> g = 2.0 * 500.0 * A.transpose() * Fc;
  Eigen::Matrix<double, 12, 1> lo = Eigen::Matrix<double, 12, 1>::Constant(-5.0),
                               hi = Eigen::Matrix<double, 12, 1>::Constant(5.0);
  BoxQpSolver solver;
  QpVector x;
  for (auto _ : state) {
    x.resize(0);  // cold
    BoxQpSummary s = solver.Solve(H, g, lo, hi, &x);
    benchmark::DoNotOptimize(s.objective);
  }
}
BENCHMARK(BM_BoxQpSolve12);

// One full-robot online update, warm-started from the previous tick (20 Hz gait).
static void BM_OnlineUpdateWarm(benchmark::State& state) {
  OnlineCompensator comp(Robot());
  LegVectors feet = ZeroLegVectors();
  int tick = 0;
  long iterations = 0;
  for (auto _ : state) {
    const double t = (tick++ % 160) * 0.05;
    TheGait().Feet(t, &feet);
    CompensatorSummary s = comp.Update(TheGait().Stance(t), feet);
    iterations += s.statics_iterations;
    benchmark::DoNotOptimize(s.statics_iterations);
  }
  // Newton iterations summed over the stance legs, per update.
  state.counters["iterations"] = tick > 0 ? double(iterations) / tick : 0.0;
}
BENCHMARK(BM_OnlineUpdateWarm);

// Same update from a cold start every time (no QP / statics / IK warm start).
static void BM_OnlineUpdateCold(benchmark::State& state) {
  OnlineCompensator comp(Robot());
  LegVectors feet = ZeroLegVectors();
  int tick = 0;
  long iterations = 0;
  for (auto _ : state) {
    const double t = (tick++ % 160) * 0.05;
    TheGait().Feet(t, &feet);
    state.PauseTiming();
    comp.Reset();
    state.ResumeTiming();
    CompensatorSummary s = comp.Update(TheGait().Stance(t), feet);
    iterations += s.statics_iterations;
    benchmark::DoNotOptimize(s.statics_iterations);
  }
  // Newton iterations summed over the stance legs, per update.
  state.counters["iterations"] = tick > 0 ? double(iterations) / tick : 0.0;
}
BENCHMARK(BM_OnlineUpdateCold);

// The harness's share of the cold number: PauseTiming/ResumeTiming around nothing (both read
// the CPU clock, a system call on this VM; part of that lands inside the timed region).
static void BM_OnlineUpdateColdPauseOverhead(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    state.ResumeTiming();
  }
}
BENCHMARK(BM_OnlineUpdateColdPauseOverhead);

// Cold without the harness in the timed region: Reset() + Update() timed together, so this is an
// upper bound of a cold update (Reset's own cost, BM_OnlineReset, is included).
static void BM_OnlineUpdateColdNoPause(benchmark::State& state) {
  OnlineCompensator comp(Robot());
  LegVectors feet = ZeroLegVectors();
  int tick = 0;
  for (auto _ : state) {
    const double t = (tick++ % 160) * 0.05;
    TheGait().Feet(t, &feet);
    comp.Reset();
    CompensatorSummary s = comp.Update(TheGait().Stance(t), feet);
    benchmark::DoNotOptimize(s.statics_iterations);
  }
}
BENCHMARK(BM_OnlineUpdateColdNoPause);

// Reset() alone (what BM_OnlineUpdateColdNoPause adds to a cold update).
static void BM_OnlineReset(benchmark::State& state) {
  OnlineCompensator comp(Robot());
  for (auto _ : state) {
    comp.Reset();
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_OnlineReset);

BENCHMARK_MAIN();
