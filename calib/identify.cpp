#include "calib/identify.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

#include "calib/bench_prediction.h"
#include "calib/sag_prediction.h"

namespace fgc::calib {

const char* ToString(RobustLoss l) {
  switch (l) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "?";
}
bool FromString(const std::string& s, RobustLoss* out) {
  if (s == "none")
    *out = RobustLoss::kNone;
  else if (s == "huber")
    *out = RobustLoss::kHuber;
  else if (s == "cauchy")
    *out = RobustLoss::kCauchy;
  else
    return false;
  return true;
}
const char* ToString(JointTreatment t) { return t == JointTreatment::kFix ? "fix" : "fit"; }
bool FromString(const std::string& s, JointTreatment* out) {
  if (s == "fix")
    *out = JointTreatment::kFix;
  else if (s == "fit")
    *out = JointTreatment::kFit;
  else
    return false;
  return true;
}

std::string IdentifySummary::BriefReport() const {
  std::ostringstream os;
  os << (converged ? "converged" : "NOT converged") << " in " << iterations << " iterations, cost "
     << initial_cost << " -> " << final_cost << ", chi2/dof " << chi2 << "/" << dof
     << ", rms residual " << rms_residual_mm << " mm, " << solve_time_s * 1e3 << " ms";
  return os.str();
}

Eigen::Matrix3d CaseWhitening(const Experiment& ex, const BenchCase& c) {
  Eigen::Matrix3d cov = c.measurement_cov_m2;
  if (cov.norm() == 0.0)
    cov = Eigen::Matrix3d::Identity() * std::pow(ex.default_sigma_mm * 1e-3, 2);
  // W = L^-1 with cov = L L^T: |W e|^2 = e^T cov^-1 e.
  Eigen::Matrix3d L = Eigen::LLT<Eigen::Matrix3d>(cov).matrixL();
  return L.inverse();
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Log-normal prior on one log-parameter: r = (x - mu) / sigma.
struct LogPrior {
  double mu, inv_sigma;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = (x[0] - T(mu)) * T(inv_sigma);
    return true;
  }
};

// Inverse of a symmetric PSD matrix; false when numerically singular.
bool SymInverse(const Eigen::MatrixXd& A, Eigen::MatrixXd* inv) {
  if (A.rows() == 0) {
    inv->resize(0, 0);
    return true;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXd ev = es.eigenvalues();
  if (ev.minCoeff() <= ev.maxCoeff() * 1e-14 || ev.maxCoeff() <= 0) return false;
  *inv = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  return true;
}

}  // namespace

util::Expected<IdentifyResult> Identify(const model::RobotModel& initial, const Experiment& ex,
                                        const IdentifyOptions& opt,
                                        const model::RobotModel* truth) {
  const auto t0 = std::chrono::steady_clock::now();
  if (ex.cases.empty() && ex.sag_cases.empty())
    return util::InvalidArgument(ex.source_path + ": no cases");
  for (const SagCase& c : ex.sag_cases) {
    if (static_cast<int>(c.q_cmd_rad.size()) != initial.num_legs() || c.stance_indices.empty())
      return util::InvalidArgument(ex.source_path + ": sag case '" + c.name +
                                   "' is not resolved against the robot");
    if (!c.has_measurement)
      return util::InvalidArgument(ex.source_path + ":" + std::to_string(c.source_line) +
                                   ": case '" + c.name +
                                   "': measured: missing (body pose change: translation_mm, "
                                   "rotation_deg)");
  }
  for (const BenchCase& c : ex.cases) {
    if (c.leg_index < 0 || c.q_cmd_rad.size() != initial.legs.at(c.leg_index).num_joints())
      return util::InvalidArgument(ex.source_path + ": case '" + c.name +
                                   "' is not resolved against the robot");
    if (!c.has_measurement)
      return util::InvalidArgument(ex.source_path + ":" + std::to_string(c.source_line) +
                                   ": case '" + c.name +
                                   "': no measured displacement (give measured: or video:, "
                                   "and resolve videos with the tracks first)");
  }
  if (opt.loss_scale_mm <= 0) return util::InvalidArgument("loss_scale_mm must be > 0");

  IdentifyResult res;
  const std::vector<StiffnessParameter> params = MakeStiffnessParameters(initial, opt.scope);
  const int P = static_cast<int>(params.size());
  std::vector<double> x(P);
  for (int i = 0; i < P; ++i) {
    const double v = ParameterValue(initial, params[i]);
    if (!(v > 0) || !std::isfinite(v))
      return util::InvalidArgument(initial.source_path + ": parameter " + params[i].name +
                                   " must be positive and finite to be identified, got " +
                                   std::to_string(v));
    x[i] = std::log(v);
  }
  const std::vector<double> x0 = x;

  ceres::Problem::Options popt;
  ceres::Problem problem(popt);
  std::vector<ceres::CostFunction*> costs;  // owned by the problem
  std::vector<std::vector<int>> case_params;
  std::vector<Eigen::Matrix3d> whitening;
  std::set<int> used;
  for (const BenchCase& c : ex.cases) {
    const model::LegModel& leg = initial.legs[c.leg_index];
    const int n = leg.num_deflections() + leg.num_joints();
    std::vector<int> idx(n);
    std::vector<double*> blocks(n);
    for (int e = 0; e < n; ++e) {
      idx[e] = FindParameter(params, c.leg_index, e, leg.num_links());
      FGC_CHECK(idx[e] >= 0, "no parameter for an entry of leg " + leg.name);
      blocks[e] = &x[idx[e]];
      used.insert(idx[e]);
    }
    const Eigen::Matrix3d W = CaseWhitening(ex, c);
    ceres::CostFunction* cost = MakeBenchCaseCost(initial, c, W);
    // Loss scale in whitened units: loss_scale_mm over the case's mean sigma.
    const double sigma_ref_m = std::sqrt((W.transpose() * W).inverse().trace() / 3.0);
    const double a = opt.loss_scale_mm * 1e-3 / sigma_ref_m;
    ceres::LossFunction* loss = nullptr;
    if (opt.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(a);
    if (opt.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(a);
    problem.AddResidualBlock(cost, loss, blocks);
    costs.push_back(cost);
    case_params.push_back(idx);
    whitening.push_back(W);
  }
  // Sag cases: 6 residuals each over every parameter of the stance legs.
  std::vector<ceres::CostFunction*> sag_costs;
  std::vector<std::vector<int>> sag_params;
  std::vector<Eigen::Matrix<double, 6, 6>> sag_whitening;
  for (const SagCase& c : ex.sag_cases) {
    const std::vector<int> idx = SagCaseParameters(initial, params, c);
    std::vector<double*> blocks;
    for (int i : idx) {
      blocks.push_back(&x[i]);
      used.insert(i);
    }
    const Eigen::Matrix<double, 6, 6> W = SagCaseWhitening(ex, c);
    ceres::CostFunction* cost = MakeSagCaseCost(initial, params, idx, c, W);
    // Loss scale: loss_scale_mm over the mean translation sigma (rotations share it).
    const double a = opt.loss_scale_mm * 1e-3 * W.diagonal().head<3>().mean();
    ceres::LossFunction* loss = nullptr;
    if (opt.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(a);
    if (opt.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(a);
    problem.AddResidualBlock(cost, loss, blocks);
    sag_costs.push_back(cost);
    sag_params.push_back(idx);
    sag_whitening.push_back(W);
  }
  // Which parameters are fitted.
  std::vector<bool> free(P, false);
  for (int i = 0; i < P; ++i) {
    if (!used.count(i)) continue;
    const bool joint = params[i].kind == StiffnessParameter::Kind::kJoint;
    free[i] = !joint || opt.joints == JointTreatment::kFit;
    if (!free[i]) problem.SetParameterBlockConstant(&x[i]);
  }
  // Priors: section geometry + material for links, a wide log-normal for fitted joints.
  const double prior_weight = opt.prior_weight >= 0 ? opt.prior_weight : ex.prior_weight;
  std::vector<double> prior_info(P, 0.0);  // Fisher information of the priors (log scale)
  if (prior_weight > 0) {
    for (const Experiment::SectionPrior& sp : ex.priors) {
      bool found = false;
      for (int i = 0; i < P; ++i) {
        const StiffnessParameter& p = params[i];
        if (p.kind == StiffnessParameter::Kind::kJoint) continue;
        const model::LegModel& leg = initial.legs[p.leg < 0 ? 0 : p.leg];
        if (leg.links[p.index].name != sp.link) continue;
        found = true;
        if (!free[i]) continue;
        const double I = p.kind == StiffnessParameter::Kind::kLinkEIx ? sp.I_x_m4() : sp.I_z_m4();
        prior_info[i] += std::pow(prior_weight / sp.E_rel_sigma, 2);
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LogPrior, 1, 1>(new LogPrior{
                                     std::log(sp.E_Pa * I), prior_weight / sp.E_rel_sigma}),
                                 nullptr, &x[i]);
      }
      if (!found)
        return util::InvalidArgument(ex.source_path + ": priors: unknown link '" + sp.link + "'");
    }
  }
  if (opt.joints == JointTreatment::kFit && opt.joint_prior_rel_sigma > 0) {
    for (int i = 0; i < P; ++i)
      if (free[i] && params[i].kind == StiffnessParameter::Kind::kJoint) {
        prior_info[i] += 1.0 / (opt.joint_prior_rel_sigma * opt.joint_prior_rel_sigma);
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LogPrior, 1, 1>(
                                     new LogPrior{x0[i], 1.0 / opt.joint_prior_rel_sigma}),
                                 nullptr, &x[i]);
      }
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = opt.function_tolerance;
  so.parameter_tolerance = opt.parameter_tolerance;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  res.summary.converged = sum.IsSolutionUsable() && sum.termination_type == ceres::CONVERGENCE;
  res.summary.iterations = static_cast<int>(sum.iterations.size()) - 1;
  res.summary.initial_cost = sum.initial_cost;
  res.summary.final_cost = sum.final_cost;
  res.summary.message = sum.message;
  if (!sum.IsSolutionUsable())
    return util::Status(util::StatusCode::kNoConvergence,
                        ex.source_path + ": stiffness fit failed: " + sum.message);

  // Fitted robot.
  res.fitted = initial;
  for (int i = 0; i < P; ++i) SetParameterValue(params[i], std::exp(x[i]), &res.fitted);

  // Per-case residuals (no loss) and the whitened sensitivity matrix S
  // (rows: 3 per case, columns: all P log-parameters).
  const int N = static_cast<int>(ex.cases.size());
  const int NS = static_cast<int>(ex.sag_cases.size());
  const int R = 3 * N + 6 * NS;  // measurement residuals
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(R, P);
  double chi2 = 0.0, sq_mm = 0.0;
  for (int k = 0; k < N; ++k) {
    const std::vector<int>& idx = case_params[k];
    const int n = static_cast<int>(idx.size());
    std::vector<const double*> pv(n);
    std::vector<std::vector<double>> jac(n, std::vector<double>(3));
    std::vector<double*> jp(n);
    for (int e = 0; e < n; ++e) {
      pv[e] = &x[idx[e]];
      jp[e] = jac[e].data();
    }
    double r[3];
    if (!costs[k]->Evaluate(pv.data(), r, jp.data()))
      return util::Status(util::StatusCode::kNoConvergence,
                          "case '" + ex.cases[k].name + "': evaluation failed at the solution");
    for (int e = 0; e < n; ++e)
      for (int row = 0; row < 3; ++row) S(3 * k + row, idx[e]) += jac[e][row];
    const Eigen::Vector3d rw(r[0], r[1], r[2]);
    chi2 += rw.squaredNorm();
    CaseFit cf;
    const BenchCase& c = ex.cases[k];
    cf.name = c.name;
    cf.leg = c.leg;
    cf.measured_m = c.measured_displacement_m;
    cf.force_N = c.force_N;
    const Eigen::Matrix3d cov = (whitening[k].transpose() * whitening[k]).inverse();
    cf.sigma_m = cov.diagonal().cwiseSqrt();
    cf.predicted_m = cf.measured_m + whitening[k].inverse() * rw;
    cf.whitened_norm = rw.norm();
    sq_mm += (cf.predicted_m - cf.measured_m).squaredNorm() * 1e6;
    res.cases.push_back(cf);
  }
  for (int k = 0; k < NS; ++k) {
    const std::vector<int>& idx = sag_params[k];
    const int n = static_cast<int>(idx.size());
    std::vector<const double*> pv(n);
    std::vector<std::vector<double>> jac(n, std::vector<double>(6));
    std::vector<double*> jp(n);
    for (int e = 0; e < n; ++e) {
      pv[e] = &x[idx[e]];
      jp[e] = jac[e].data();
    }
    Vector6d rw;
    if (!sag_costs[k]->Evaluate(pv.data(), rw.data(), jp.data()))
      return util::Status(
          util::StatusCode::kNoConvergence,
          "sag case '" + ex.sag_cases[k].name + "': evaluation failed at the solution");
    for (int e = 0; e < n; ++e)
      for (int row = 0; row < 6; ++row) S(3 * N + 6 * k + row, idx[e]) += jac[e][row];
    chi2 += rw.squaredNorm();
    const SagCase& c = ex.sag_cases[k];
    SagCaseFit f;
    f.name = c.name;
    f.climbing_angle_rad = c.climbing_angle_rad;
    f.payload_kg = c.payload_kg;
    f.reference_payload_kg = c.reference_payload_kg;
    f.measured = c.measured_pose_change;
    f.sigma = sag_whitening[k].diagonal().cwiseInverse();
    f.predicted = f.measured + f.sigma.cwiseProduct(rw);
    f.whitened_norm = rw.norm();
    sq_mm += (f.predicted - f.measured).head<3>().squaredNorm() * 1e6;
    res.sag_cases.push_back(f);
  }
  int n_free = 0;
  for (int i = 0; i < P; ++i) n_free += free[i] ? 1 : 0;
  res.summary.chi2 = chi2;
  res.summary.dof = R - n_free;
  res.summary.rms_residual_mm = std::sqrt(sq_mm / (3.0 * (N + NS)));
  const double scale = opt.scale_covariance_by_chi2 && res.summary.dof > 0
                           ? std::max(1.0, chi2 / res.summary.dof)
                           : 1.0;
  res.summary.covariance_scale = scale;

  // Covariance of the free log-parameters at the solution (Ceres; includes
  // the robust loss weighting and the priors).
  std::vector<int> free_idx;
  for (int i = 0; i < P; ++i)
    if (free[i]) free_idx.push_back(i);
  const int F = static_cast<int>(free_idx.size());
  Eigen::MatrixXd cov_log = Eigen::MatrixXd::Constant(F, F, kNaN);
  bool cov_ok = false;
  {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = 0;  // rank deficiency -> failure (reported), never a silent pseudo-inverse
    co.min_reciprocal_condition_number = 1e-14;
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (int a = 0; a < F; ++a)
      for (int b = a; b < F; ++b) pairs.emplace_back(&x[free_idx[a]], &x[free_idx[b]]);
    if (F > 0 && covariance.Compute(pairs, &problem)) {
      cov_ok = true;
      for (int a = 0; a < F; ++a)
        for (int b = a; b < F; ++b) {
          double v = 0;
          covariance.GetCovarianceBlock(&x[free_idx[a]], &x[free_idx[b]], &v);
          cov_log(a, b) = cov_log(b, a) = v * scale;
        }
    } else if (F > 0) {
      res.warnings.push_back(
          "covariance: the Jacobian at the solution is rank deficient; some fitted parameters are "
          "not determined by the data (see the singular values); standard deviations are reported "
          "as "
          "infinite");
    }
  }
  res.free_names.clear();
  for (int i : free_idx) res.free_names.push_back(params[i].name);
  res.correlation = Eigen::MatrixXd::Constant(F, F, kNaN);
  if (cov_ok)
    for (int a = 0; a < F; ++a)
      for (int b = 0; b < F; ++b)
        res.correlation(a, b) = cov_log(a, b) / std::sqrt(cov_log(a, a) * cov_log(b, b));

  // Identifiability from the data: log-scale std of each parameter when it
  // is fitted together with all fitted ones, the others keeping their prior
  // information but this one getting none (what the data alone say about it).
  const Eigen::MatrixXd FI = S.transpose() * S;
  auto data_rel_std = [&](int j) {
    std::vector<int> set = free_idx;
    if (!free[j]) set.push_back(j);
    Eigen::MatrixXd sub(set.size(), set.size());
    for (std::size_t a = 0; a < set.size(); ++a)
      for (std::size_t b = 0; b < set.size(); ++b)
        sub(a, b) = FI(set[a], set[b]) + (a == b && set[a] != j ? prior_info[set[a]] : 0.0);
    Eigen::MatrixXd inv;
    if (!SymInverse(sub, &inv)) return kInf;
    const std::size_t pos = std::find(set.begin(), set.end(), j) - set.begin();
    return std::sqrt(std::max(0.0, inv(pos, pos)) * scale);
  };

  for (int i = 0; i < P; ++i) {
    const StiffnessParameter& p = params[i];
    ParameterEstimate pe;
    pe.name = p.name;
    pe.unit = p.unit;
    pe.value = std::exp(x[i]);
    pe.initial = std::exp(x0[i]);
    pe.fixed = !free[i];
    pe.has_prior = prior_info[i] > 0;
    pe.data_rel_std = used.count(i) ? data_rel_std(i) : kInf;
    if (free[i]) {
      const int a =
          static_cast<int>(std::find(free_idx.begin(), free_idx.end(), i) - free_idx.begin());
      pe.std_log = cov_ok ? std::sqrt(cov_log(a, a)) : kInf;
      pe.std = pe.value * pe.std_log;
      pe.ci95_low = std::exp(x[i] - 1.96 * pe.std_log);
      pe.ci95_high = std::exp(x[i] + 1.96 * pe.std_log);
    } else {
      pe.std = pe.std_log = pe.ci95_low = pe.ci95_high = kNaN;
    }
    pe.identifiable = std::isfinite(pe.data_rel_std) &&
                      pe.data_rel_std <= opt.identifiable_max_rel_std &&
                      (pe.fixed || std::isfinite(pe.std_log));
    if (pe.fixed) pe.identifiable = false;  // not estimated: nothing to claim
    if (truth) pe.truth = ParameterValue(*truth, p);
    if (p.kind != StiffnessParameter::Kind::kJoint) {
      const model::Link& link = res.fitted.legs[p.leg < 0 ? 0 : p.leg].links[p.index];
      pe.k_N_per_m =
          p.kind == StiffnessParameter::Kind::kLinkEIx ? link.k_x_N_per_m : link.k_z_N_per_m;
    }
    if (!used.count(i)) {
      res.warnings.push_back(p.name +
                             ": no case loads this parameter's leg; held at the input value");
    } else if (pe.fixed) {
      std::ostringstream os;
      os << p.name << ": held fixed at " << pe.value << " " << p.unit
         << " (not fitted); the data alone would give a relative std of " << pe.data_rel_std
         << (pe.data_rel_std > opt.identifiable_max_rel_std
                 ? " -> UNIDENTIFIABLE by this experiment"
                 : " -> could be fitted");
      res.warnings.push_back(os.str());
    } else if (!pe.identifiable) {
      std::ostringstream os;
      os << p.name << ": fitted but NOT identifiable from the data (relative std "
         << pe.data_rel_std << " > " << opt.identifiable_max_rel_std
         << "); its value comes from the prior/start";
      res.warnings.push_back(os.str());
    }
    res.parameters.push_back(pe);
  }

  // Singular directions of S over all parameters the cases touch.
  {
    std::vector<int> cols(used.begin(), used.end());
    Eigen::MatrixXd Su(R, cols.size());
    for (std::size_t c = 0; c < cols.size(); ++c) Su.col(c) = S.col(cols[c]);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Su, Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    for (int d = 0; d < sv.size(); ++d) {
      SensitivityDirection dir;
      dir.singular_value = sv[d];
      dir.rel_std = sv[d] > 0 ? std::sqrt(scale) / sv[d] : kInf;
      std::vector<std::pair<std::string, double>> comp;
      for (std::size_t c = 0; c < cols.size(); ++c)
        comp.emplace_back(params[cols[c]].name, svd.matrixV()(c, d));
      std::sort(comp.begin(), comp.end(), [](const auto& a, const auto& b) {
        return std::abs(a.second) > std::abs(b.second);
      });
      dir.components = comp;
      if (dir.rel_std > opt.identifiable_max_rel_std) {
        std::ostringstream os;
        os << "singular value " << sv[d] << " (log-scale std " << dir.rel_std
           << "): the experiment cannot identify the direction";
        for (std::size_t c = 0; c < std::min<std::size_t>(3, comp.size()); ++c)
          os << (c ? " + " : " ") << comp[c].second << "*log(" << comp[c].first << ")";
        res.warnings.push_back(os.str());
      }
      res.directions.push_back(dir);
    }
  }
  res.summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace fgc::calib
