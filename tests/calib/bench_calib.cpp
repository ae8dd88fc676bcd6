// Benchmarks of the calib module (built, not run by ctest):
//  BM_Fit30Cases      -- Identify() on a 30-case simulated experiment (target <= 1 s).
//  BM_MonteCarloDemo  -- 20 repeats of the video chain with fresh noise seeds;
//                        counters: coverage of the 95 % intervals over
//                        parameter-runs (target >= 0.90), worst |error| %,
//                        worst compensation difference (mm).
//  BM_MonteCarloWalk  -- issue 17: synthetic walking logs (EF-I links x0.8/1.25/1.0,
//                        IMU noise 0.2 deg, random mounting offsets/yaw and start
//                        phase, fresh seeds) fitted back with calibrate-walk's fit;
//                        counters: coverage of the 95 % intervals of the fitted
//                        stiffness combinations and of the nuisance parameters,
//                        mean chi2/dof, seconds per fit.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>

#include "fgc/analysis/attitude.h"
#include "fgc/calib/bench_prediction.h"
#include "fgc/calib/demo.h"
#include "fgc/calib/identify.h"
#include "fgc/calib/walk_fit.h"
#include "fgc/compensator.h"
#include "fgc/util/units.h"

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

// Normalised errors z = log(value / truth) / std_log of the fitted parameters:
// rms z ~ 1 when the intervals are right (< 1: too wide, > 1: too narrow).
void AddZ(const IdentifyResult& fit, double* z2_sum, int* n) {
  for (const ParameterEstimate& p : fit.parameters)
    if (!p.fixed && p.truth && p.std_log > 0) {
      const double z = std::log(p.value / *p.truth) / p.std_log;
      *z2_sum += z * z;
      ++*n;
    }
}

void BM_MonteCarloDemo(benchmark::State& state) {
  const int repeats = static_cast<int>(state.range(0));
  int covered = 0, total = 0;
  double worst_err = 0, worst_comp = 0, z2 = 0;
  int nz = 0;
  for (auto _ : state) {
    for (int r = 0; r < repeats; ++r) {
      DemoOptions o;
      o.truth_robot_path = std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml";
      o.out_dir =
          (std::filesystem::temp_directory_path() / ("fgc_mc_" + std::to_string(r))).string();
      o.video.render.seed = 1000 + 7919 * r;
      o.rig_jitter_seed = 1 + r;  // fresh static tag bias per repeat, not only fresh noise
      if (state.range(1) == 1) o.measure_rotation = false;
      if (state.range(1) == 2) o.video.frames_per_segment = 12;
      o.video.progress = false;
      DemoSummary s = util::ValueOrThrow(RunDemo(o));
      for (const auto& [name, in] : s.truth_in_ci95) {
        ++total;
        covered += in ? 1 : 0;
      }
      AddZ(s.fit, &z2, &nz);
      worst_err = std::max(worst_err, s.max_abs_error_pct);
      worst_comp = std::max(worst_comp, s.compensation_max_diff_mm);
      std::cerr << "repeat " << r << ": max |error| " << s.max_abs_error_pct << " %, comp diff "
                << s.compensation_max_diff_mm << " mm, covered " << covered << "/" << total << "\n";
      std::filesystem::remove_all(o.out_dir);
    }
  }
  state.counters["coverage"] = total ? static_cast<double>(covered) / total : 0.0;
  state.counters["parameter_runs"] = total;
  state.counters["rms_z"] = nz ? std::sqrt(z2 / nz) : 0.0;
  state.counters["worst_abs_error_pct"] = worst_err;
  state.counters["worst_compensation_diff_mm"] = worst_comp;
}
BENCHMARK(BM_MonteCarloDemo)
    ->Args({20, 0})
    ->Args({6, 0})
    ->Args({6, 1})
    ->Args({6, 2})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// Issue 11: 20 runs of the soft-servo chain (video -> tracks -> fit of all nine
// parameters from EF-I's file); coverage of the 95 % intervals.
void BM_MonteCarloSoftServoDemo(benchmark::State& state) {
  const int repeats = static_cast<int>(state.range(0));
  int covered = 0, total = 0;
  double worst_err = 0, worst_comp = 0, chi2_sum = 0, z2 = 0;
  int nz = 0;
  std::map<std::string, int> covered_by;
  for (auto _ : state) {
    for (int r = 0; r < repeats; ++r) {
      DemoOptions o = SoftServoDemoOptions(FGC_TEST_DATA_DIR);
      o.out_dir =
          (std::filesystem::temp_directory_path() / ("fgc_mc_soft_" + std::to_string(r))).string();
      o.video.render.seed = 2000 + 7919 * r;
      o.rig_jitter_seed = 101 + r;
      o.video.progress = false;
      DemoSummary s = util::ValueOrThrow(RunDemo(o));
      for (const auto& [name, in] : s.truth_in_ci95) {
        ++total;
        covered += in ? 1 : 0;
        covered_by[name] += in ? 1 : 0;
      }
      chi2_sum += s.fit.fit_quality.chi2_per_dof;
      AddZ(s.fit, &z2, &nz);
      worst_err = std::max(worst_err, s.max_abs_error_pct);
      worst_comp = std::max(worst_comp, s.compensation_max_diff_mm);
      std::cerr << "soft repeat " << r << ": max |error| " << s.max_abs_error_pct
                << " %, comp diff " << s.compensation_max_diff_mm << " mm, chi2/dof "
                << s.fit.fit_quality.chi2_per_dof << ", rotation noise "
                << s.rotation_noise_deg_per_frame << " deg/frame, covered " << covered << "/"
                << total << "\n";
      std::filesystem::remove_all(o.out_dir);
    }
  }
  for (const auto& [name, n] : covered_by)
    std::cerr << "  " << name << ": " << n << "/" << repeats << "\n";
  state.counters["coverage"] = total ? static_cast<double>(covered) / total : 0.0;
  state.counters["parameter_runs"] = total;
  state.counters["rms_z"] = nz ? std::sqrt(z2 / nz) : 0.0;
  state.counters["mean_chi2_per_dof"] = repeats ? chi2_sum / repeats : 0.0;
  state.counters["worst_abs_error_pct"] = worst_err;
  state.counters["worst_compensation_diff_mm"] = worst_comp;
}
BENCHMARK(BM_MonteCarloSoftServoDemo)->Arg(20)->Iterations(1)->Unit(benchmark::kSecond);

// Issue 11: a 40-case soft-servo fit with rotation rows, linear start included,
// from EF-I's file (target < 1 s).
void BM_Fit40CasesSoftServo(benchmark::State& state) {
  const model::RobotModel truth = util::ValueOrThrow(
      model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/soft_servo_example.yaml"));
  const model::RobotModel start =
      util::ValueOrThrow(model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml"));
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  Experiment ex;
  ex.source_path = "bench";
  ex.default_sigma_mm = 0.01;
  ex.default_sigma_deg = 0.02;
  for (int k = 0; k < 40; ++k) {
    BenchCase c;
    c.name = "c" + std::to_string(k);
    c.leg = "LF";
    c.leg_index = 0;
    c.q_cmd_rad = Eigen::Vector3d(0.4 * std::sin(1.3 * k), 0.4 * std::cos(0.7 * k + 0.3),
                                  0.45 * std::sin(0.9 * k + 1.0));
    c.force_N = 0.05 * 9.81 *
                Eigen::Vector3d(std::sin(2.1 * k), std::cos(1.7 * k + 0.4), std::sin(0.9 * k + 2.0))
                    .normalized();
    const BenchPrediction p = util::ValueOrThrow(PredictBenchCase(truth, c));
    c.measured_displacement_m = p.displacement_m + 1e-5 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    c.has_rotation = c.has_measurement = true;
    c.measured_rotation_rad = p.rotation_rad + 3.5e-4 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    ex.cases.push_back(c);
  }
  int iterations = 0, fitted = 0;
  for (auto _ : state) {
    IdentifyResult r = util::ValueOrThrow(Identify(start, ex));
    iterations = r.summary.iterations;
    fitted = 0;
    for (const ParameterEstimate& p : r.parameters) fitted += p.fixed ? 0 : 1;
    benchmark::DoNotOptimize(r.parameters.data());
  }
  state.counters["lm_iterations"] = iterations;
  state.counters["fitted_parameters"] = fitted;
}
BENCHMARK(BM_Fit40CasesSoftServo)->Unit(benchmark::kMillisecond)->Iterations(5);

// Issue 17 item 4: Monte-Carlo coverage of the walking-log fit.
void BM_MonteCarloWalk(benchmark::State& state) {
  const int repeats = static_cast<int>(state.range(0));
  const double deg = util::kRadPerDeg;
  const model::RobotModel start = Ef1();
  model::RobotModel truth = start;
  const double f[3] = {0.8, 1.25, 1.0};
  for (auto& leg : truth.legs)
    for (int k = 0; k < 3; ++k) leg.links[k].k_x_N_per_m *= f[k], leg.links[k].k_z_N_per_m *= f[k];
  GaitOptions go;
  go.period_s = 8.0;
  std::vector<std::string> names;
  for (const auto& l : start.legs) names.push_back(l.name);
  const Gait gait = util::ValueOrThrow(Gait::Create(go, names, NominalFeet(start)));
  const WalkModel wm = util::ValueOrThrow(WalkModel::Create(start, gait));
  int comb_in = 0, comb_total = 0, nu_in = 0, nu_total = 0;
  double chi2_sum = 0, time_sum = 0;
  for (auto _ : state) {
    for (int r = 0; r < repeats; ++r) {
      std::mt19937 rng(2000 + 7919 * r);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      SyntheticWalkOptions so;
      so.cycles = 4;
      so.noise_rad = 0.2 * deg;
      so.mount_roll_rad = 1.0 * deg * u(rng);
      so.mount_pitch_rad = 1.0 * deg * u(rng);
      so.mount_yaw_rad = 30.0 * deg * u(rng);
      so.start_phase_s = 0.2 + 0.2 * u(rng);
      so.seed = 100 + r;
      SyntheticWalkTruth info;
      const analysis::ImuLog log = util::ValueOrThrow(SimulateWalkingLog(wm, truth, so, &info));
      analysis::AttitudeOptions ao;
      ao.period_s = 8.0;
      ao.zero_rest = false;
      WalkLog wl;
      wl.name = "mc.csv";
      wl.phases = util::ValueOrThrow(
          analysis::FoldAttitude(util::ValueOrThrow(analysis::AnalyseAttitude(log, ao))));
      WalkFitOptions opt;
      opt.fit_mount_yaw = true;
      const WalkFitResult fit = util::ValueOrThrow(FitWalk(start, wm, {wl}, opt, nullptr, &truth));
      int ci = 0, ct = 0;
      for (const StiffnessCombination& c : fit.combinations) {
        if (!c.fitted) continue;
        ++ct;
        ci += std::abs(c.shift_log - c.truth_shift_log) <= 1.96 * c.shift_log_std ? 1 : 0;
      }
      const std::pair<std::string, double> nuisance[4] = {
          {"mc.csv.roll_offset", so.mount_roll_rad / deg},
          {"mc.csv.pitch_offset", so.mount_pitch_rad / deg},
          {"mc.csv.phase_shift", info.PhaseShift(wl.phases.onset_s, wl.phases.cycles)},
          {"imu_mount_yaw", so.mount_yaw_rad / deg}};
      int ni = 0;
      for (const auto& [name, value] : nuisance)
        for (const ParameterEstimate& p : fit.parameters)
          if (p.name == name) {
            // (the mounting yaw is an angle: compare modulo 360 deg)
            const double d =
                name == "imu_mount_yaw" ? std::remainder(value - p.value, 360.0) : value - p.value;
            ni += std::abs(d) <= 1.96 * p.std ? 1 : 0;
          }
      comb_in += ci, comb_total += ct, nu_in += ni, nu_total += 4;
      chi2_sum += fit.fit_quality.chi2_per_dof;
      time_sum += fit.summary.solve_time_s;
      std::cerr << "walk repeat " << r << ": " << ct << " combinations fitted, " << ci
                << " cover the truth; nuisance " << ni << "/4; chi2/dof "
                << fit.fit_quality.chi2_per_dof << "\n";
    }
  }
  state.counters["coverage_combinations"] = comb_total ? double(comb_in) / comb_total : 0.0;
  state.counters["combinations_fitted"] = comb_total;
  state.counters["coverage_nuisance"] = nu_total ? double(nu_in) / nu_total : 0.0;
  state.counters["mean_chi2_per_dof"] = chi2_sum / std::max(1, repeats);
  state.counters["seconds_per_fit"] = time_sum / std::max(1, repeats);
}
BENCHMARK(BM_MonteCarloWalk)->Arg(10)->Arg(40)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace fgc::calib

BENCHMARK_MAIN();
