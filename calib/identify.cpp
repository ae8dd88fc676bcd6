// Stiffness identification as named stages (after Ceres' Solver::Solve):
//   CheckInputs -> BuildSetup (parameters, measurement blocks, priors) ->
//   LinearStart (small-load compliance solve) -> ChooseFreeParameters (joints:
//   auto / fix / fit) -> SolveStage (Levenberg-Marquardt + covariance) ->
//   EvaluateStage (whitened residuals and sensitivity at the solution) ->
//   identifiability -> fit quality and diagnosis.
// Bench and sag cases are one kind of measurement block: a cost function over
// some log-parameters with a whitening matrix; bench blocks have 3 rows
// (displacement) or 6 (displacement + rotation), sag blocks 6.
#include "fgc/calib/identify.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>

#include "fgc/calib/bench_prediction.h"
#include "fgc/calib/linear_algebra.h"
#include "fgc/calib/sag_prediction.h"
#include "fgc/calib/solver_options.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"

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
const char* ToString(JointTreatment t) {
  switch (t) {
    case JointTreatment::kAuto:
      return "auto";
    case JointTreatment::kFix:
      return "fix";
    case JointTreatment::kFit:
      return "fit";
  }
  return "?";
}
bool FromString(const std::string& s, JointTreatment* out) {
  if (s == "auto")
    *out = JointTreatment::kAuto;
  else if (s == "fix")
    *out = JointTreatment::kFix;
  else if (s == "fit")
    *out = JointTreatment::kFit;
  else
    return false;
  return true;
}

util::Status IdentifyOptions::Validate() const {
  return util::OptionsCheck()
      .NonNegative("joint_prior_rel_sigma", joint_prior_rel_sigma)
      .Positive("loss_scale_mm", loss_scale_mm, "mm")
      .Finite("prior_weight", prior_weight, "(< 0: the experiment's priors.weight)")
      .Positive("identifiable_max_rel_std", identifiable_max_rel_std)
      .Positive("linear_start_max_rel_std", linear_start_max_rel_std)
      .Positive("max_chi2_per_dof", max_chi2_per_dof)
      .NonNegative("max_static_bias_scale", max_static_bias_scale)
      .AtLeast("static_bias_iterations", static_bias_iterations, 0)
      .AtLeast("max_iterations", max_iterations, 1)
      .Positive("function_tolerance", function_tolerance)
      .Positive("parameter_tolerance", parameter_tolerance);
}

std::string IdentifySummary::BriefReport() const {
  std::ostringstream os;
  os << (converged ? "converged" : "NOT converged") << " in " << iterations << " iterations, cost "
     << initial_cost << " -> " << final_cost << ", chi2/dof " << chi2 << "/" << dof
     << ", rms residual " << rms_residual_mm << " mm, " << solve_time_s * 1e3 << " ms";
  return os.str();
}

Eigen::MatrixXd CaseWhitening(const Experiment& ex, const BenchCase& c) {
  auto whiten = [](const Eigen::Matrix3d& cov) -> Eigen::Matrix3d {
    // W = L^-1 with cov = L L^T: |W e|^2 = e^T cov^-1 e.
    Eigen::Matrix3d L = Eigen::LLT<Eigen::Matrix3d>(cov).matrixL();
    return L.inverse();
  };
  Eigen::Matrix3d cov = c.measurement_cov_m2;
  if (cov.norm() == 0.0)
    cov = Eigen::Matrix3d::Identity() * std::pow(ex.default_sigma_mm * 1e-3, 2);
  if (!c.has_rotation) return whiten(cov);
  Eigen::Matrix3d rcov = c.rotation_cov_rad2;
  if (rcov.norm() == 0.0)
    rcov = Eigen::Matrix3d::Identity() * std::pow(ex.default_sigma_deg * util::kRadPerDeg, 2);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(6, 6);
  W.topLeftCorner<3, 3>() = whiten(cov);
  W.bottomRightCorner<3, 3>() = whiten(rcov);
  return W;
}

double RegularizedGammaQ(double a, double x) {
  FGC_CHECK(a > 0, "RegularizedGammaQ: a must be > 0");
  if (!(x > 0)) return 1.0;
  if (!std::isfinite(x)) return 0.0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {  // series of P(a, x), Q = 1 - P
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return std::clamp(1.0 - sum * std::exp(log_prefix), 0.0, 1.0);
  }
  // Continued fraction of Q (modified Lentz).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return std::clamp(std::exp(log_prefix) * h, 0.0, 1.0);
}

namespace detail {
// Ceres logs through glog: without InitGoogleLogging every warning is preceded
// by "Logging before InitGoogleLogging", and "Error in evaluating the
// ResidualBlock" lines appear when a trial step fails (handled: the step is
// rejected). A host program that set glog up keeps its own settings.
void QuietCeresLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) {
      FLAGS_minloglevel = google::GLOG_FATAL;
      FLAGS_stderrthreshold = google::GLOG_FATAL;
      FLAGS_logtostderr = false;
      google::InitGoogleLogging("fgc");
    }
  });
}

}  // namespace detail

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

bool SymInverse(const Eigen::MatrixXd& A, Eigen::MatrixXd* inv) {
  return SymmetricInverse(A, 1e-14, inv);
}

// One measurement: a case's cost over some log-parameters and its whitening.
struct Block {
  bool sag = false;
  int index = 0;            // into ex.cases or ex.sag_cases
  std::vector<int> params;  // parameter index of each cost parameter block
  Eigen::MatrixXd W;        // whitening (rows x rows)
  std::shared_ptr<ceres::CostFunction> cost;
  double loss_scale = 0.0;  // robust-loss scale, whitened units
  int row0 = 0;             // first row in the stacked residual vector
  int rows() const { return static_cast<int>(W.rows()); }
};

struct Setup {
  const model::RobotModel* robot = nullptr;
  const Experiment* ex = nullptr;
  const IdentifyOptions* opt = nullptr;
  std::vector<StiffnessParameter> params;
  std::vector<double> x_file;  // log of the input robot's values
  std::vector<Block> blocks;
  std::vector<bool> used;  // some block depends on the parameter
  int rows = 0;            // measurement residuals
  // Link section priors (log-normal): per parameter (mu, 1/sigma) pairs.
  std::vector<std::vector<std::pair<double, double>>> link_priors;
  int P() const { return static_cast<int>(params.size()); }
  bool is_joint(int i) const { return params[i].kind == StiffnessParameter::Kind::kJoint; }
};

// ---- Stage 1: inputs -------------------------------------------------------
util::Status CheckInputs(const model::RobotModel& initial, const Experiment& ex,
                         const IdentifyOptions& opt) {
  FGC_RETURN_IF_ERROR(opt.Validate());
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
  return util::Status::Ok();
}

// ---- Stage 2: parameters, blocks, priors ----------------------------------
util::Status BuildSetup(const model::RobotModel& initial, const Experiment& ex,
                        const IdentifyOptions& opt, Setup* st) {
  st->robot = &initial;
  st->ex = &ex;
  st->opt = &opt;
  st->params = MakeStiffnessParameters(initial, opt.scope);
  const int P = st->P();
  st->x_file.resize(P);
  for (int i = 0; i < P; ++i) {
    const double v = ParameterValue(initial, st->params[i]);
    if (!(v > 0) || !std::isfinite(v))
      return util::InvalidArgument(initial.source_path + ": parameter " + st->params[i].name +
                                   " must be positive and finite to be identified, got " +
                                   std::to_string(v));
    st->x_file[i] = std::log(v);
  }
  st->used.assign(P, false);
  for (int k = 0; k < static_cast<int>(ex.cases.size()); ++k) {
    const BenchCase& c = ex.cases[k];
    const model::LegModel& leg = initial.legs[c.leg_index];
    const int n = leg.num_deflections() + leg.num_joints();
    Block b;
    b.index = k;
    for (int e = 0; e < n; ++e) {
      const int idx = FindParameter(st->params, c.leg_index, e, leg.num_links());
      FGC_CHECK(idx >= 0, "no parameter for an entry of leg " + leg.name);
      b.params.push_back(idx);
      st->used[idx] = true;
    }
    b.W = CaseWhitening(ex, c);
    b.cost.reset(MakeBenchCaseCost(initial, c, b.W));
    // Loss scale in whitened units: loss_scale_mm over the case's mean displacement sigma.
    const Eigen::Matrix3d Wp = b.W.topLeftCorner<3, 3>();
    const double sigma_ref_m = std::sqrt((Wp.transpose() * Wp).inverse().trace() / 3.0);
    b.loss_scale = opt.loss_scale_mm * 1e-3 / sigma_ref_m;
    st->blocks.push_back(std::move(b));
  }
  for (int k = 0; k < static_cast<int>(ex.sag_cases.size()); ++k) {
    const SagCase& c = ex.sag_cases[k];
    Block b;
    b.sag = true;
    b.index = k;
    b.params = SagCaseParameters(initial, st->params, c);
    for (int i : b.params) st->used[i] = true;
    const Eigen::Matrix<double, 6, 6> W = SagCaseWhitening(ex, c);
    b.W = W;
    b.cost.reset(MakeSagCaseCost(initial, st->params, b.params, c, W));
    // Loss scale: loss_scale_mm over the mean translation sigma (rotations share it).
    b.loss_scale = opt.loss_scale_mm * 1e-3 * W.diagonal().head<3>().mean();
    st->blocks.push_back(std::move(b));
  }
  for (Block& b : st->blocks) {
    b.row0 = st->rows;
    st->rows += b.rows();
  }
  // Section geometry + material priors for links.
  st->link_priors.assign(P, {});
  const double prior_weight = opt.prior_weight >= 0 ? opt.prior_weight : ex.prior_weight;
  for (const Experiment::SectionPrior& sp : ex.priors) {
    bool found = false;
    for (int i = 0; i < P; ++i) {
      const StiffnessParameter& p = st->params[i];
      if (p.kind == StiffnessParameter::Kind::kJoint) continue;
      const model::LegModel& leg = initial.legs[p.leg < 0 ? 0 : p.leg];
      if (leg.links[p.index].name != sp.link) continue;
      found = true;
      const double I = p.kind == StiffnessParameter::Kind::kLinkEIx ? sp.I_x_m4() : sp.I_z_m4();
      if (prior_weight > 0)
        st->link_priors[i].emplace_back(std::log(sp.E_Pa * I), prior_weight / sp.E_rel_sigma);
    }
    if (!found)
      return util::InvalidArgument(ex.source_path + ": priors: unknown link '" + sp.link + "'");
  }
  return util::Status::Ok();
}

// ---- Stage 3: linear start ---------------------------------------------------
// Non-negative least squares min |A x - b|, x >= 0 (Lawson-Hanson active set).
Eigen::VectorXd Nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(A.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);
  const double tol = 1e-12 * std::max(1.0, A.norm() * b.norm());
  for (int outer = 0; outer < 3 * n + 3; ++outer) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    int j = -1;
    double best = tol;
    for (int i = 0; i < n; ++i)
      if (!passive[i] && w[i] > best) best = w[i], j = i;
    if (j < 0) break;
    passive[j] = true;
    for (int inner = 0; inner < 3 * n + 3; ++inner) {
      std::vector<int> P;
      for (int i = 0; i < n; ++i)
        if (passive[i]) P.push_back(i);
      Eigen::MatrixXd Ap(A.rows(), P.size());
      for (std::size_t c = 0; c < P.size(); ++c) Ap.col(c) = A.col(P[c]);
      const Eigen::VectorXd sp = Ap.colPivHouseholderQr().solve(b);
      Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
      for (std::size_t c = 0; c < P.size(); ++c) s[P[c]] = sp[c];
      bool feasible = true;
      for (int i : P) feasible = feasible && s[i] > 0;
      if (feasible) {
        x = s;
        break;
      }
      double alpha = 1.0;
      for (int i : P)
        if (s[i] <= 0) alpha = std::min(alpha, x[i] / (x[i] - s[i]));
      x += alpha * (s - x);
      for (int i : P)
        if (x[i] <= 1e-15 * std::max(1.0, x.cwiseAbs().maxCoeff())) {
          x[i] = 0;
          passive[i] = false;
        }
    }
  }
  return x;
}

struct LinearStartResult {
  std::vector<double> x;               // log-parameters to start from
  std::vector<bool> from_data;         // x came from the linear solve
  std::vector<double> compliance_log;  // log of the linear estimate (NaN: none)
  std::vector<double> rel_std;         // of the linear estimate (inf: not seen)
};

// For small loads the measurement is linear in the compliances c = 1/k
// (virtual-joint method): d = J diag(c) J^T dF, rotation rows J_rot diag(c)
// J^T dF, at the rigid configuration q_cmd. Per parameter the unknown is
// u = 1/EI (links, c = u L^3 / 3) or 1/k_q (joints), summed over the entries
// a shared parameter drives. Sag blocks do not take part (their parameters
// start at the input value).
LinearStartResult LinearStart(const Setup& st) {
  const int P = st.P();
  LinearStartResult out;
  out.x = st.x_file;
  out.from_data.assign(P, false);
  out.compliance_log.assign(P, kNaN);
  out.rel_std.assign(P, kInf);
  int rows = 0;
  for (const Block& b : st.blocks)
    if (!b.sag) rows += b.rows();
  if (!st.opt->linear_start || rows == 0) return out;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, P);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(rows);
  int r0 = 0;
  for (const Block& b : st.blocks) {
    if (b.sag) continue;
    const BenchCase& c = st.ex->cases[b.index];
    const model::LegModel& leg = st.robot->legs[c.leg_index];
    const int nl = leg.num_links(), n = leg.num_deflections() + leg.num_joints();
    model::LegDerivatives d;
    model::ComputeLegDerivatives(leg, st.robot->bending, c.q_cmd_rad.data(), nullptr, nullptr, &d);
    const Eigen::Vector3d dF = c.force_N - c.reference_force_N;
    const int m = b.rows();
    Eigen::MatrixXd block = Eigen::MatrixXd::Zero(m, P);
    for (int e = 0; e < n; ++e) {
      const double t = d.J.col(e).dot(dF);
      const double scale = e < 2 * nl ? std::pow(leg.links[e / 2].length_m, 3) / 3.0 : 1.0;
      block.col(b.params[e]).head<3>() += d.J.col(e) * (t * scale);
      if (m == 6) block.col(b.params[e]).tail<3>() += d.J_rot.col(e) * (t * scale);
    }
    Eigen::VectorXd meas(m);
    meas.head<3>() = c.measured_displacement_m;
    if (m == 6) meas.tail<3>() = c.measured_rotation_rad;
    A.middleRows(r0, m) = b.W * block;
    y.segment(r0, m) = b.W * meas;
    r0 += m;
  }
  // Columns the bench data see, normalised (the unknowns differ by decades).
  std::vector<int> cols;
  const double amax = A.colwise().norm().maxCoeff();
  for (int i = 0; i < P; ++i)
    if (A.col(i).norm() > 1e-9 * amax && amax > 0) cols.push_back(i);
  if (cols.empty()) return out;
  const int C = static_cast<int>(cols.size());
  Eigen::MatrixXd An(rows, C);
  Eigen::VectorXd norms(C);
  for (int c = 0; c < C; ++c) {
    norms[c] = A.col(cols[c]).norm();
    An.col(c) = A.col(cols[c]) / norms[c];
  }
  const Eigen::VectorXd v = Nnls(An, y);
  // Relative std of each estimate (noise of unit whitened rows), with a tiny
  // ridge so degenerate directions come out as large, not as a failure.
  Eigen::MatrixXd FI = An.transpose() * An;
  FI.diagonal().array() += 1e-12 * FI.diagonal().maxCoeff();
  const Eigen::MatrixXd cov = FI.inverse();
  for (int c = 0; c < C; ++c) {
    const int i = cols[c];
    if (!(v[c] > 0)) continue;
    const double u = v[c] / norms[c];
    out.compliance_log[i] = std::log(u);
    out.rel_std[i] = std::sqrt(std::max(0.0, cov(c, c))) / v[c];
    if (out.rel_std[i] <= st.opt->linear_start_max_rel_std) {
      out.x[i] = -std::log(u);  // stiffness = 1 / compliance
      out.from_data[i] = true;
    }
  }
  return out;
}

// ---- Evaluation at a point: whitened residuals r (rows) and S = dr/dlog(theta)
struct Evaluation {
  Eigen::VectorXd r;
  Eigen::MatrixXd S;  // rows x P
  double chi2 = 0.0;
  std::string failed;  // name of a case that could not be evaluated
};

Evaluation EvaluateStage(const Setup& st, const std::vector<double>& x) {
  Evaluation ev;
  ev.r = Eigen::VectorXd::Zero(st.rows);
  ev.S = Eigen::MatrixXd::Zero(st.rows, st.P());
  for (const Block& b : st.blocks) {
    const int n = static_cast<int>(b.params.size()), m = b.rows();
    std::vector<const double*> pv(n);
    std::vector<std::vector<double>> jac(n, std::vector<double>(m));
    std::vector<double*> jp(n);
    for (int e = 0; e < n; ++e) {
      pv[e] = &x[b.params[e]];
      jp[e] = jac[e].data();
    }
    std::vector<double> r(m);
    if (!b.cost->Evaluate(pv.data(), r.data(), jp.data())) {
      ev.failed = b.sag ? "sag case '" + st.ex->sag_cases[b.index].name + "'"
                        : "case '" + st.ex->cases[b.index].name + "'";
      return ev;
    }
    for (int e = 0; e < n; ++e)
      for (int row = 0; row < m; ++row) ev.S(b.row0 + row, b.params[e]) += jac[e][row];
    for (int row = 0; row < m; ++row) ev.r[b.row0 + row] = r[row];
  }
  ev.chi2 = ev.r.squaredNorm();
  return ev;
}

// Fisher information of the priors on each log-parameter (for the free set).
std::vector<double> PriorInfo(const Setup& st, const std::vector<bool>& free,
                              const std::vector<bool>& joint_prior) {
  std::vector<double> info(st.P(), 0.0);
  for (int i = 0; i < st.P(); ++i) {
    if (!free[i]) continue;
    for (const auto& pr : st.link_priors[i]) info[i] += pr.second * pr.second;
    if (joint_prior[i])
      info[i] += 1.0 / (st.opt->joint_prior_rel_sigma * st.opt->joint_prior_rel_sigma);
  }
  return info;
}

// Log-scale std of parameter j from the data when fitted with the free set
// (the others keep their prior information, j gets none).
double DataRelStd(const Eigen::MatrixXd& FI, const std::vector<bool>& free,
                  const std::vector<double>& prior_info, int j, double scale) {
  std::vector<int> set;
  for (int i = 0; i < static_cast<int>(free.size()); ++i)
    if (free[i] || i == j) set.push_back(i);
  Eigen::MatrixXd sub(set.size(), set.size());
  for (std::size_t a = 0; a < set.size(); ++a)
    for (std::size_t b = 0; b < set.size(); ++b)
      sub(a, b) = FI(set[a], set[b]) + (a == b && set[a] != j ? prior_info[set[a]] : 0.0);
  Eigen::MatrixXd inv;
  if (!SymInverse(sub, &inv)) return kInf;
  const std::size_t pos = std::find(set.begin(), set.end(), j) - set.begin();
  return std::sqrt(std::max(0.0, inv(pos, pos)) * scale);
}

// ---- Stage 4: which parameters are fitted ---------------------------------
// Links the cases touch are always fitted. Joints: fix -> none, fit -> all the
// cases touch, auto -> greedily drop the worst-determined joint (evaluated at
// `x`) until every remaining joint is identifiable.
std::vector<bool> ChooseFreeParameters(const Setup& st, const std::vector<double>& x,
                                       std::vector<bool> candidate_joints) {
  const int P = st.P();
  std::vector<bool> free(P, false);
  for (int i = 0; i < P; ++i)
    free[i] = st.used[i] && (!st.is_joint(i) || st.opt->joints != JointTreatment::kFix);
  for (int i = 0; i < P; ++i)
    if (st.is_joint(i) && !candidate_joints[i]) free[i] = false;
  if (st.opt->joints != JointTreatment::kAuto) return free;
  const Evaluation ev = EvaluateStage(st, x);
  if (!ev.failed.empty()) {  // cannot judge: hold every joint
    for (int i = 0; i < P; ++i)
      if (st.is_joint(i)) free[i] = false;
    return free;
  }
  const Eigen::MatrixXd FI = ev.S.transpose() * ev.S;
  const std::vector<bool> no_joint_prior(P, false);
  for (;;) {
    const std::vector<double> info = PriorInfo(st, free, no_joint_prior);
    int worst = -1;
    double worst_std = st.opt->identifiable_max_rel_std;
    for (int i = 0; i < P; ++i) {
      if (!free[i] || !st.is_joint(i)) continue;
      const double s = DataRelStd(FI, free, info, i, 1.0);
      if (!(s <= worst_std)) worst_std = s, worst = i;
    }
    if (worst < 0) break;
    free[worst] = false;
  }
  return free;
}

// ---- Stage 5: Levenberg-Marquardt and covariance --------------------------
struct SolveOutcome {
  std::vector<double> x;
  ceres::Solver::Summary summary;
  Eigen::MatrixXd cov_log;  // free x free (unscaled), NaN when !cov_ok
  bool cov_ok = false;
};

SolveOutcome SolveStage(const Setup& st, const std::vector<bool>& free,
                        const std::vector<bool>& joint_prior, std::vector<double> x) {
  const IdentifyOptions& opt = *st.opt;
  SolveOutcome out;
  ceres::Problem::Options popt;
  popt.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // blocks own them (refits)
  ceres::Problem problem(popt);
  std::vector<std::unique_ptr<ceres::CostFunction>> priors;  // owned here too
  for (const Block& b : st.blocks) {
    std::vector<double*> ptrs;
    for (int i : b.params) ptrs.push_back(&x[i]);
    ceres::LossFunction* loss = nullptr;
    if (opt.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(b.loss_scale);
    if (opt.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(b.loss_scale);
    problem.AddResidualBlock(b.cost.get(), loss, ptrs);
  }
  for (int i = 0; i < st.P(); ++i) {
    if (!free[i]) continue;
    for (const auto& [mu, inv_sigma] : st.link_priors[i]) {
      priors.emplace_back(
          new ceres::AutoDiffCostFunction<LogPrior, 1, 1>(new LogPrior{mu, inv_sigma}));
      problem.AddResidualBlock(priors.back().get(), nullptr, &x[i]);
    }
    if (joint_prior[i]) {
      priors.emplace_back(new ceres::AutoDiffCostFunction<LogPrior, 1, 1>(
          new LogPrior{st.x_file[i], 1.0 / opt.joint_prior_rel_sigma}));
      problem.AddResidualBlock(priors.back().get(), nullptr, &x[i]);
    }
  }
  for (int i = 0; i < st.P(); ++i)
    if (st.used[i] && !free[i]) problem.SetParameterBlockConstant(&x[i]);

  const ceres::Solver::Options so =
      SmallDenseSolverOptions(opt.max_iterations, opt.function_tolerance, opt.parameter_tolerance);
  ceres::Solve(so, &problem, &out.summary);

  std::vector<int> free_idx;
  for (int i = 0; i < st.P(); ++i)
    if (free[i]) free_idx.push_back(i);
  const int F = static_cast<int>(free_idx.size());
  out.cov_log = Eigen::MatrixXd::Constant(F, F, kNaN);
  if (F > 0 && out.summary.IsSolutionUsable()) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = 0;  // rank deficiency -> failure (reported), never a silent pseudo-inverse
    co.min_reciprocal_condition_number = 1e-14;
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (int a = 0; a < F; ++a)
      for (int b = a; b < F; ++b) pairs.emplace_back(&x[free_idx[a]], &x[free_idx[b]]);
    if (covariance.Compute(pairs, &problem)) {
      out.cov_ok = true;
      for (int a = 0; a < F; ++a)
        for (int b = a; b < F; ++b) {
          double v = 0;
          covariance.GetCovarianceBlock(&x[free_idx[a]], &x[free_idx[b]], &v);
          out.cov_log(a, b) = out.cov_log(b, a) = v;
        }
    }
  }
  out.x = x;
  return out;
}

// Residual component names of a block's rows.
std::string ComponentName(const Block& b, int row) {
  static const char* kBench[6] = {"dx", "dy", "dz", "rx", "ry", "rz"};
  static const char* kSag[6] = {"dx", "dy", "dz", "droll", "dpitch", "dyaw"};
  return b.sag ? kSag[row] : kBench[row];
}

// ---- Stage 7: fit quality -------------------------------------------------
FitQuality AssessFit(const Setup& st, const Evaluation& ev, int n_free) {
  FitQuality q;
  q.chi2 = ev.chi2;
  q.dof = st.rows - n_free;
  q.chi2_per_dof = q.dof > 0 ? q.chi2 / q.dof : 0.0;
  q.p_value = q.dof > 0 ? RegularizedGammaQ(0.5 * q.dof, 0.5 * q.chi2) : 1.0;
  q.ok = q.chi2_per_dof <= st.opt->max_chi2_per_dof;
  std::vector<FitQuality::Component> all;
  for (const Block& b : st.blocks)
    for (int row = 0; row < b.rows(); ++row)
      all.push_back({b.sag ? st.ex->sag_cases[b.index].name : st.ex->cases[b.index].name,
                     ComponentName(b, row), ev.r[b.row0 + row]});
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return std::abs(a.whitened) > std::abs(b.whitened);
  });
  all.resize(std::min<std::size_t>(5, all.size()));
  q.worst = all;
  return q;
}

std::string Fmt(double v, int digits = 3) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

util::Expected<IdentifyResult> IdentifyOnce(const model::RobotModel& initial, const Experiment& ex,
                                            const IdentifyOptions& opt,
                                            const model::RobotModel* truth) {
  const auto t0 = std::chrono::steady_clock::now();
  Setup st;
  FGC_RETURN_IF_ERROR(BuildSetup(initial, ex, opt, &st));
  const int P = st.P();

  // Start, free set, solve (auto: re-check the joints at the solution once).
  const LinearStartResult start = LinearStart(st);
  std::vector<bool> joint_prior(P, false);
  if (opt.joints == JointTreatment::kFit && opt.joint_prior_rel_sigma > 0)
    for (int i = 0; i < P; ++i) joint_prior[i] = st.is_joint(i);
  std::vector<bool> candidates(P, true);
  std::vector<bool> free = ChooseFreeParameters(st, start.x, candidates);
  std::vector<double> x0 = start.x;
  for (int i = 0; i < P; ++i)
    if (st.is_joint(i) && !free[i]) x0[i] = st.x_file[i];  // held joints: the file's value
  SolveOutcome sol = SolveStage(st, free, joint_prior, x0);
  if (opt.joints == JointTreatment::kAuto && sol.summary.IsSolutionUsable()) {
    std::vector<bool> cand = free;
    for (int i = 0; i < P; ++i)
      if (!st.is_joint(i)) cand[i] = true;
    const std::vector<bool> again = ChooseFreeParameters(st, sol.x, cand);
    if (again != free) {
      free = again;
      std::vector<double> x1 = sol.x;
      for (int i = 0; i < P; ++i)
        if (st.is_joint(i) && !free[i]) x1[i] = st.x_file[i];
      sol = SolveStage(st, free, joint_prior, x1);
    }
  }
  const std::vector<double>& x = sol.x;

  IdentifyResult res;
  const ceres::Solver::Summary& sum = sol.summary;
  res.summary.converged = sum.IsSolutionUsable() && sum.termination_type == ceres::CONVERGENCE;
  res.summary.iterations = static_cast<int>(sum.iterations.size()) - 1;
  res.summary.initial_cost = sum.initial_cost;
  res.summary.final_cost = sum.final_cost;
  res.summary.message = sum.message;
  if (!sum.IsSolutionUsable())
    return util::Status(util::StatusCode::kNoConvergence,
                        ex.source_path + ": stiffness fit failed: " + sum.message);
  res.fitted = initial;
  for (int i = 0; i < P; ++i) SetParameterValue(st.params[i], std::exp(x[i]), &res.fitted);

  // Residuals and sensitivity at the solution (no robust loss).
  const Evaluation ev = EvaluateStage(st, x);
  if (!ev.failed.empty())
    return util::Status(util::StatusCode::kNoConvergence,
                        ev.failed + ": evaluation failed at the solution");
  int n_free = 0;
  for (int i = 0; i < P; ++i) n_free += free[i] ? 1 : 0;
  double sq_mm = 0.0;
  int n_translation = 0;
  for (const Block& b : st.blocks) {
    const Eigen::VectorXd rw = ev.r.segment(b.row0, b.rows());
    const Eigen::MatrixXd Winv = b.W.inverse();
    const Eigen::VectorXd e = Winv * rw;  // predicted - measured
    if (!b.sag) {
      const BenchCase& c = ex.cases[b.index];
      CaseFit cf;
      cf.name = c.name;
      cf.leg = c.leg;
      cf.force_N = c.force_N;
      cf.measured_m = c.measured_displacement_m;
      cf.predicted_m = cf.measured_m + e.head<3>();
      const Eigen::MatrixXd cov = Winv * Winv.transpose();
      cf.sigma_m = cov.diagonal().head<3>().cwiseSqrt();
      if (b.rows() == 6) {
        cf.has_rotation = true;
        cf.measured_rotation_rad = c.measured_rotation_rad;
        cf.predicted_rotation_rad = c.measured_rotation_rad + e.tail<3>();
        cf.sigma_rotation_rad = cov.diagonal().tail<3>().cwiseSqrt();
      }
      cf.whitened_norm = rw.norm();
      sq_mm += e.head<3>().squaredNorm() * 1e6;
      res.cases.push_back(cf);
    } else {
      const SagCase& c = ex.sag_cases[b.index];
      SagCaseFit f;
      f.name = c.name;
      f.climbing_angle_rad = c.climbing_angle_rad;
      f.payload_kg = c.payload_kg;
      f.reference_payload_kg = c.reference_payload_kg;
      f.measured = c.measured_pose_change;
      f.sigma = b.W.diagonal().cwiseInverse();
      f.predicted = f.measured + f.sigma.cwiseProduct(rw);
      f.whitened_norm = rw.norm();
      sq_mm += (f.predicted - f.measured).head<3>().squaredNorm() * 1e6;
      res.sag_cases.push_back(f);
    }
    ++n_translation;
  }
  res.summary.chi2 = ev.chi2;
  res.summary.dof = st.rows - n_free;
  res.summary.rms_residual_mm = std::sqrt(sq_mm / (3.0 * std::max(1, n_translation)));
  const double scale = opt.scale_covariance_by_chi2 && res.summary.dof > 0
                           ? std::max(1.0, ev.chi2 / res.summary.dof)
                           : 1.0;
  res.summary.covariance_scale = scale;

  // Covariance of the free log-parameters.
  std::vector<int> free_idx;
  for (int i = 0; i < P; ++i)
    if (free[i]) free_idx.push_back(i);
  const int F = static_cast<int>(free_idx.size());
  const Eigen::MatrixXd cov_log = sol.cov_log * scale;
  std::vector<std::string> warnings;
  if (F > 0 && !sol.cov_ok)
    warnings.push_back(
        "covariance: the Jacobian at the solution is rank deficient; some fitted parameters are "
        "not determined by the data (see the singular values); standard deviations are reported "
        "as infinite");
  for (int i : free_idx) res.free_names.push_back(st.params[i].name);
  res.correlation = Eigen::MatrixXd::Constant(F, F, kNaN);
  if (sol.cov_ok)
    for (int a = 0; a < F; ++a)
      for (int b = 0; b < F; ++b)
        res.correlation(a, b) = cov_log(a, b) / std::sqrt(cov_log(a, a) * cov_log(b, b));

  // Identifiability from the data alone.
  const Eigen::MatrixXd FI = ev.S.transpose() * ev.S;
  const std::vector<double> prior_info = PriorInfo(st, free, joint_prior);
  for (int i = 0; i < P; ++i) {
    const StiffnessParameter& p = st.params[i];
    ParameterEstimate pe;
    pe.name = p.name;
    pe.unit = p.unit;
    pe.value = std::exp(x[i]);
    pe.initial = std::exp(st.x_file[i]);
    pe.start = std::exp(free[i] ? start.x[i] : st.x_file[i]);
    pe.start_from_data = free[i] && start.from_data[i];
    pe.fixed = !free[i];
    pe.has_prior = prior_info[i] > 0;
    pe.data_rel_std = st.used[i] ? DataRelStd(FI, free, prior_info, i, scale) : kInf;
    if (free[i]) {
      const int a =
          static_cast<int>(std::find(free_idx.begin(), free_idx.end(), i) - free_idx.begin());
      pe.std_log = sol.cov_ok ? std::sqrt(cov_log(a, a)) : kInf;
      pe.std = pe.value * pe.std_log;
      pe.ci95_low = std::exp(x[i] - 1.96 * pe.std_log);
      pe.ci95_high = std::exp(x[i] + 1.96 * pe.std_log);
    } else {
      pe.std = pe.std_log = pe.ci95_low = pe.ci95_high = kNaN;
    }
    pe.identifiable = !pe.fixed && std::isfinite(pe.data_rel_std) &&
                      pe.data_rel_std <= opt.identifiable_max_rel_std && std::isfinite(pe.std_log);
    if (truth) pe.truth = ParameterValue(*truth, p);
    if (p.kind != StiffnessParameter::Kind::kJoint) {
      const model::Link& link = res.fitted.legs[p.leg < 0 ? 0 : p.leg].links[p.index];
      pe.k_N_per_m =
          p.kind == StiffnessParameter::Kind::kLinkEIx ? link.k_x_N_per_m : link.k_z_N_per_m;
    }
    if (!st.used[i]) {
      warnings.push_back(p.name + ": no case loads this parameter's leg; held at the input value");
    } else if (pe.fixed) {
      std::ostringstream os;
      os << p.name << ": held fixed at " << pe.value << " " << p.unit
         << (opt.joints == JointTreatment::kAuto ? " (--joints auto: not identified by the data)"
                                                 : " (not fitted)")
         << "; the data alone would give a relative std of " << pe.data_rel_std
         << (pe.data_rel_std > opt.identifiable_max_rel_std
                 ? " -> UNIDENTIFIABLE by this experiment"
                 : " -> could be fitted");
      warnings.push_back(os.str());
    } else if (!pe.identifiable) {
      std::ostringstream os;
      os << p.name << ": fitted but NOT identifiable from the data (relative std "
         << pe.data_rel_std << " > " << opt.identifiable_max_rel_std
         << "); its value comes from the prior/start";
      warnings.push_back(os.str());
    }
    res.parameters.push_back(pe);
  }

  // Singular directions of S over all parameters the cases touch.
  {
    std::vector<int> cols;
    for (int i = 0; i < P; ++i)
      if (st.used[i]) cols.push_back(i);
    Eigen::MatrixXd Su(st.rows, cols.size());
    for (std::size_t c = 0; c < cols.size(); ++c) Su.col(c) = ev.S.col(cols[c]);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Su, Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    for (int d = 0; d < sv.size(); ++d) {
      SensitivityDirection dir;
      dir.singular_value = sv[d];
      dir.rel_std = sv[d] > 0 ? std::sqrt(scale) / sv[d] : kInf;
      std::vector<std::pair<std::string, double>> comp;
      for (std::size_t c = 0; c < cols.size(); ++c)
        comp.emplace_back(st.params[cols[c]].name, svd.matrixV()(c, d));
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
        warnings.push_back(os.str());
      }
      res.directions.push_back(dir);
    }
  }

  // Fit quality, and the likely cause of a poor fit.
  res.fit_quality = AssessFit(st, ev, n_free);
  FitQuality& q = res.fit_quality;
  if (!q.ok) {
    std::ostringstream os;
    os << "FIT QUALITY: chi2/dof = " << Fmt(q.chi2_per_dof) << " > " << Fmt(opt.max_chi2_per_dof)
       << " (p = " << Fmt(q.p_value, 2) << "): the model does not explain the measurements;"
       << " largest whitened residuals:";
    for (std::size_t k = 0; k < q.worst.size() && k < 3; ++k)
      os << (k ? "," : "") << " " << q.worst[k].name << " " << q.worst[k].component << " "
         << Fmt(q.worst[k].whitened) << " sigma";
    std::vector<std::string> top{os.str()};
    std::vector<int> held;
    for (int i = 0; i < P; ++i)
      if (st.used[i] && st.is_joint(i) && !free[i]) held.push_back(i);
    if (opt.diagnose && !held.empty()) {
      // Refit with the held joints free (no prior), starting from the linear
      // solve's compliance where it saw one.
      std::vector<bool> all_free = free;
      std::vector<double> xr = x;
      for (int i : held) {
        all_free[i] = true;
        if (std::isfinite(start.compliance_log[i])) xr[i] = -start.compliance_log[i];
      }
      const SolveOutcome refit = SolveStage(st, all_free, std::vector<bool>(P, false), xr);
      if (refit.summary.IsSolutionUsable()) {
        const Evaluation ev2 = EvaluateStage(st, refit.x);
        if (ev2.failed.empty()) {
          int nf = 0;
          for (bool b : all_free) nf += b ? 1 : 0;
          const int dof2 = st.rows - nf;
          q.chi2_per_dof_joints_free = dof2 > 0 ? ev2.chi2 / dof2 : kNaN;
          std::ostringstream d;
          std::string names, values;
          for (int i : held) {
            names += (names.empty() ? "" : ", ") + st.params[i].name;
            values += (values.empty() ? "" : ", ") + Fmt(std::exp(refit.x[i]));
          }
          if (q.chi2_per_dof_joints_free <= opt.max_chi2_per_dof) {
            d << "joints held at " << Fmt(std::exp(st.x_file[held[0]])) << " N m/rad (" << names
              << ") but the data show joint compliance: chi2/dof " << Fmt(q.chi2_per_dof) << " -> "
              << Fmt(q.chi2_per_dof_joints_free) << " with --joints fit (" << values << " N m/rad)";
          } else {
            d << "freeing the held joints (" << names << ") does not explain the data either"
              << " (chi2/dof " << Fmt(q.chi2_per_dof) << " -> " << Fmt(q.chi2_per_dof_joints_free)
              << "): check the loads, the tag mounting, the geometry, and the stated sigmas";
          }
          q.diagnosis = d.str();
          top.push_back(q.diagnosis);
        }
      }
    } else if (q.diagnosis.empty()) {
      q.diagnosis =
          "every touched parameter was fitted: check the loads (mass, direction), the tag "
          "mounting, the robot geometry, and the stated sigmas";
      top.push_back(q.diagnosis);
    }
    warnings.insert(warnings.begin(), top.begin(), top.end());
  }
  res.warnings = std::move(warnings);
  res.summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

// ---- Static-bias scale (variance components) --------------------------------
// Case covariance = N + lambda S (N: frame noise + floor, S: the static part the
// measurement stated, lambda = 1 as stated). Given the residuals e_i of a fit,
// lambda solves sum_i e_i^T (N_i + lambda S_i)^-1 e_i = dof share of the rows
// (decreasing in lambda: bisection on log lambda).
double SolveStaticScale(const std::vector<Eigen::Vector3d>& e,
                        const std::vector<Eigen::Matrix3d>& N,
                        const std::vector<Eigen::Matrix3d>& S, double dof_share, double max_scale) {
  auto g = [&](double lambda) {
    double chi2 = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i)
      chi2 += e[i].dot((N[i] + lambda * S[i]).ldlt().solve(e[i]));
    return chi2 - dof_share;
  };
  const double lo_scale = 1e-3;
  if (g(lo_scale) <= 0) return 0.0;  // even without a static part the residuals are small
  if (g(max_scale) >= 0) return max_scale;
  double lo = std::log(lo_scale), hi = std::log(max_scale);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(std::exp(mid)) > 0 ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

}  // namespace

util::Expected<IdentifyResult> Identify(const model::RobotModel& initial, const Experiment& ex,
                                        const IdentifyOptions& opt,
                                        const model::RobotModel* truth) {
  detail::QuietCeresLogging();
  FGC_RETURN_IF_ERROR(CheckInputs(initial, ex, opt));
  if (!(opt.max_static_bias_scale > 0) || opt.static_bias_iterations < 1)
    return util::InvalidArgument(
        "max_static_bias_scale, static_bias_iterations: expected > 0 and >= 1");
  bool any_static = false;
  for (const BenchCase& c : ex.cases)
    any_static = any_static || c.measurement_static_cov_m2.norm() > 0 ||
                 (c.has_rotation && c.rotation_static_cov_rad2.norm() > 0);
  if (!opt.estimate_static_bias || !any_static) return IdentifyOnce(initial, ex, opt, truth);

  const auto t0 = std::chrono::steady_clock::now();
  Experiment w = ex;
  double lambda_d = 1.0, lambda_r = 1.0;
  util::Expected<IdentifyResult> res = IdentifyOnce(initial, w, opt, truth);
  for (int it = 0; it < opt.static_bias_iterations && res.ok(); ++it) {
    // Residuals per kind, noise and static parts (the stated covariances).
    std::vector<Eigen::Vector3d> ed, er;
    std::vector<Eigen::Matrix3d> Nd, Sd, Nr, Sr;
    for (std::size_t k = 0; k < ex.cases.size(); ++k) {
      const BenchCase& c = ex.cases[k];
      const CaseFit& f = res->cases[k];
      const Eigen::MatrixXd W = CaseWhitening(ex, c);
      const Eigen::MatrixXd cov = (W.transpose() * W).inverse();
      ed.push_back(f.predicted_m - f.measured_m);
      Sd.push_back(c.measurement_static_cov_m2);
      Nd.push_back(cov.topLeftCorner<3, 3>() - c.measurement_static_cov_m2);
      if (c.has_rotation) {
        er.push_back(f.predicted_rotation_rad - f.measured_rotation_rad);
        Sr.push_back(c.rotation_static_cov_rad2);
        Nr.push_back(cov.bottomRightCorner<3, 3>() - c.rotation_static_cov_rad2);
      }
    }
    const int rows =
        3 * static_cast<int>(ed.size() + er.size()) + 6 * static_cast<int>(ex.sag_cases.size());
    const double dof = res->summary.dof;
    const double new_d =
        SolveStaticScale(ed, Nd, Sd, dof * 3.0 * ed.size() / rows, opt.max_static_bias_scale);
    const double new_r = er.empty() ? 1.0
                                    : SolveStaticScale(er, Nr, Sr, dof * 3.0 * er.size() / rows,
                                                       opt.max_static_bias_scale);
    const bool settled = std::abs(new_d - lambda_d) <= 0.02 * std::max(lambda_d, 0.05) &&
                         std::abs(new_r - lambda_r) <= 0.02 * std::max(lambda_r, 0.05);
    lambda_d = new_d;
    lambda_r = new_r;
    if (settled && it > 0) break;
    for (std::size_t k = 0; k < ex.cases.size(); ++k) {
      const BenchCase& c = ex.cases[k];
      BenchCase& cw = w.cases[k];
      if (c.measurement_cov_m2.norm() > 0)
        cw.measurement_cov_m2 =
            c.measurement_cov_m2 + (lambda_d - 1.0) * c.measurement_static_cov_m2;
      if (c.has_rotation && c.rotation_cov_rad2.norm() > 0)
        cw.rotation_cov_rad2 = c.rotation_cov_rad2 + (lambda_r - 1.0) * c.rotation_static_cov_rad2;
    }
    res = IdentifyOnce(initial, w, opt, truth);
  }
  FGC_RETURN_IF_ERROR(res);
  IdentifyResult out = std::move(res).value();
  out.summary.static_bias_estimated = true;
  out.summary.static_bias_scale_displacement = lambda_d;
  out.summary.static_bias_scale_rotation = lambda_r;
  for (double l : {lambda_d, lambda_r})
    if (l >= opt.max_static_bias_scale) {
      out.warnings.push_back(
          "static tag-bias scale at its cap " + Fmt(opt.max_static_bias_scale) +
          ": the residuals are larger than the tag noise explains (see fit_quality)");
      break;
    }
  out.summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

util::Status CheckIdentifiable(const std::string& experiment_path, const Experiment& ex,
                               const IdentifyOptions& opt, const IdentifyResult& res) {
  std::string names;
  double worst = 0;
  for (const ParameterEstimate& p : res.parameters)
    if (!p.fixed && !p.identifiable && !p.has_prior) {
      names += (names.empty() ? "" : ", ") + p.name;
      worst = std::max(worst, p.data_rel_std);
    }
  if (names.empty()) return util::Status::Ok();
  const FitQuality& q = res.fit_quality;
  // Blame the experiment only when the Jacobian, not the model, is at fault.
  const std::string cause =
      q.ok ? "expected loads in several directions and configurations (all parallel?), see "
             "fgc plan-experiment"
           : "the model does not explain the measurements either (chi2/dof " +
                 util::FormatDouble(q.chi2_per_dof, 3) + " > " +
                 util::FormatDouble(opt.max_chi2_per_dof, 3) + ")" +
                 (q.diagnosis.empty() ? std::string() : ": " + q.diagnosis);
  return util::InvalidArgument(experiment_path + ": fitted parameters not identifiable from the " +
                               std::to_string(ex.cases.size() + ex.sag_cases.size()) +
                               " cases: " + names + " (relative std from the data up to " +
                               util::FormatDouble(worst, 3) + " > " +
                               util::FormatDouble(opt.identifiable_max_rel_std, 3) + "); " + cause +
                               "; --allow-unidentifiable writes the fit anyway");
}

}  // namespace fgc::calib
