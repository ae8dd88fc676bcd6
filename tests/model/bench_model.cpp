// Benchmarks of the model (not run by ctest):
//   build/bin/bench_model --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// EF-I, leg RF, nominal target (0.115, -0.090, -0.030) m, F = (0, 0, -2.3608) N (the
// worked example). "allocs" counts heap allocations per solve (operator new).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "fgc/model/leg_kinematics.h"
#include "fgc/model/leg_statics.h"
#include "fgc/model/robot_sag.h"

namespace {
std::atomic<long> g_allocs{0};
}
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // malloc-backed operator new
void* operator new(std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace fgc::model {
namespace {

const RobotModel& Ef1() {
  static const RobotModel r =
      LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml").value();
  return r;
}
const Eigen::Vector3d kTarget(0.115, -0.090, -0.030);
const Eigen::Vector3d kForce(0, 0, -2.3608);

void SetAllocCounter(benchmark::State& state, long allocs) {
  state.counters["allocs"] =
      benchmark::Counter(static_cast<double>(allocs), benchmark::Counter::kAvgIterations);
}

// One inverse solve from a cold start (closed-form rigid IK, zero deflection).
void BM_LegInverseCold(benchmark::State& state) {
  LegStaticsSolver solver(Ef1(), 1);
  LegState st;
  LegStaticsSummary s;
  const long a0 = g_allocs.load();
  for (auto _ : state) {
    st.deflection_m.resize(0);  // force a cold start, keep the (fixed-capacity) storage
    s = solver.SolveInverse(kTarget, kForce, &st);
    benchmark::DoNotOptimize(st.q_cmd_rad.data());
  }
  SetAllocCounter(state, g_allocs.load() - a0);
  state.counters["iterations"] = s.iterations;
  if (!s.converged) state.SkipWithError("did not converge");
}
BENCHMARK(BM_LegInverseCold);

// Online use: warm start from the previous tick's solution, target moving 0.3 mm per solve.
void BM_LegInverseWarm(benchmark::State& state) {
  LegStaticsSolver solver(Ef1(), 1);
  LegState st;
  solver.SolveInverse(kTarget, kForce, &st);
  LegStaticsSummary s;
  int k = 0;
  const long a0 = g_allocs.load();
  for (auto _ : state) {
    const Eigen::Vector3d t = kTarget + Eigen::Vector3d((k++ % 2) * 3e-4, 0, 0);
    s = solver.SolveInverse(t, kForce, &st);
    benchmark::DoNotOptimize(st.q_cmd_rad.data());
  }
  SetAllocCounter(state, g_allocs.load() - a0);
  state.counters["iterations"] = s.iterations;
  if (!s.converged) state.SkipWithError("did not converge");
}
BENCHMARK(BM_LegInverseWarm);

void BM_LegForward(benchmark::State& state) {
  LegStaticsSolver solver(Ef1(), 1);
  LegState st;
  solver.SolveInverse(kTarget, kForce, &st);
  const Eigen::VectorXd q_cmd = st.q_cmd_rad;
  LegStaticsSummary s;
  const long a0 = g_allocs.load();
  for (auto _ : state) {
    st.deflection_m.resize(0);  // cold start: zero deflection, q_actual = q_cmd
    s = solver.SolveForward(q_cmd, kForce, &st);
    benchmark::DoNotOptimize(st.body_p_foot_m.data());
  }
  SetAllocCounter(state, g_allocs.load() - a0);
  state.counters["iterations"] = s.iterations;
  if (!s.converged) state.SkipWithError("did not converge");
}
BENCHMARK(BM_LegForward);

void BM_LegFootForce(benchmark::State& state) {
  LegStaticsSolver solver(Ef1(), 1);
  LegState st;
  solver.SolveInverse(kTarget, kForce, &st);
  const Eigen::VectorXd q_cmd = st.q_cmd_rad;
  LegStaticsSummary s;
  const long a0 = g_allocs.load();
  for (auto _ : state) {
    st.deflection_m.resize(0);  // cold start: F = 0
    s = solver.SolveFootForce(q_cmd, kTarget, &st);
    benchmark::DoNotOptimize(st.force_N.data());
  }
  SetAllocCounter(state, g_allocs.load() - a0);
  state.counters["iterations"] = s.iterations;
  if (!s.converged) state.SkipWithError("did not converge");
}
BENCHMARK(BM_LegFootForce);

// Foot position, Jacobian and force Hessian of one leg (the Newton building block).
void BM_LegDerivatives(benchmark::State& state) {
  const LegModel& leg = Ef1().legs[1];
  const double q[3] = {0.27, 0.02, 0.14}, w[6] = {3e-3, -5e-3, 6e-3, 1e-3, 2e-3, -4e-4};
  LegDerivatives d;
  for (auto _ : state) {
    ComputeLegDerivatives(leg, Ef1().bending, q, w, &kForce, &d);
    benchmark::DoNotOptimize(d.H.data());
  }
}
BENCHMARK(BM_LegDerivatives);

// Whole-robot sag on the ceiling, LF swinging (RF, LH, RH stance), nominal commands.
void BM_Sag(benchmark::State& state) {
  SagProblem p;
  for (const LegModel& leg : Ef1().legs) p.q_cmd_rad.push_back(leg.q_nominal_rad);
  p.stance = {false, true, true, true};
  int iterations = 0;
  for (auto _ : state) {
    auto r = SolveSag(Ef1(), p);
    if (!r.ok()) {
      state.SkipWithError("sag failed");
      break;
    }
    iterations = r->iterations;
    benchmark::DoNotOptimize(r->rpy_rad.data());
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_Sag)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace fgc::model

BENCHMARK_MAIN();
