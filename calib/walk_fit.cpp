// Walking-log fit as named stages (after calib/identify.cpp):
//   CheckInputs -> BuildSetup (parameters, start, priors) -> start curve ->
//   SearchStart (phase shift / mount yaw grid, offsets in closed form) ->
//   Sensitivity (stiffness Jacobian, nuisance projected out, SVD) -> choose
//   the fitted stiffness directions -> SolveStage (Ceres LM, robust loss) ->
//   EvaluateStage (whitened residuals and Jacobian, no loss) -> covariance ->
//   identifiability at the solution (refit when the fitted set changes) ->
//   fit quality and diagnosis -> per-log results.
#include "fgc/calib/walk_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

#include "fgc/calib/linear_algebra.h"
#include "fgc/calib/solver_options.h"
#include "fgc/model/leg_ik.h"
#include "fgc/model/robot_sag.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"

namespace fgc::calib {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Fmt(double v, int digits = 3) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

// Wraps into [0, T).
double WrapPeriod(double t, double T) {
  double w = std::fmod(t, T);
  if (w < 0) w += T;
  if (w >= T) w -= T;
  return w;
}
// Wraps into (-T/2, T/2].
double WrapCentred(double t, double T) {
  double w = WrapPeriod(t, T);
  return w > 0.5 * T ? w - T : w;
}
}  // namespace

// ============================================================ AttitudeCurve

void AttitudeCurve::Finalize() {
  cumulative_.assign(segments.size(), {});
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Segment& g = segments[s];
    cumulative_[s].resize(g.t_s.size());
    cumulative_[s][0] = acc;
    for (std::size_t k = 1; k < g.t_s.size(); ++k) {
      acc += 0.5 * (g.t_s[k] - g.t_s[k - 1]) * (g.rpy_rad[k] + g.rpy_rad[k - 1]);
      cumulative_[s][k] = acc;
    }
  }
  total_ = acc;
}

namespace {
// Segment containing t in [0, T) (last one whose start <= t).
std::size_t FindSegment(const std::vector<AttitudeCurve::Segment>& segs, double t) {
  std::size_t lo = 0, hi = segs.size();
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (segs[mid].start_s <= t ? lo : hi) = mid;
  }
  return lo;
}
// Knot interval k (t_s[k] <= t <= t_s[k+1]) within a segment.
std::size_t FindKnot(const std::vector<double>& ts, double t) {
  auto it = std::upper_bound(ts.begin(), ts.end(), t);
  std::size_t k = it == ts.begin() ? 0 : static_cast<std::size_t>(it - ts.begin()) - 1;
  return std::min(k, ts.size() - 2);
}
}  // namespace

Eigen::Vector3d AttitudeCurve::At(double t_s) const {
  const double t = WrapPeriod(t_s, period_s);
  const Segment& g = segments[FindSegment(segments, t)];
  const std::size_t k = FindKnot(g.t_s, t);
  const double h = g.t_s[k + 1] - g.t_s[k];
  const double w = h > 0 ? std::clamp((t - g.t_s[k]) / h, 0.0, 1.0) : 0.0;
  return (1 - w) * g.rpy_rad[k] + w * g.rpy_rad[k + 1];
}

Eigen::Vector3d AttitudeCurve::IntegralTo(double t_s) const {
  const double t = std::clamp(t_s, 0.0, period_s);
  if (t >= period_s) return total_;
  const std::size_t s = FindSegment(segments, t);
  const Segment& g = segments[s];
  const std::size_t k = FindKnot(g.t_s, t);
  const double h = g.t_s[k + 1] - g.t_s[k];
  const double u = std::clamp(t - g.t_s[k], 0.0, h);
  const double w = h > 0 ? u / h : 0.0;
  const Eigen::Vector3d v_t = (1 - w) * g.rpy_rad[k] + w * g.rpy_rad[k + 1];
  return cumulative_[s][k] + 0.5 * u * (g.rpy_rad[k] + v_t);
}

Eigen::Vector3d AttitudeCurve::Mean(double a_s, double b_s) const {
  auto G = [&](double x) {
    const double n = std::floor(x / period_s);
    return Eigen::Vector3d(n * total_ + IntegralTo(x - n * period_s));
  };
  if (!(b_s > a_s)) return At(a_s);
  return (G(b_s) - G(a_s)) / (b_s - a_s);
}

Eigen::Vector3d AttitudeCurve::BinnedPeakToPeak(int bins) const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  const double w = period_s / bins;
  for (int b = 0; b < bins; ++b) {
    const Eigen::Vector3d m = Mean(b * w, (b + 1) * w);
    lo = lo.cwiseMin(m);
    hi = hi.cwiseMax(m);
  }
  return hi - lo;
}

AttitudeCurve AttitudeCurve::Combine(double a, const AttitudeCurve& other, double b) const {
  AttitudeCurve out = *this;
  for (std::size_t s = 0; s < out.segments.size(); ++s)
    for (std::size_t k = 0; k < out.segments[s].rpy_rad.size(); ++k)
      out.segments[s].rpy_rad[k] = a * segments[s].rpy_rad[k] + b * other.segments[s].rpy_rad[k];
  out.Finalize();
  return out;
}

// ============================================================ WalkModel

util::Status WalkModelOptions::Validate() const {
  return util::OptionsCheck()
      .Nested("table", table.Validate())
      .Positive("max_knot_spacing_s", max_knot_spacing_s, "s");
}

util::Expected<WalkModel> WalkModel::Create(const model::RobotModel& robot, const Gait& gait,
                                            const WalkModelOptions& options,
                                            const model::RobotModel* table_robot) {
  FGC_RETURN_IF_ERROR(options.Validate());
  if (gait.num_legs() != robot.num_legs())
    return util::InvalidArgument("walk model: the gait has " + std::to_string(gait.num_legs()) +
                                 " legs, the robot " + std::to_string(robot.num_legs()));
  const model::RobotModel& trobot = table_robot ? *table_robot : robot;
  if (trobot.num_legs() != robot.num_legs())
    return util::InvalidArgument("walk model: the table robot has " +
                                 std::to_string(trobot.num_legs()) + " legs, the robot " +
                                 std::to_string(robot.num_legs()));
  WalkModel m(gait);
  m.options_ = options;
  m.num_legs_ = robot.num_legs();
  CompensationTableOptions to = options.table;
  to.online = false;
  to.compensator.enabled = true;
  util::Expected<CompensationTable> table = BuildCompensationTable(trobot, gait, to);
  if (!table.ok())
    return util::Status(table.status().code(), "walk model: FGC table of " + trobot.name + ": " +
                                                   table.status().message());
  m.table_ = std::move(table).value();
  const double T = gait.period_s();
  const int n = robot.num_legs();
  std::vector<Eigen::VectorXd> q_ik(n);
  for (int i = 0; i < n; ++i) q_ik[i] = Eigen::VectorXd::Zero(robot.legs[i].num_joints());
  for (int cond = 0; cond < 2; ++cond) {
    std::vector<double> bp;
    for (const GaitPhase& ph : gait.phases()) bp.push_back(ph.start_s);
    if (cond == 1)
      for (const TableSample& s : m.table_.samples) bp.push_back(s.t_s);
    std::sort(bp.begin(), bp.end());
    std::vector<double> uniq;
    for (double t : bp)
      if (t >= 0 && t < T && (uniq.empty() || t - uniq.back() > 1e-9)) uniq.push_back(t);
    if (uniq.empty() || uniq.front() > 1e-9) uniq.insert(uniq.begin(), 0.0);
    for (std::size_t k = 0; k < uniq.size(); ++k) {
      const double a = uniq[k], b = k + 1 < uniq.size() ? uniq[k + 1] : T;
      m.segments_[cond].emplace_back(a, b);
      const int pts =
          std::max(2, static_cast<int>(std::ceil((b - a) / options.max_knot_spacing_s - 1e-9)) + 1);
      const double eps = std::min(1e-7, 1e-3 * (b - a));
      for (int j = 0; j < pts; ++j) {
        Knot kn;
        kn.segment = static_cast<int>(k);
        kn.t_s = a + (b - a) * j / (pts - 1);
        const double te = j == pts - 1 ? b - eps : kn.t_s;  // the segment's own stance set
        const StanceSet st = gait.Stance(te);
        kn.stance.resize(n);
        kn.anchors_m.resize(n);
        kn.q_cmd_rad[0].resize(n);
        const TableSample& sample = m.table_.samples[m.table_.SampleAt(te)];
        for (int i = 0; i < n; ++i) {
          kn.stance[i] = st.Has(i);
          kn.anchors_m[i] = gait.Foot(i, te);
          util::Status s = model::SolveRigidIk(robot.legs[i], kn.anchors_m[i],
                                               options.table.compensator.ik, &q_ik[i]);
          if (!s.ok())
            return util::Status(s.code(), "walk model: t = " + util::FormatDouble(te, 6) +
                                              " s, leg " + robot.legs[i].name + ": " + s.message());
          kn.q_cmd_rad[0][i] = q_ik[i];
        }
        if (cond == 1) {
          kn.q_cmd_rad[1] = kn.q_cmd_rad[0];
          for (int i = 0; i < n; ++i)
            if (kn.stance[i]) kn.q_cmd_rad[1][i] += sample.legs[i].dq_rad;
        }
        m.knots_[cond].push_back(std::move(kn));
      }
    }
  }
  return m;
}

std::vector<double> WalkModel::Breakpoints(bool fgc) const {
  std::vector<double> out;
  for (const auto& s : segments_[fgc ? 1 : 0]) out.push_back(s.first);
  return out;
}

util::Expected<AttitudeCurve> WalkModel::Predict(const model::RobotModel& robot, bool fgc) const {
  if (robot.num_legs() != num_legs_)
    return util::InvalidArgument("walk model: robot " + robot.name + " has " +
                                 std::to_string(robot.num_legs()) + " legs, the model " +
                                 std::to_string(num_legs_));
  const int cond = fgc ? 1 : 0;
  AttitudeCurve c;
  c.period_s = gait_.period_s();
  for (const auto& [a, b] : segments_[cond]) {
    AttitudeCurve::Segment g;
    g.start_s = a;
    g.end_s = b;
    c.segments.push_back(g);
  }
  model::SagOptions so;
  so.climbing_angle_rad = options_.table.compensator.forces.climbing_angle_rad;
  so.tolerance = 1e-10;
  so.max_iterations = 100;
  model::SagProblem pb;
  for (const Knot& kn : knots_[cond]) {
    pb.q_cmd_rad = kn.q_cmd_rad[cond];
    pb.stance = kn.stance;
    pb.nominal_body_p_anchor_m = kn.anchors_m;
    util::Expected<model::SagResult> r = model::SolveSag(robot, pb, so);
    if (!r.ok())
      return util::Status(r.status().code(),
                          "walk model: sag at t = " + util::FormatDouble(kn.t_s, 6) +
                              " s: " + r.status().message());
    AttitudeCurve::Segment& g = c.segments[kn.segment];
    g.t_s.push_back(kn.t_s);
    g.rpy_rad.push_back(r->rpy_rad);
  }
  c.Finalize();
  return c;
}

// ============================================================ fit

util::Status WalkFitOptions::Validate() const {
  return util::OptionsCheck()
      .Nested("model", model.Validate())
      .Positive("loss_scale_deg", loss_scale_deg, "deg")
      .Finite("mount_yaw_rad", mount_yaw_rad, "rad")
      .Positive("search_step_s", search_step_s, "s")
      .Positive("identifiable_max_rel_std", identifiable_max_rel_std)
      .Positive("prior_rel_sigma", prior_rel_sigma)
      .Positive("max_chi2_per_dof", max_chi2_per_dof)
      .That(fd_log_step > 0 && fd_log_step < 0.5, "fd_log_step", "a step in (0, 0.5)",
            util::FormatNumber(fd_log_step))
      .AtLeast("max_iterations", max_iterations, 1)
      .Positive("function_tolerance", function_tolerance)
      .Positive("parameter_tolerance", parameter_tolerance);
}

util::Status SyntheticWalkOptions::Validate() const {
  return util::OptionsCheck()
      .That(rest_s > 0.6 && std::isfinite(rest_s), "rest_s",
            "a rest > 0.6 s (the onset detection needs it)", util::FormatNumber(rest_s))
      .AtLeast("cycles", cycles, 1)
      .NonNegative("rest_after_s", rest_after_s, "s")
      .Positive("sample_rate_hz", sample_rate_hz, "Hz")
      .NonNegative("noise_rad", noise_rad, "rad")
      .NonNegative("gyro_noise_rad_s", gyro_noise_rad_s, "rad/s")
      .Finite("start_phase_s", start_phase_s, "s")
      .NonNegative("clock_jitter_s", clock_jitter_s, "s")
      .Finite("mount_roll_rad", mount_roll_rad, "rad")
      .Finite("mount_pitch_rad", mount_pitch_rad, "rad")
      .Finite("mount_yaw_rad", mount_yaw_rad, "rad")
      .Finite("yaw_drift_rad_s", yaw_drift_rad_s, "rad/s");
}

std::string WalkFitSummary::BriefReport() const {
  std::ostringstream os;
  os << (converged ? "converged" : "NOT converged") << " in " << iterations << " iterations, cost "
     << Fmt(initial_cost, 4) << " -> " << Fmt(final_cost, 4) << ", chi2/dof " << Fmt(chi2, 4) << "/"
     << dof << ", " << fitted_stiffness_directions
     << (prior ? " stiffness parameters (with prior)" : " stiffness combinations") << " fitted, "
     << model_evaluations << " model curves, " << Fmt(solve_time_s, 3) << " s";
  return os.str();
}

namespace {

// Nuisance values of one log (SI) in the parameter blocks' layout.
struct Nuisance {
  double off[3] = {0, 0, 0};  // roll, pitch, yaw offset (rad)
  double shift = 0;           // s
  double drift = 0;           // rad/s (correction to the analysis' line)
};

struct Setup {
  const model::RobotModel* initial = nullptr;
  const WalkModel* model = nullptr;
  const std::vector<WalkLog>* logs = nullptr;
  const WalkFitOptions* opt = nullptr;
  const WalkPrior* prior = nullptr;
  std::vector<StiffnessParameter> params;
  Eigen::VectorXd log_file, log_start;        // initial robot's values; the fit's start
  Eigen::VectorXd prior_mu, prior_inv_sigma;  // inv_sigma 0 = no prior on it
  bool need[2] = {false, false};
  int axes = 2;
  int rows = 0;
  int P() const { return static_cast<int>(params.size()); }
  const WalkLog& log(int l) const { return (*logs)[l]; }
  int L() const { return static_cast<int>(logs->size()); }
};

model::RobotModel RobotAt(const Setup& st, const Eigen::VectorXd& log_theta) {
  model::RobotModel r = *st.initial;
  for (int i = 0; i < st.P(); ++i) SetParameterValue(st.params[i], std::exp(log_theta[i]), &r);
  return r;
}

// The predicted curves at log theta = log_start + B c, with derivative curves
// along B's columns (central differences), for the conditions the logs need.
// Cached for the last c: Ceres evaluates every bin's block at the same point.
class CurveSource {
 public:
  CurveSource(const Setup& st, Eigen::MatrixXd basis) : st_(st), B_(std::move(basis)) {}
  int dims() const { return static_cast<int>(B_.cols()); }
  const Eigen::MatrixXd& basis() const { return B_; }
  Eigen::VectorXd LogTheta(const double* c) const {
    Eigen::VectorXd x = st_.log_start;
    for (int j = 0; j < dims(); ++j) x += B_.col(j) * c[j];
    return x;
  }
  // false when a sag solve failed (the step is rejected).
  bool Get(const double* c, bool derivs) const {
    const Eigen::VectorXd key = Eigen::Map<const Eigen::VectorXd>(c, dims());
    if (!valid_ || key.size() != key_.size() || key != key_) {
      valid_ = false;
      have_derivs_ = false;
      key_ = key;
      if (!Compute(LogTheta(c), curve_)) return false;
      valid_ = true;
    }
    if (derivs && !have_derivs_) {
      for (int cond = 0; cond < 2; ++cond) d_[cond].assign(dims(), AttitudeCurve{});
      const double h = st_.opt->fd_log_step;
      for (int j = 0; j < dims(); ++j) {
        AttitudeCurve plus[2], minus[2];
        const Eigen::VectorXd x = LogTheta(c);
        if (!Compute(x + h * B_.col(j), plus) || !Compute(x - h * B_.col(j), minus)) return false;
        for (int cond = 0; cond < 2; ++cond)
          if (st_.need[cond]) d_[cond][j] = plus[cond].Combine(0.5 / h, minus[cond], -0.5 / h);
      }
      have_derivs_ = true;
    }
    return true;
  }
  const AttitudeCurve& curve(bool fgc) const { return curve_[fgc ? 1 : 0]; }
  const AttitudeCurve& deriv(bool fgc, int j) const { return d_[fgc ? 1 : 0][j]; }
  int evaluations() const { return evaluations_; }
  // Curves at an arbitrary log theta (no caching).
  bool Compute(const Eigen::VectorXd& log_theta, AttitudeCurve out[2]) const {
    const model::RobotModel r = RobotAt(st_, log_theta);
    for (int cond = 0; cond < 2; ++cond) {
      if (!st_.need[cond]) continue;
      util::Expected<AttitudeCurve> c = st_.model->Predict(r, cond == 1);
      ++evaluations_;
      if (!c.ok()) {
        last_error_ = c.status().message();
        return false;
      }
      out[cond] = std::move(c).value();
    }
    return true;
  }
  const std::string& last_error() const { return last_error_; }

 private:
  const Setup& st_;
  Eigen::MatrixXd B_;
  mutable bool valid_ = false, have_derivs_ = false;
  mutable Eigen::VectorXd key_;
  mutable AttitudeCurve curve_[2];
  mutable std::vector<AttitudeCurve> d_[2];
  mutable int evaluations_ = 0;
  mutable std::string last_error_;
};

// Model window of a bin in the model's gait time (before the shift).
std::pair<double, double> BinWindow(const Setup& st, const WalkLog& log,
                                    const analysis::PhaseBin& b) {
  const double scale = st.model->gait().period_s() / log.phases.period_s;
  return {b.window_start_s * scale, b.window_end_s * scale};
}

// Prediction of one bin (roll, pitch, yaw) and its derivatives w.r.t. the
// nuisance: d_off (identity, implicit), d_shift, d_drift (yaw only), d_psi.
struct BinEval {
  Eigen::Vector3d model = Eigen::Vector3d::Zero();  // bin mean of the curve (shifted)
  Eigen::Vector3d pred = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_shift = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_psi = Eigen::Vector3d::Zero();
  double d_drift = 0;  // yaw row
};

Eigen::Vector3d Rotate(const Eigen::Vector3d& m, double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * m[0] + s * m[1], -s * m[0] + c * m[1], m[2]};
}
Eigen::Vector3d RotateDerivative(const Eigen::Vector3d& m, double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {-s * m[0] + c * m[1], -c * m[0] - s * m[1], 0.0};
}

BinEval EvalBin(const Setup& st, const WalkLog& log, const analysis::PhaseBin& b,
                const AttitudeCurve& f, const Nuisance& nu, double psi) {
  BinEval e;
  auto [a0, b0] = BinWindow(st, log, b);
  const double a = a0 + nu.shift, bb = b0 + nu.shift;
  e.model = f.Mean(a, bb);
  const Eigen::Vector3d r = Rotate(e.model, psi);
  e.pred = r + Eigen::Vector3d(nu.off[0], nu.off[1], nu.off[2]);
  e.pred[2] += nu.drift * b.mean_time_s;
  e.d_shift = Rotate((f.At(bb) - f.At(a)) / (bb - a), psi);
  e.d_psi = RotateDerivative(e.model, psi);
  e.d_drift = b.mean_time_s;
  return e;
}

Eigen::Vector3d Measured(const analysis::PhaseBin& b) {
  return {b.mean_rad[0], b.mean_rad[1], b.mean_rad[2]};
}
Eigen::Vector3d Sigma(const analysis::PhaseBin& b) {
  return {b.sigma_rad[0], b.sigma_rad[1], b.sigma_rad[2]};
}

// ---- Parameter vector: [c (m)] [per log: off (axes), shift, (drift)] [psi]
struct Layout {
  int m = 0, axes = 2, L = 0;
  bool yaw = false;
  int per_log() const { return axes + 1 + (yaw ? 1 : 0); }
  int off(int l) const { return m + l * per_log(); }
  int shift(int l) const { return off(l) + axes; }
  int drift(int l) const { return shift(l) + 1; }
  int psi() const { return m + L * per_log(); }
  int size() const { return psi() + 1; }
};

Nuisance NuisanceOf(const Layout& lay, const std::vector<double>& x, int l) {
  Nuisance n;
  for (int a = 0; a < lay.axes; ++a) n.off[a] = x[lay.off(l) + a];
  n.shift = x[lay.shift(l)];
  if (lay.yaw) n.drift = x[lay.drift(l)];
  return n;
}

// One bin of one log: residuals W (pred - meas), axes rows. Parameter blocks:
// [c] (if m > 0), off (axes), shift (1), [drift (1)], psi (1).
class WalkBinCost : public ceres::CostFunction {
 public:
  WalkBinCost(const Setup& st, const CurveSource& src, const Layout& lay, int log, int bin)
      : st_(st), src_(src), lay_(lay), l_(log), b_(bin) {
    if (lay.m > 0) mutable_parameter_block_sizes()->push_back(lay.m);
    mutable_parameter_block_sizes()->push_back(lay.axes);
    mutable_parameter_block_sizes()->push_back(1);
    if (lay.yaw) mutable_parameter_block_sizes()->push_back(1);
    mutable_parameter_block_sizes()->push_back(1);
    set_num_residuals(lay.axes);
  }
  bool Evaluate(double const* const* p, double* residuals, double** jac) const override {
    const WalkLog& log = st_.log(l_);
    const analysis::PhaseBin& bin = log.phases.bins[b_];
    int k = 0;
    const double* c = lay_.m > 0 ? p[k++] : nullptr;
    const double* off = p[k++];
    const double* shift = p[k++];
    const double* drift = lay_.yaw ? p[k++] : nullptr;
    const double* psi = p[k++];
    const bool need_c = c && jac && jac[0];
    static const double kNoC = 0.0;
    if (!src_.Get(c ? c : &kNoC, need_c)) return false;
    Nuisance nu;
    for (int a = 0; a < lay_.axes; ++a) nu.off[a] = off[a];
    nu.shift = shift[0];
    nu.drift = drift ? drift[0] : 0.0;
    const AttitudeCurve& f = src_.curve(log.fgc);
    const BinEval e = EvalBin(st_, log, bin, f, nu, psi[0]);
    const Eigen::Vector3d meas = Measured(bin), sig = Sigma(bin);
    for (int a = 0; a < lay_.axes; ++a) residuals[a] = (e.pred[a] - meas[a]) / sig[a];
    if (!jac) return true;
    int blk = 0;
    auto [a0, b0] = BinWindow(st_, log, bin);
    if (lay_.m > 0) {
      if (jac[blk])
        for (int j = 0; j < lay_.m; ++j) {
          const Eigen::Vector3d d =
              Rotate(src_.deriv(log.fgc, j).Mean(a0 + nu.shift, b0 + nu.shift), psi[0]);
          for (int a = 0; a < lay_.axes; ++a) jac[blk][a * lay_.m + j] = d[a] / sig[a];
        }
      ++blk;
    }
    if (jac[blk])
      for (int a = 0; a < lay_.axes; ++a)
        for (int q = 0; q < lay_.axes; ++q)
          jac[blk][a * lay_.axes + q] = a == q ? 1.0 / sig[a] : 0.0;
    ++blk;
    if (jac[blk])
      for (int a = 0; a < lay_.axes; ++a) jac[blk][a] = e.d_shift[a] / sig[a];
    ++blk;
    if (lay_.yaw) {
      if (jac[blk])
        for (int a = 0; a < lay_.axes; ++a) jac[blk][a] = a == 2 ? e.d_drift / sig[a] : 0.0;
      ++blk;
    }
    if (jac[blk])
      for (int a = 0; a < lay_.axes; ++a) jac[blk][a] = e.d_psi[a] / sig[a];
    return true;
  }

 private:
  const Setup& st_;
  const CurveSource& src_;
  Layout lay_;
  int l_, b_;
};

// Log-normal prior on log theta = log_start + B c: r_i = (x_i - mu_i) / sigma_i.
class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(const Setup& st, const CurveSource& src, std::vector<int> rows)
      : st_(st), src_(src), rows_(std::move(rows)) {
    mutable_parameter_block_sizes()->push_back(src.dims());
    set_num_residuals(static_cast<int>(rows_.size()));
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    const Eigen::VectorXd x = src_.LogTheta(p[0]);
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const int i = rows_[k];
      r[k] = (x[i] - st_.prior_mu[i]) * st_.prior_inv_sigma[i];
      if (jac && jac[0])
        for (int j = 0; j < src_.dims(); ++j)
          jac[0][k * src_.dims() + j] = src_.basis()(i, j) * st_.prior_inv_sigma[i];
    }
    return true;
  }

 private:
  const Setup& st_;
  const CurveSource& src_;
  std::vector<int> rows_;
};

// ---- Stage 1: inputs
util::Status CheckInputs(const model::RobotModel& initial, const WalkModel& model,
                         const std::vector<WalkLog>& logs, const WalkFitOptions& opt,
                         const WalkPrior* prior) {
  FGC_RETURN_IF_ERROR(opt.Validate());
  if (logs.empty()) return util::InvalidArgument("walk fit: no logs");
  for (const WalkLog& l : logs) {
    if (l.phases.bins.empty() || !(l.phases.period_s > 0))
      return util::InvalidArgument(l.name + ": no phase-resolved attitude (fold the log first)");
    for (const analysis::PhaseBin& b : l.phases.bins)
      for (int a = 0; a < 3; ++a)
        if (!(b.sigma_rad[a] > 0) || !std::isfinite(b.mean_rad[a]))
          return util::InvalidArgument(l.name + ": phase bin at " +
                                       util::FormatDouble(b.centre_s(), 4) +
                                       " s has no finite mean or a zero sigma");
  }
  if (initial.num_legs() != model.gait().num_legs())
    return util::InvalidArgument("walk fit: robot " + initial.name + " has " +
                                 std::to_string(initial.num_legs()) + " legs, the gait " +
                                 std::to_string(model.gait().num_legs()));
  if (prior && prior->robot.num_legs() != initial.num_legs())
    return util::InvalidArgument(prior->source + ": prior robot has " +
                                 std::to_string(prior->robot.num_legs()) + " legs, the robot " +
                                 std::to_string(initial.num_legs()));
  return util::Status::Ok();
}

// ---- Stage 2: parameters, start, priors
util::Status BuildSetup(const model::RobotModel& initial, const WalkModel& model,
                        const std::vector<WalkLog>& logs, const WalkFitOptions& opt,
                        const WalkPrior* prior, Setup* st) {
  st->initial = &initial;
  st->model = &model;
  st->logs = &logs;
  st->opt = &opt;
  st->prior = prior;
  st->params = MakeStiffnessParameters(initial, ParameterScope::kShared);
  const int P = st->P();
  st->log_file.resize(P);
  st->log_start.resize(P);
  st->prior_mu = Eigen::VectorXd::Zero(P);
  st->prior_inv_sigma = Eigen::VectorXd::Zero(P);
  for (int i = 0; i < P; ++i) {
    const double v = ParameterValue(initial, st->params[i]);
    if (!(v > 0) || !std::isfinite(v))
      return util::InvalidArgument(initial.source_path + ": parameter " + st->params[i].name +
                                   " must be positive and finite, got " + std::to_string(v));
    st->log_file[i] = std::log(v);
    st->log_start[i] = st->log_file[i];
    if (prior) {
      const double pv = ParameterValue(prior->robot, st->params[i]);
      if (!(pv > 0) || !std::isfinite(pv))
        return util::InvalidArgument(prior->source + ": parameter " + st->params[i].name +
                                     " must be positive and finite, got " + std::to_string(pv));
      st->prior_mu[i] = std::log(pv);
      auto it = prior->std_log.find(st->params[i].name);
      const double s = it != prior->std_log.end() && std::isfinite(it->second) && it->second > 0
                           ? it->second
                           : opt.prior_rel_sigma;
      st->prior_inv_sigma[i] = 1.0 / s;
      st->log_start[i] = st->prior_mu[i];
    }
  }
  st->axes = opt.fit_yaw ? 3 : 2;
  st->rows = 0;
  for (const WalkLog& l : logs) {
    st->need[l.fgc ? 1 : 0] = true;
    st->rows += st->axes * static_cast<int>(l.phases.bins.size());
  }
  return util::Status::Ok();
}

// Closed-form offsets (and yaw drift) of one log at a shift and psi; returns
// the weighted sum of squares.
double FitOffsets(const Setup& st, const WalkLog& log, const AttitudeCurve& f, double psi,
                  Nuisance* nu) {
  const int B = static_cast<int>(log.phases.bins.size());
  std::vector<Eigen::Vector3d> rot(B);
  for (int b = 0; b < B; ++b) {
    Nuisance z;
    z.shift = nu->shift;
    rot[b] = EvalBin(st, log, log.phases.bins[b], f, z, psi).pred;
  }
  double cost = 0;
  for (int a = 0; a < st.axes; ++a) {
    // Weighted least squares of e_b = meas - rot: offset (+ drift * tau for yaw).
    double sw = 0, swe = 0, swt = 0, swtt = 0, swte = 0;
    for (int b = 0; b < B; ++b) {
      const analysis::PhaseBin& pb = log.phases.bins[b];
      const double w = 1.0 / (pb.sigma_rad[a] * pb.sigma_rad[a]);
      const double e = pb.mean_rad[a] - rot[b][a], t = pb.mean_time_s;
      sw += w, swe += w * e, swt += w * t, swtt += w * t * t, swte += w * t * e;
    }
    double off = st.opt->fit_offsets ? swe / sw : 0.0, drift = 0;
    if (a == 2 && st.opt->fit_offsets) {
      const double det = sw * swtt - swt * swt;
      if (det > 1e-12 * sw * swtt) {
        drift = (sw * swte - swt * swe) / det;
        off = (swe - drift * swt) / sw;
      }
      nu->drift = drift;
    }
    nu->off[a] = off;
    for (int b = 0; b < B; ++b) {
      const analysis::PhaseBin& pb = log.phases.bins[b];
      const double r =
          (rot[b][a] + off + drift * pb.mean_time_s - pb.mean_rad[a]) / pb.sigma_rad[a];
      cost += r * r;
    }
  }
  return cost;
}

// ---- Stage 3: start search (phase shift per log, psi shared)
struct StartPoint {
  std::vector<Nuisance> nu;
  double psi = 0;
};

StartPoint SearchStart(const Setup& st, const AttitudeCurve curves[2]) {
  const WalkFitOptions& o = *st.opt;
  StartPoint best;
  best.psi = o.mount_yaw_rad;
  best.nu.resize(st.L());
  std::vector<double> psis = {o.mount_yaw_rad};
  if (o.fit_mount_yaw && o.search_start)
    for (int k = 1; k < 24; ++k) psis.push_back(o.mount_yaw_rad + k * 15.0 * util::kRadPerDeg);
  double best_cost = kInf;
  for (double psi : psis) {
    double total = 0;
    std::vector<Nuisance> nus(st.L());
    for (int l = 0; l < st.L(); ++l) {
      const WalkLog& log = st.log(l);
      const AttitudeCurve& f = curves[log.fgc ? 1 : 0];
      const double T = st.model->gait().period_s();
      std::vector<double> shifts = {0.0};
      if (o.fit_phase_shift && o.search_start) {
        shifts.clear();
        const int n = std::max(1, static_cast<int>(std::lround(T / o.search_step_s)));
        for (int k = 0; k < n; ++k) shifts.push_back(WrapCentred(k * T / n, T));
      }
      double lbest = kInf;
      for (double s : shifts) {
        Nuisance nu;
        nu.shift = s;
        const double c = FitOffsets(st, log, f, psi, &nu);
        if (c < lbest) lbest = c, nus[l] = nu;
      }
      total += lbest;
    }
    if (total < best_cost) {
      best_cost = total;
      best.psi = psi;
      best.nu = nus;
    }
  }
  return best;
}

// ---- Evaluation: whitened residuals r and Jacobian J (no loss) over the full
// layout (held parameters included as columns).
struct Evaluation {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;  // rows x layout.size()
  double chi2 = 0;
  bool ok = true;
};

Evaluation EvaluateAll(const Setup& st, const CurveSource& src, const Layout& lay,
                       const std::vector<double>& x, bool with_jacobian = true) {
  Evaluation ev;
  ev.r = Eigen::VectorXd::Zero(st.rows);
  ev.J = Eigen::MatrixXd::Zero(st.rows, lay.size());
  int row = 0;
  for (int l = 0; l < st.L(); ++l) {
    const WalkLog& log = st.log(l);
    for (int b = 0; b < static_cast<int>(log.phases.bins.size()); ++b) {
      WalkBinCost cost(st, src, lay, l, b);
      std::vector<const double*> p;
      std::vector<std::vector<double>> jb;
      if (lay.m > 0) p.push_back(&x[0]);
      p.push_back(&x[lay.off(l)]);
      p.push_back(&x[lay.shift(l)]);
      if (lay.yaw) p.push_back(&x[lay.drift(l)]);
      p.push_back(&x[lay.psi()]);
      const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
      for (int32_t s : sizes) jb.emplace_back(static_cast<std::size_t>(s * lay.axes), 0.0);
      std::vector<double*> jp;
      for (auto& v : jb) jp.push_back(v.data());
      std::vector<double> res(lay.axes);
      if (!cost.Evaluate(p.data(), res.data(), with_jacobian ? jp.data() : nullptr)) {
        ev.ok = false;
        return ev;
      }
      std::vector<int> col0;
      if (lay.m > 0) col0.push_back(0);
      col0.push_back(lay.off(l));
      col0.push_back(lay.shift(l));
      if (lay.yaw) col0.push_back(lay.drift(l));
      col0.push_back(lay.psi());
      for (int a = 0; a < lay.axes; ++a) {
        ev.r[row + a] = res[a];
        for (std::size_t k = 0; k < sizes.size(); ++k)
          for (int q = 0; q < sizes[k]; ++q) ev.J(row + a, col0[k] + q) = jb[k][a * sizes[k] + q];
      }
      row += lay.axes;
    }
  }
  ev.chi2 = ev.r.squaredNorm();
  return ev;
}

// Whitened Jacobian of the bins w.r.t. all P log-stiffness parameters at log
// theta (central differences of the curve), nuisance at x.
bool StiffnessJacobian(const Setup& st, const CurveSource& src, const Layout& lay,
                       const std::vector<double>& x, const Eigen::VectorXd& log_theta,
                       Eigen::MatrixXd* S) {
  const int P = st.P();
  *S = Eigen::MatrixXd::Zero(st.rows, P);
  const double h = st.opt->fd_log_step;
  const double psi = x[lay.psi()];
  for (int i = 0; i < P; ++i) {
    AttitudeCurve plus[2], minus[2], d[2];
    Eigen::VectorXd e = Eigen::VectorXd::Zero(P);
    e[i] = h;
    if (!src.Compute(log_theta + e, plus) || !src.Compute(log_theta - e, minus)) return false;
    for (int cond = 0; cond < 2; ++cond)
      if (st.need[cond]) d[cond] = plus[cond].Combine(0.5 / h, minus[cond], -0.5 / h);
    int row = 0;
    for (int l = 0; l < st.L(); ++l) {
      const WalkLog& log = st.log(l);
      const Nuisance nu = NuisanceOf(lay, x, l);
      for (const analysis::PhaseBin& b : log.phases.bins) {
        auto [a0, b0] = BinWindow(st, log, b);
        const Eigen::Vector3d v =
            Rotate(d[log.fgc ? 1 : 0].Mean(a0 + nu.shift, b0 + nu.shift), psi);
        for (int a = 0; a < lay.axes; ++a) (*S)(row + a, i) = v[a] / b.sigma_rad[a];
        row += lay.axes;
      }
    }
  }
  return true;
}

// Stiffness columns with the free nuisance columns projected out.
Eigen::MatrixXd ProjectOutNuisance(const Eigen::MatrixXd& S, const Eigen::MatrixXd& N) {
  if (N.cols() == 0) return S;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(N, Eigen::ComputeThinU);
  const Eigen::VectorXd sv = svd.singularValues();
  int rank = 0;
  for (int k = 0; k < sv.size(); ++k)
    if (sv[k] > 1e-10 * sv[0]) ++rank;
  const Eigen::MatrixXd U = svd.matrixU().leftCols(rank);
  return S - U * (U.transpose() * S);
}

bool SymInverse(const Eigen::MatrixXd& A, Eigen::MatrixXd* inv) {
  return SymmetricInverse(A, 1e-13, inv);
}

struct Directions {
  Eigen::VectorXd sv;
  Eigen::MatrixXd V;  // P x P
};
Directions Svd(const Eigen::MatrixXd& S_perp) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(S_perp, Eigen::ComputeFullV);
  Directions d;
  d.sv = Eigen::VectorXd::Zero(S_perp.cols());
  d.sv.head(svd.singularValues().size()) = svd.singularValues();
  d.V = svd.matrixV();
  return d;
}

// Free-parameter flags of the layout.
std::vector<bool> FreeFlags(const Setup& st, const Layout& lay) {
  std::vector<bool> free(lay.size(), true);
  for (int l = 0; l < st.L(); ++l) {
    if (!st.opt->fit_phase_shift) free[lay.shift(l)] = false;
    if (!st.opt->fit_offsets) {
      for (int a = 0; a < lay.axes; ++a) free[lay.off(l) + a] = false;
      if (lay.yaw) free[lay.drift(l)] = false;
    }
  }
  free[lay.psi()] = st.opt->fit_mount_yaw;
  return free;
}

// ---- Stage: Ceres
struct SolveOutcome {
  std::vector<double> x;
  ceres::Solver::Summary summary;
  bool nothing_free = false;  // every parameter held: no solve
  bool usable() const { return nothing_free || summary.IsSolutionUsable(); }
};

SolveOutcome SolveStage(const Setup& st, const CurveSource& src, const Layout& lay,
                        std::vector<double> x) {
  const WalkFitOptions& o = *st.opt;
  ceres::Problem::Options popt;
  ceres::Problem problem(popt);
  for (int l = 0; l < st.L(); ++l) {
    const WalkLog& log = st.log(l);
    for (int b = 0; b < static_cast<int>(log.phases.bins.size()); ++b) {
      const analysis::PhaseBin& pb = log.phases.bins[b];
      double msig = 0;
      for (int a = 0; a < lay.axes; ++a) msig += pb.sigma_rad[a] / lay.axes;
      const double scale = o.loss_scale_deg * util::kRadPerDeg / msig;
      ceres::LossFunction* loss = nullptr;
      if (o.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(scale);
      if (o.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(scale);
      std::vector<double*> ptrs;
      if (lay.m > 0) ptrs.push_back(&x[0]);
      ptrs.push_back(&x[lay.off(l)]);
      ptrs.push_back(&x[lay.shift(l)]);
      if (lay.yaw) ptrs.push_back(&x[lay.drift(l)]);
      ptrs.push_back(&x[lay.psi()]);
      problem.AddResidualBlock(new WalkBinCost(st, src, lay, l, b), loss, ptrs);
    }
  }
  if (lay.m > 0) {
    std::vector<int> rows;
    for (int i = 0; i < st.P(); ++i)
      if (st.prior_inv_sigma[i] > 0) rows.push_back(i);
    if (!rows.empty()) problem.AddResidualBlock(new PriorCost(st, src, rows), nullptr, &x[0]);
  }
  const std::vector<bool> free = FreeFlags(st, lay);
  for (int l = 0; l < st.L(); ++l) {
    if (!free[lay.shift(l)]) problem.SetParameterBlockConstant(&x[lay.shift(l)]);
    if (!free[lay.off(l)]) problem.SetParameterBlockConstant(&x[lay.off(l)]);
    if (lay.yaw && !free[lay.drift(l)]) problem.SetParameterBlockConstant(&x[lay.drift(l)]);
  }
  if (!free[lay.psi()]) problem.SetParameterBlockConstant(&x[lay.psi()]);
  SolveOutcome out;
  out.x = x;
  if (std::none_of(free.begin(), free.end(), [](bool f) { return f; }) && lay.m == 0) {
    out.nothing_free = true;  // pure prediction: nothing to fit
    return out;
  }
  const ceres::Solver::Options so =
      SmallDenseSolverOptions(o.max_iterations, o.function_tolerance, o.parameter_tolerance);
  ceres::Solve(so, &problem, &out.summary);
  out.x = x;
  return out;
}

const char* kAxis[3] = {"roll", "pitch", "yaw"};

// Transition-neighbourhood share of chi2 (diagnosis).
double NearTransition(const Setup& st, const WalkLog& log, const analysis::PhaseBin& b,
                      const Nuisance& nu, double window_s) {
  const double T = st.model->gait().period_s();
  auto [a0, b0] = BinWindow(st, log, b);
  const double c = 0.5 * (a0 + b0) + nu.shift;
  double best = kInf;
  for (double t : st.model->Breakpoints(log.fgc))
    best = std::min(best, std::abs(WrapCentred(c - t, T)));
  return best <= window_s ? 1.0 : 0.0;
}

}  // namespace

util::Expected<WalkFitResult> FitWalk(const model::RobotModel& initial, const WalkModel& model,
                                      const std::vector<WalkLog>& logs, const WalkFitOptions& opt,
                                      const WalkPrior* prior, const model::RobotModel* truth) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::QuietCeresLogging();
  FGC_RETURN_IF_ERROR(CheckInputs(initial, model, logs, opt, prior));
  Setup st;
  FGC_RETURN_IF_ERROR(BuildSetup(initial, model, logs, opt, prior, &st));
  const int P = st.P();
  const double T = model.gait().period_s();
  int evaluations = 0;

  // Start curve and start search.
  CurveSource start_src(st, Eigen::MatrixXd::Zero(P, 0));
  AttitudeCurve start_curves[2];
  if (!start_src.Compute(st.log_start, start_curves))
    return util::Status(util::StatusCode::kNoConvergence,
                        "walk fit: the model cannot be evaluated at the start stiffness: " +
                            start_src.last_error());
  const StartPoint sp = SearchStart(st, start_curves);

  // Nuisance-only layout at the start, for the sensitivity.
  Layout lay0;
  lay0.m = 0;
  lay0.axes = st.axes;
  lay0.L = st.L();
  lay0.yaw = opt.fit_yaw;
  std::vector<double> x0(lay0.size(), 0.0);
  for (int l = 0; l < st.L(); ++l) {
    for (int a = 0; a < st.axes; ++a) x0[lay0.off(l) + a] = sp.nu[l].off[a];
    x0[lay0.shift(l)] = sp.nu[l].shift;
    if (opt.fit_yaw) x0[lay0.drift(l)] = sp.nu[l].drift;
  }
  x0[lay0.psi()] = sp.psi;

  // Sensitivity at the start (stiffness directions, nuisance projected out).
  auto nuisance_columns = [&](const Layout& lay, const Evaluation& ev) {
    const std::vector<bool> free = FreeFlags(st, lay);
    std::vector<int> cols;
    for (int k = lay.m; k < lay.size(); ++k)
      if (free[k]) cols.push_back(k);
    Eigen::MatrixXd N(st.rows, cols.size());
    for (std::size_t k = 0; k < cols.size(); ++k) N.col(k) = ev.J.col(cols[k]);
    return N;
  };
  Directions dirs;
  Eigen::MatrixXd S_perp;
  const bool with_prior = prior != nullptr && opt.fit_stiffness;
  int k_fit = 0;
  if (opt.fit_stiffness) {
    const Evaluation ev0 = EvaluateAll(st, start_src, lay0, x0);
    if (!ev0.ok)
      return util::Status(util::StatusCode::kNoConvergence, "walk fit: start evaluation failed");
    Eigen::MatrixXd S;
    if (!StiffnessJacobian(st, start_src, lay0, x0, st.log_start, &S))
      return util::Status(util::StatusCode::kNoConvergence,
                          "walk fit: sensitivity at the start failed: " + start_src.last_error());
    S_perp = ProjectOutNuisance(S, nuisance_columns(lay0, ev0));
    dirs = Svd(S_perp);
    for (int d = 0; d < dirs.sv.size(); ++d)
      if (dirs.sv[d] > 0 && 1.0 / dirs.sv[d] <= opt.identifiable_max_rel_std) ++k_fit;
  }
  evaluations += start_src.evaluations();

  // Fit (refit when the fitted directions change at the solution, at most twice).
  Eigen::MatrixXd basis;
  if (with_prior)
    basis = Eigen::MatrixXd::Identity(P, P);
  else if (k_fit > 0)
    basis = dirs.V.leftCols(k_fit);
  else
    basis = Eigen::MatrixXd::Zero(P, 0);
  std::unique_ptr<CurveSource> src;
  Layout lay;
  std::vector<double> x;
  SolveOutcome sol;
  Evaluation ev;
  double scale = 1.0;
  Eigen::VectorXd log_theta = st.log_start;
  std::vector<std::string> warnings;
  for (int pass = 0;; ++pass) {
    src = std::make_unique<CurveSource>(st, basis);
    lay = lay0;
    lay.m = static_cast<int>(basis.cols());
    x.assign(lay.size(), 0.0);
    if (lay.m > 0) {
      const Eigen::VectorXd c = basis.transpose() * (log_theta - st.log_start);
      for (int j = 0; j < lay.m; ++j) x[j] = c[j];
    }
    for (int l = 0; l < st.L(); ++l) {
      const Nuisance nu = NuisanceOf(lay0, x0, l);
      for (int a = 0; a < st.axes; ++a) x[lay.off(l) + a] = nu.off[a];
      x[lay.shift(l)] = nu.shift;
      if (opt.fit_yaw) x[lay.drift(l)] = nu.drift;
    }
    x[lay.psi()] = x0[lay0.psi()];
    sol = SolveStage(st, *src, lay, x);
    if (!sol.usable())
      return util::Status(util::StatusCode::kNoConvergence,
                          "walk fit failed: " + sol.summary.message);
    x = sol.x;
    log_theta = src->LogTheta(lay.m > 0 ? &x[0] : nullptr);
    ev = EvaluateAll(st, *src, lay, x);
    if (!ev.ok)
      return util::Status(util::StatusCode::kNoConvergence,
                          "walk fit: evaluation at the solution failed: " + src->last_error());
    int n_free = 0;
    const std::vector<bool> free = FreeFlags(st, lay);
    for (bool f : free) n_free += f ? 1 : 0;
    const int dof = st.rows - n_free;
    scale = opt.scale_covariance_by_chi2 && dof > 0 ? std::max(1.0, ev.chi2 / dof) : 1.0;
    if (!opt.fit_stiffness) {
      evaluations += src->evaluations();
      break;
    }
    // Identifiability at the solution.
    Eigen::MatrixXd S;
    if (!StiffnessJacobian(st, *src, lay, x, log_theta, &S))
      return util::Status(util::StatusCode::kNoConvergence,
                          "walk fit: sensitivity at the solution failed: " + src->last_error());
    evaluations += src->evaluations();
    S_perp = ProjectOutNuisance(S, nuisance_columns(lay, ev));
    dirs = Svd(S_perp);
    if (with_prior || pass >= 2) break;
    int k_new = 0;
    for (int d = 0; d < dirs.sv.size(); ++d)
      if (dirs.sv[d] > 0 && std::sqrt(scale) / dirs.sv[d] <= opt.identifiable_max_rel_std) ++k_new;
    if (k_new == lay.m) break;
    warnings.push_back("stiffness directions identifiable at the solution (covariance scale " +
                       Fmt(scale) + "): " + std::to_string(k_new) + " instead of " +
                       std::to_string(lay.m) + " at the start; refitted");
    basis = dirs.V.leftCols(k_new);
    // Nuisance from this solution.
    for (int l = 0; l < st.L(); ++l) {
      for (int a = 0; a < st.axes; ++a) x0[lay0.off(l) + a] = x[lay.off(l) + a];
      x0[lay0.shift(l)] = x[lay.shift(l)];
      if (opt.fit_yaw) x0[lay0.drift(l)] = x[lay.drift(l)];
    }
    x0[lay0.psi()] = x[lay.psi()];
    // (log_theta stays: the refit starts from its projection onto the new directions)
  }

  WalkFitResult res;
  const ceres::Solver::Summary& sum = sol.summary;
  res.summary.converged =
      sol.nothing_free || (sum.IsSolutionUsable() && sum.termination_type == ceres::CONVERGENCE);
  res.summary.iterations = sol.nothing_free ? 0 : static_cast<int>(sum.iterations.size()) - 1;
  res.summary.initial_cost = sol.nothing_free ? 0.5 * ev.chi2 : sum.initial_cost;
  res.summary.final_cost = sol.nothing_free ? 0.5 * ev.chi2 : sum.final_cost;
  res.summary.message = sol.nothing_free ? "nothing fitted (every parameter held)" : sum.message;
  res.summary.prior = with_prior;
  res.summary.fitted_stiffness_directions = lay.m;
  res.fitted = RobotAt(st, log_theta);

  // Covariance of the free parameters (+ prior information on c).
  const std::vector<bool> free = FreeFlags(st, lay);
  std::vector<int> fidx;
  for (int k = 0; k < lay.size(); ++k)
    if (free[k]) fidx.push_back(k);
  const int F = static_cast<int>(fidx.size());
  Eigen::MatrixXd Jf(st.rows, F);
  for (int k = 0; k < F; ++k) Jf.col(k) = ev.J.col(fidx[k]);
  Eigen::MatrixXd info = Jf.transpose() * Jf;
  if (lay.m > 0) {
    const Eigen::MatrixXd Bt = src->basis();
    Eigen::MatrixXd pinfo = Bt.transpose() * st.prior_inv_sigma.cwiseAbs2().asDiagonal() * Bt;
    info.topLeftCorner(lay.m, lay.m) += pinfo;
  }
  Eigen::MatrixXd cov;
  const bool cov_ok = SymInverse(info, &cov);
  if (cov_ok)
    cov *= scale;
  else
    warnings.push_back(
        "covariance: the Jacobian at the solution is rank deficient (a nuisance parameter the "
        "log does not determine?); standard deviations are reported as infinite");
  auto cov_of = [&](int layout_index_a, int layout_index_b) {
    if (!cov_ok) return kInf;
    const int a =
        static_cast<int>(std::find(fidx.begin(), fidx.end(), layout_index_a) - fidx.begin());
    const int b =
        static_cast<int>(std::find(fidx.begin(), fidx.end(), layout_index_b) - fidx.begin());
    if (a >= F || b >= F) return kNaN;
    return cov(a, b);
  };
  Eigen::MatrixXd cov_log = Eigen::MatrixXd::Zero(P, P);  // of log theta
  if (lay.m > 0) {
    Eigen::MatrixXd cc(lay.m, lay.m);
    for (int a = 0; a < lay.m; ++a)
      for (int b = 0; b < lay.m; ++b) cc(a, b) = cov_of(a, b);
    cov_log = src->basis() * cc * src->basis().transpose();
  }
  res.summary.chi2 = ev.chi2;
  int n_free = F;
  res.summary.dof = st.rows - n_free;
  res.summary.covariance_scale = scale;

  // Data-only information on log theta (nuisance marginalised), for identifiability.
  Eigen::MatrixXd FI =
      S_perp.size() ? Eigen::MatrixXd(S_perp.transpose() * S_perp) : Eigen::MatrixXd::Zero(P, P);
  // Stiffness parameters.
  for (int i = 0; i < P; ++i) {
    const StiffnessParameter& p = st.params[i];
    ParameterEstimate pe;
    pe.name = p.name;
    pe.unit = p.unit;
    pe.value = std::exp(log_theta[i]);
    pe.initial = std::exp(st.log_file[i]);
    pe.start = std::exp(st.log_start[i]);
    pe.fixed = lay.m == 0;
    pe.has_prior = with_prior && st.prior_inv_sigma[i] > 0;
    if (pe.fixed) {
      pe.std = pe.std_log = pe.ci95_low = pe.ci95_high = kNaN;
    } else {
      pe.std_log = cov_ok ? std::sqrt(std::max(0.0, cov_log(i, i))) : kInf;
      pe.std = pe.value * pe.std_log;
      pe.ci95_low = std::exp(log_theta[i] - 1.96 * pe.std_log);
      pe.ci95_high = std::exp(log_theta[i] + 1.96 * pe.std_log);
    }
    pe.data_rel_std = kInf;
    if (opt.fit_stiffness && FI.rows() == P) {
      Eigen::MatrixXd A = FI;
      if (with_prior)
        for (int q = 0; q < P; ++q)
          if (q != i) A(q, q) += st.prior_inv_sigma[q] * st.prior_inv_sigma[q];
      Eigen::MatrixXd Ai;
      if (SymInverse(A, &Ai)) pe.data_rel_std = std::sqrt(std::max(0.0, Ai(i, i)) * scale);
    }
    pe.identifiable = !pe.fixed && std::isfinite(pe.data_rel_std) &&
                      pe.data_rel_std <= opt.identifiable_max_rel_std;
    if (!pe.fixed && !with_prior)
      pe.note =
          "std and ci95 are conditional: the parameter moves only along the fitted "
          "stiffness combinations (the other directions are held at the start robot's "
          "values); identifiable = the logs alone determine it";
    if (truth) pe.truth = ParameterValue(*truth, p);
    if (p.kind != StiffnessParameter::Kind::kJoint) {
      const model::Link& link = res.fitted.legs[0].links[p.index];
      pe.k_N_per_m =
          p.kind == StiffnessParameter::Kind::kLinkEIx ? link.k_x_N_per_m : link.k_z_N_per_m;
    }
    res.parameters.push_back(pe);
  }
  // Combinations at the solution.
  if (opt.fit_stiffness)
    for (int d = 0; d < dirs.sv.size(); ++d) {
      StiffnessCombination c;
      c.singular_value = dirs.sv[d];
      c.log_std = dirs.sv[d] > 0 ? std::sqrt(scale) / dirs.sv[d] : kInf;
      c.identifiable = c.log_std <= opt.identifiable_max_rel_std;
      const Eigen::VectorXd v = dirs.V.col(d);
      c.fitted = with_prior || (lay.m > 0 && (src->basis().transpose() * v).norm() > 0.9);
      c.shift_log = v.dot(log_theta - st.log_start);
      c.shift_log_std = c.fitted && cov_ok ? std::sqrt(std::max(0.0, v.dot(cov_log * v))) : kNaN;
      if (truth) {
        Eigen::VectorXd lt(P);
        for (int i = 0; i < P; ++i) lt[i] = std::log(ParameterValue(*truth, st.params[i]));
        c.truth_shift_log = v.dot(lt - st.log_start);
        c.has_truth = true;
      }
      for (int i = 0; i < P; ++i) c.components.emplace_back(st.params[i].name, v[i]);
      std::sort(c.components.begin(), c.components.end(), [](const auto& a, const auto& b) {
        return std::abs(a.second) > std::abs(b.second);
      });
      res.combinations.push_back(c);
    }

  // Nuisance parameters (report units: deg, s, deg/min).
  auto linear = [&](const std::string& name, const std::string& unit, double value, double start,
                    int index, double unit_scale) {
    ParameterEstimate pe;
    pe.name = name;
    pe.unit = unit;
    pe.value = value * unit_scale;
    pe.initial = 0.0;
    pe.start = start * unit_scale;
    pe.fixed = !free[index];
    pe.std_log = kNaN;
    pe.data_rel_std = kNaN;
    if (pe.fixed) {
      pe.std = pe.ci95_low = pe.ci95_high = kNaN;
    } else {
      const double v = cov_of(index, index);
      pe.std = std::isfinite(v) ? std::sqrt(std::max(0.0, v)) * unit_scale : kInf;
      pe.ci95_low = pe.value - 1.96 * pe.std;
      pe.ci95_high = pe.value + 1.96 * pe.std;
    }
    pe.identifiable = !pe.fixed && std::isfinite(pe.std);
    res.parameters.push_back(pe);
  };
  for (int l = 0; l < st.L(); ++l) {
    const std::string& n = st.log(l).name;
    const Nuisance s0 = sp.nu[l];
    linear(n + ".roll_offset", "deg", x[lay.off(l)], s0.off[0], lay.off(l), 1.0 / util::kRadPerDeg);
    linear(n + ".pitch_offset", "deg", x[lay.off(l) + 1], s0.off[1], lay.off(l) + 1,
           1.0 / util::kRadPerDeg);
    linear(n + ".phase_shift", "s", x[lay.shift(l)], s0.shift, lay.shift(l), 1.0);
    if (opt.fit_yaw) {
      linear(n + ".yaw_offset", "deg", x[lay.off(l) + 2], s0.off[2], lay.off(l) + 2,
             1.0 / util::kRadPerDeg);
      const double base = st.log(l).phases.yaw_drift_rad_s;
      linear(n + ".yaw_drift", "deg/min", x[lay.drift(l)] + base, s0.drift + base, lay.drift(l),
             60.0 / util::kRadPerDeg);
    }
  }
  linear("imu_mount_yaw", "deg", x[lay.psi()], sp.psi, lay.psi(), 1.0 / util::kRadPerDeg);

  // Per-log results.
  double sq[3] = {0, 0, 0};
  int nb = 0;
  for (int l = 0; l < st.L(); ++l) {
    const WalkLog& log = st.log(l);
    WalkLogFit lf;
    lf.name = log.name;
    lf.fgc = log.fgc;
    lf.period_s = log.phases.period_s;
    const Nuisance nu = NuisanceOf(lay, x, l);
    lf.roll_offset_rad = nu.off[0];
    lf.pitch_offset_rad = nu.off[1];
    lf.phase_shift_s = nu.shift;
    lf.yaw_offset_rad = opt.fit_yaw ? nu.off[2] : 0.0;
    lf.yaw_drift_rad_s = log.phases.yaw_drift_rad_s + (opt.fit_yaw ? nu.drift : 0.0);
    const AttitudeCurve& f = src->curve(log.fgc);
    Nuisance nu_full = nu;
    if (!opt.fit_yaw) {
      // Yaw is not fitted: its offset and drift correction in closed form (report only).
      Nuisance tmp = nu;
      Setup st3 = st;
      st3.axes = 3;
      FitOffsets(st3, log, f, x[lay.psi()], &tmp);
      nu_full.off[2] = tmp.off[2];
      nu_full.drift = tmp.drift;
      lf.yaw_offset_rad = tmp.off[2];
      lf.yaw_drift_rad_s = log.phases.yaw_drift_rad_s + tmp.drift;
    }
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo, plo = lo, phi = hi;
    Eigen::Vector3d esq = Eigen::Vector3d::Zero(), ssq = Eigen::Vector3d::Zero();
    Eigen::Vector3d sm = Eigen::Vector3d::Zero(), sp2 = Eigen::Vector3d::Zero(),
                    spm = Eigen::Vector3d::Zero(), sm2 = Eigen::Vector3d::Zero(),
                    spp = Eigen::Vector3d::Zero();
    for (const analysis::PhaseBin& b : log.phases.bins) {
      const BinEval e = EvalBin(st, log, b, f, nu_full, x[lay.psi()]);
      WalkBinFit bf;
      bf.phase_centre_s = b.centre_s();
      bf.measured_rad = Measured(b);
      bf.predicted_rad = e.pred;
      bf.model_rad = e.model;
      bf.sigma_rad = Sigma(b);
      const Eigen::Vector3d d = bf.predicted_rad - bf.measured_rad;
      esq += d.cwiseAbs2();
      ssq += bf.sigma_rad.cwiseAbs2();
      lo = lo.cwiseMin(bf.measured_rad);
      hi = hi.cwiseMax(bf.measured_rad);
      plo = plo.cwiseMin(bf.predicted_rad);
      phi = phi.cwiseMax(bf.predicted_rad);
      sm += bf.measured_rad;
      spp += bf.predicted_rad;
      sm2 += bf.measured_rad.cwiseAbs2();
      sp2 += bf.predicted_rad.cwiseAbs2();
      spm += bf.predicted_rad.cwiseProduct(bf.measured_rad);
      lf.bins.push_back(bf);
    }
    const double n = static_cast<double>(lf.bins.size());
    lf.phase_rms_rad = (esq / n).cwiseSqrt();
    lf.scatter_rms_rad = (ssq / n).cwiseSqrt();
    lf.measured_p2p_rad = hi - lo;
    lf.predicted_p2p_rad = phi - plo;
    for (int a = 0; a < 3; ++a) {
      const double cov_pm = spm[a] / n - spp[a] / n * sm[a] / n;
      const double vp = sp2[a] / n - std::pow(spp[a] / n, 2),
                   vm = sm2[a] / n - std::pow(sm[a] / n, 2);
      lf.correlation[a] = vp > 0 && vm > 0 ? cov_pm / std::sqrt(vp * vm) : kNaN;
      sq[a] += esq[a];
    }
    nb += static_cast<int>(n);
    res.logs.push_back(lf);
  }
  for (int a = 0; a < 3; ++a) res.phase_rms_rad[a] = std::sqrt(sq[a] / std::max(1, nb));

  // Fit quality.
  FitQuality& q = res.fit_quality;
  q.chi2 = ev.chi2;
  q.dof = res.summary.dof;
  q.chi2_per_dof = q.dof > 0 ? q.chi2 / q.dof : 0.0;
  q.p_value = q.dof > 0 ? RegularizedGammaQ(0.5 * q.dof, 0.5 * q.chi2) : 1.0;
  q.ok = q.chi2_per_dof <= opt.max_chi2_per_dof;
  {
    std::vector<FitQuality::Component> all;
    int row = 0;
    double chi2_near = 0;
    int bins_near = 0, bins_all = 0;
    for (int l = 0; l < st.L(); ++l) {
      const WalkLog& log = st.log(l);
      const Nuisance nu = NuisanceOf(lay, x, l);
      for (const analysis::PhaseBin& b : log.phases.bins) {
        const double near = NearTransition(st, log, b, nu, 0.1 * T / 8.0);
        bins_near += near > 0 ? 1 : 0;
        ++bins_all;
        for (int a = 0; a < st.axes; ++a) {
          all.push_back({log.name + "@" + util::FormatDouble(b.centre_s(), 4) + " s", kAxis[a],
                         ev.r[row + a]});
          if (near > 0) chi2_near += ev.r[row + a] * ev.r[row + a];
        }
        row += st.axes;
      }
    }
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
      return std::abs(a.whitened) > std::abs(b.whitened);
    });
    all.resize(std::min<std::size_t>(5, all.size()));
    q.worst = all;
    if (!q.ok) {
      std::ostringstream d;
      d << "the quasi-static sag model does not explain the walking log(s) to their "
           "cycle-to-cycle scatter: phase rms roll "
        << Fmt(res.phase_rms_rad[0] / util::kRadPerDeg) << " / pitch "
        << Fmt(res.phase_rms_rad[1] / util::kRadPerDeg) << " deg against a scatter (bin sigma) of ";
      double sr = 0, spt = 0;
      for (const WalkLogFit& lf : res.logs)
        sr += lf.scatter_rms_rad[0], spt += lf.scatter_rms_rad[1];
      d << Fmt(sr / res.logs.size() / util::kRadPerDeg) << " / "
        << Fmt(spt / res.logs.size() / util::kRadPerDeg) << " deg";
      const double share = q.chi2 > 0 ? chi2_near / q.chi2 : 0.0;
      const double frac = bins_all ? static_cast<double>(bins_near) / bins_all : 0.0;
      d << "; " << Fmt(100 * share, 2) << " % of chi2 within " << Fmt(0.1 * T / 8.0, 2)
        << " s of a stance change (" << Fmt(100 * frac, 2) << " % of the bins)";
      if (share > 1.5 * frac)
        d << ": load transfer at touch-down/lift-off is not instantaneous (dynamics, pneumatic "
             "attachment) as the static model assumes";
      for (const WalkLogFit& lf : res.logs) {
        d << "; " << lf.name << ": correlation of predicted and measured bins roll "
          << Fmt(lf.correlation[0], 2) << " pitch " << Fmt(lf.correlation[1], 2)
          << ", p2p measured " << Fmt(lf.measured_p2p_rad[0] / util::kRadPerDeg) << " / "
          << Fmt(lf.measured_p2p_rad[1] / util::kRadPerDeg) << " vs predicted "
          << Fmt(lf.predicted_p2p_rad[0] / util::kRadPerDeg) << " / "
          << Fmt(lf.predicted_p2p_rad[1] / util::kRadPerDeg) << " deg";
        if (lf.correlation[0] < 0.5 || lf.correlation[1] < 0.5)
          d << " (the phase pattern itself differs: IMU axes, swing order, gait timing, slip)";
      }
      if (with_prior) {
        double pchi2 = 0, worst = 0;
        std::string worst_name;
        for (int i = 0; i < P; ++i) {
          const double z = (log_theta[i] - st.prior_mu[i]) * st.prior_inv_sigma[i];
          pchi2 += z * z;
          if (std::abs(z) > std::abs(worst)) worst = z, worst_name = st.params[i].name;
        }
        d << "; prior (" << prior->source << "): residual chi2 " << Fmt(pchi2) << " over " << P
          << " parameters, largest " << worst_name << " " << Fmt(worst) << " sigma"
          << (pchi2 > P ? " (the logs pull against the bench values)" : "");
      }
      q.diagnosis = d.str();
      std::ostringstream w;
      w << "FIT QUALITY: chi2/dof = " << Fmt(q.chi2_per_dof) << " > " << Fmt(opt.max_chi2_per_dof)
        << " (p = " << Fmt(q.p_value, 2) << "): " << q.diagnosis;
      warnings.insert(warnings.begin(), w.str());
    }
  }
  for (const WalkLogFit& lf : res.logs) {
    const double quarter = T / 4.0;
    const double r = WrapCentred(lf.phase_shift_s, quarter);
    if (std::abs(lf.phase_shift_s) > quarter / 2 && std::abs(r) < 0.25 * quarter)
      warnings.push_back(lf.name + ": fitted phase shift " + Fmt(lf.phase_shift_s) +
                         " s is close to a multiple of a quarter cycle: the model's swing legs "
                         "are permuted against the log's (check the swing order and the onset)");
  }
  if (opt.fit_stiffness && !with_prior && lay.m == 0)
    warnings.push_back(
        "no stiffness combination is identifiable from these logs (log-scale std "
        "of the best direction " +
        Fmt(res.combinations.empty() ? kInf : res.combinations[0].log_std) + " > " +
        Fmt(opt.identifiable_max_rel_std) + "); the fitted robot keeps the start stiffness");
  {
    std::ostringstream os;
    int n = 0;
    for (const StiffnessCombination& c : res.combinations)
      if (!c.identifiable) {
        os << (n++ ? "; " : "") << Fmt(c.components[0].second, 2) << "*log("
           << c.components[0].first << ")" << (c.components.size() > 1 ? " + ..." : "")
           << " (log std " << Fmt(c.log_std, 2) << ")";
      }
    if (n > 0)
      warnings.push_back(
          std::to_string(n) + " of " + std::to_string(res.combinations.size()) +
          " stiffness directions are not identifiable from the logs" +
          (with_prior ? " (their values come from the prior)" : " (held at the start)") + ": " +
          os.str());
  }
  res.warnings = std::move(warnings);
  res.summary.model_evaluations = evaluations;
  res.summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

namespace detail {
util::Status WalkResiduals(const model::RobotModel& robot, const WalkModel& model,
                           const std::vector<WalkLog>& logs, const WalkFitOptions& options,
                           const std::vector<double>& nuisance, Eigen::VectorXd* r,
                           Eigen::MatrixXd* J) {
  FGC_RETURN_IF_ERROR(CheckInputs(robot, model, logs, options, nullptr));
  Setup st;
  FGC_RETURN_IF_ERROR(BuildSetup(robot, model, logs, options, nullptr, &st));
  const int P = st.P();
  CurveSource src(st, Eigen::MatrixXd::Identity(P, P));
  Layout lay;
  lay.m = P;
  lay.axes = st.axes;
  lay.L = st.L();
  lay.yaw = options.fit_yaw;
  if (static_cast<int>(nuisance.size()) != lay.size() - P)
    return util::InvalidArgument("WalkResiduals: nuisance has " + std::to_string(nuisance.size()) +
                                 " entries, expected " + std::to_string(lay.size() - P));
  std::vector<double> x(P, 0.0);
  x.insert(x.end(), nuisance.begin(), nuisance.end());
  const Evaluation ev = EvaluateAll(st, src, lay, x, J != nullptr);
  if (!ev.ok) return util::Status(util::StatusCode::kNoConvergence, src.last_error());
  *r = ev.r;
  if (J) *J = ev.J;
  return util::Status::Ok();
}
}  // namespace detail

// ============================================================ synthetic log

double SyntheticWalkTruth::PhaseShift(double detected_onset_s, int cycles) const {
  double j = 0;
  int n = 0;
  for (int c = 0; c < cycles && c < static_cast<int>(clock_offset_s.size()); ++c, ++n)
    j += clock_offset_s[c];
  return start_phase_s + (detected_onset_s - walk_start_s) + (n ? j / n : 0.0);
}

util::Expected<analysis::ImuLog> SimulateWalkingLog(const WalkModel& model,
                                                    const model::RobotModel& truth,
                                                    const SyntheticWalkOptions& o,
                                                    SyntheticWalkTruth* info) {
  if (util::Status s = o.Validate(); !s.ok())
    return util::InvalidArgument("synthetic walk: " + s.message());
  util::Expected<AttitudeCurve> curve = model.Predict(truth, o.fgc);
  FGC_RETURN_IF_ERROR(curve);
  const AttitudeCurve& f = *curve;
  const double T = f.period_s, dt = 1.0 / o.sample_rate_hz;
  const double t_walk = o.rest_s, walk_s = (o.cycles + 0.6) * T, t_end = t_walk + walk_s;
  const double total = t_end + o.rest_after_s;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  SyntheticWalkTruth tr;
  tr.walk_start_s = t_walk;
  tr.start_phase_s = o.start_phase_s;
  for (int c = 0; c < o.cycles + 2; ++c) tr.clock_offset_s.push_back(o.clock_jitter_s * unit(rng));
  // Mean body attitude over [a, b] (walk part through the curve, rest = 0).
  auto mean_over = [&](double a, double b) -> Eigen::Vector3d {
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    const double wa = std::max(a, t_walk), wb = std::min(b, t_end);
    if (wb > wa) {
      const double mid = 0.5 * (wa + wb) - t_walk + o.start_phase_s;
      const int c = std::clamp(static_cast<int>(std::floor(mid / T)), 0,
                               static_cast<int>(tr.clock_offset_s.size()) - 1);
      const double g0 = o.start_phase_s + tr.clock_offset_s[c] - t_walk;
      acc += (wb - wa) * f.Mean(wa + g0, wb + g0);
    }
    return acc / (b - a);
  };
  const long n = std::lround(total / dt);
  analysis::ImuLog log;
  log.source = "synthetic";
  log.layout = analysis::ImuLayout::kPlainAngles;
  std::vector<Eigen::Vector3d> clean(n);
  for (long i = 0; i < n; ++i) {
    const double t = i * dt;
    const Eigen::Vector3d body = mean_over(t - 0.5 * dt, t + 0.5 * dt);
    Eigen::Vector3d s = Rotate(body, o.mount_yaw_rad);
    s[0] += o.mount_roll_rad;
    s[1] += o.mount_pitch_rad;
    s[2] += o.yaw_drift_rad_s * t;
    clean[i] = s;
  }
  for (long i = 0; i < n; ++i) {
    log.time_s.push_back(i * dt);
    const Eigen::Vector3d g =
        (clean[std::min(i + 1, n - 1)] - clean[std::max(i - 1, 0L)]) / (2 * dt);
    for (int a = 0; a < 3; ++a) {
      log.angle_rad[a].push_back(clean[i][a] + o.noise_rad * unit(rng));
      const double drift = a == 2 ? o.yaw_drift_rad_s : 0.0;
      log.gyro_rad_s[a].push_back(g[a] - drift + o.gyro_noise_rad_s * unit(rng));
    }
  }
  if (info) *info = tr;
  return log;
}

}  // namespace fgc::calib
