#include "fgc/calib/plan.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

#include "fgc/calib/bench_prediction.h"
#include "fgc/calib/stiffness_parameters.h"
#include "fgc/util/options_check.h"
#include "fgc/util/progress.h"
#include "fgc/util/units.h"

namespace fgc::calib {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Columns `cols` of S.
Eigen::MatrixXd Columns(const Eigen::MatrixXd& S, const std::vector<int>& cols) {
  Eigen::MatrixXd out(S.rows(), cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) out.col(c) = S.col(cols[c]);
  return out;
}

// sqrt(diag(FI^-1)) = first-order std of each log-parameter; +inf for all
// when FI is (numerically) singular: some direction is not determined at all.
Eigen::VectorXd RelStd(const Eigen::MatrixXd& FI, double rel_tol) {
  if (FI.size() == 0) return Eigen::VectorXd();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(FI, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues().minCoeff() > rel_tol * es.eigenvalues().maxCoeff()))
    return Eigen::VectorXd::Constant(FI.rows(), kInf);
  return FI.inverse().diagonal().cwiseMax(0.0).cwiseSqrt();
}

// FI restricted to rows/columns `idx`.
Eigen::MatrixXd Sub(const Eigen::MatrixXd& FI, const std::vector<int>& idx) {
  Eigen::MatrixXd out(idx.size(), idx.size());
  for (std::size_t a = 0; a < idx.size(); ++a)
    for (std::size_t b = 0; b < idx.size(); ++b) out(a, b) = FI(idx[a], idx[b]);
  return out;
}

}  // namespace

util::Status PlanOptions::Validate() const {
  util::OptionsCheck check;
  check.That(!leg.empty(), "leg", "a leg name", "\"\"")
      .AtLeast("num_cases", num_cases, 1)
      .Positive("mass_kg", mass_kg, "kg")
      .Positive("gravity_mps2", gravity_mps2, "m/s^2")
      .Positive("sigma_mm", sigma_mm, "mm")
      .Positive("sigma_deg", sigma_deg, "deg")
      .AtLeast("grid_points", grid_points, 1)
      .NonNegative("joint_range_rad", joint_range_rad, "rad")
      .Positive("max_displacement_mm", max_displacement_mm, "mm")
      .Finite("min_foot_height_m", min_foot_height_m, "m");
  for (const Eigen::Vector3d& d : directions)
    check.That(d.allFinite() && d.norm() >= 1e-12, "directions", "non-zero finite directions",
               "(" + util::FormatNumber(d.x()) + ", " + util::FormatNumber(d.y()) + ", " +
                   util::FormatNumber(d.z()) + ")");
  return check;
}

std::string PlanSummary::BriefReport() const {
  std::ostringstream os;
  os << candidates << " candidates (" << rejected << " rejected), " << fitted_names.size()
     << " fitted parameters (" << (rotation ? "displacement + rotation" : "displacement")
     << " rows), smallest singular value "
     << (singular_values.size() ? singular_values.minCoeff() : 0.0) << ", condition number "
     << condition_number << ", worst predicted relative std "
     << (fitted_rel_std.size() ? fitted_rel_std.maxCoeff() : 0.0) << ", " << seconds * 1e3 << " ms";
  return os.str();
}

util::Status CaseSensitivity(const model::RobotModel& robot, const BenchCase& c, double sigma_m,
                             Eigen::MatrixXd* S, Eigen::Vector3d* displacement_m) {
  return CaseSensitivity(robot, c, sigma_m, false, 0.0, S, displacement_m);
}

util::Status CaseSensitivity(const model::RobotModel& robot, const BenchCase& c, double sigma_m,
                             bool rotation, double sigma_rad, Eigen::MatrixXd* S,
                             Eigen::Vector3d* displacement_m, Eigen::Vector3d* rotation_rad) {
  if (!(sigma_m > 0) || (rotation && !(sigma_rad > 0)))
    return util::InvalidArgument("CaseSensitivity: sigmas must be > 0");
  const model::LegModel& leg = robot.legs.at(c.leg_index);
  const int nl = leg.num_links(), n = leg.num_deflections() + leg.num_joints();
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    if (i < 2 * nl) {
      const model::Link& l = leg.links[i / 2];
      x[i] = std::log(i % 2 == 0 ? l.EI_x_Nm2() : l.EI_z_Nm2());
    } else {
      x[i] = std::log(leg.joints[i - 2 * nl].stiffness_Nm_per_rad);
    }
  }
  // Zero measurement: the residual is W times the prediction.
  BenchCase probe = c;
  probe.measured_displacement_m.setZero();
  probe.has_rotation = rotation;
  probe.measured_rotation_rad.setZero();
  const int m = rotation ? 6 : 3;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(m, m);
  W.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / sigma_m;
  if (rotation) W.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() / sigma_rad;
  std::unique_ptr<ceres::CostFunction> cost(MakeBenchCaseCost(robot, probe, W));
  std::vector<const double*> pv(n);
  std::vector<std::vector<double>> jac(n, std::vector<double>(m));
  std::vector<double*> jp(n);
  for (int i = 0; i < n; ++i) {
    pv[i] = &x[i];
    jp[i] = jac[i].data();
  }
  Eigen::VectorXd r(m);
  if (!cost->Evaluate(pv.data(), r.data(), jp.data()) || !r.allFinite())
    return util::Status(util::StatusCode::kNoConvergence,
                        "case '" + c.name + "': forward statics failed");
  S->resize(m, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < m; ++k) (*S)(k, i) = jac[i][k];
  *displacement_m = r.head<3>() * sigma_m;
  if (rotation_rad)
    *rotation_rad = rotation ? Eigen::Vector3d(r.tail<3>() * sigma_rad) : Eigen::Vector3d::Zero();
  return util::Status::Ok();
}

namespace {

struct Candidate {
  BenchCase c;
  Eigen::MatrixXd S;  // (3 or 6) x (2 nl + nj): every parameter, fitted or not
  Eigen::Vector3d d, rot;
};

// Joint configurations of the grid around the nominal pose that respect the joint limits.
std::vector<Eigen::VectorXd> GridConfigurations(const model::LegModel& leg,
                                                const PlanOptions& opt) {
  const int nj = leg.num_joints();
  Eigen::VectorXd q0 =
      leg.q_nominal_rad.size() == nj ? leg.q_nominal_rad : Eigen::VectorXd::Zero(nj);
  std::vector<Eigen::VectorXd> configs;
  int total = 1;
  for (int j = 0; j < nj; ++j) total *= opt.grid_points;
  for (int idx = 0; idx < total; ++idx) {
    Eigen::VectorXd q(nj);
    int rem = idx;
    bool ok = true;
    for (int j = 0; j < nj; ++j) {
      const int g = rem % opt.grid_points;
      rem /= opt.grid_points;
      const double t = opt.grid_points == 1 ? 0.0 : -1.0 + 2.0 * g / (opt.grid_points - 1);
      q[j] = q0[j] + t * opt.joint_range_rad;
      if (q[j] < leg.joints[j].lower_rad || q[j] > leg.joints[j].upper_rad) ok = false;
    }
    if (ok) configs.push_back(q);
  }
  return configs;
}

// Every (configuration, load direction) the options accept, with its sensitivity; counts the
// rejected ones in summary->rejected.
std::vector<Candidate> FeasibleCandidates(const model::RobotModel& robot, int li,
                                          const std::vector<Eigen::VectorXd>& configs,
                                          const std::vector<Eigen::Vector3d>& dirs,
                                          const PlanOptions& opt, PlanSummary* summary) {
  const model::LegModel& leg = robot.legs[li];
  const double sigma_m = opt.sigma_mm * 1e-3, sigma_rad = opt.sigma_deg * util::kRadPerDeg;
  std::vector<Candidate> cands;
  util::Progress progress("plan-experiment", configs.size() * dirs.size(), "candidates");
  if (!opt.progress) progress.set_enabled(false);
  std::size_t done = 0;
  for (const Eigen::VectorXd& q : configs) {
    if (opt.min_foot_height_m != -1.0) {
      Eigen::Vector3d foot = model::BodyFootPosition<double>(leg, robot.bending, q.data(), nullptr);
      if (foot.z() > opt.min_foot_height_m) {
        summary->rejected += static_cast<int>(dirs.size());
        done += dirs.size();
        continue;
      }
    }
    for (const Eigen::Vector3d& dir : dirs) {
      progress.Update(++done);
      Candidate cand;
      cand.c.leg = leg.name;
      cand.c.leg_index = li;
      cand.c.q_cmd_rad = q;
      cand.c.mass_kg = opt.mass_kg;
      cand.c.force_N = opt.mass_kg * opt.gravity_mps2 * dir.normalized();
      if (opt.accept && !opt.accept(cand.c)) {
        ++summary->rejected;
        continue;
      }
      if (!CaseSensitivity(robot, cand.c, sigma_m, opt.rotation, sigma_rad, &cand.S, &cand.d,
                           &cand.rot)
               .ok() ||
          cand.d.norm() * 1e3 > opt.max_displacement_mm) {
        ++summary->rejected;
        continue;
      }
      cands.push_back(std::move(cand));
    }
  }
  progress.Finish();
  return cands;
}

// Which joints the design is for (summary->joint_fitted). auto: an average experiment of the
// planned size (all candidates' information x num_cases / candidates) decides, with the rule
// calibrate applies to the data -- drop the worst-determined joint until every remaining one is
// identifiable. The average, not the greedy selection, decides because the selection depends on
// the choice; the greedy plan lands close to the average per parameter (it targets the worst
// direction), and the summary reports what the plan itself achieves.
void ChooseFittedJoints(const std::vector<Candidate>& cands, int num_cases, int p, int nj,
                        JointTreatment joints, PlanSummary* s) {
  const int P = p + nj;
  s->joint_fitted.assign(nj, joints == JointTreatment::kFit);
  s->joint_rel_std_all_candidates.assign(nj, std::numeric_limits<double>::quiet_NaN());
  if (joints != JointTreatment::kAuto) return;
  Eigen::MatrixXd FIc = Eigen::MatrixXd::Zero(P, P);
  for (const Candidate& c : cands) FIc += c.S.transpose() * c.S;
  FIc *= static_cast<double>(num_cases) / cands.size();
  const double max_rel_std = IdentifyOptions{}.identifiable_max_rel_std;
  s->joint_fitted.assign(nj, true);
  for (;;) {
    std::vector<int> idx;
    for (int i = 0; i < P; ++i)
      if (i < p || s->joint_fitted[i - p]) idx.push_back(i);
    const Eigen::VectorXd rs = RelStd(Sub(FIc, idx), 1e-14);
    int worst = -1;
    double worst_std = max_rel_std;
    for (std::size_t a = 0; a < idx.size(); ++a) {
      if (idx[a] < p) continue;
      s->joint_rel_std_all_candidates[idx[a] - p] = rs[a];
      if (!(rs[a] <= worst_std)) worst_std = rs[a], worst = idx[a] - p;
    }
    if (worst < 0) break;
    s->joint_fitted[worst] = false;  // keeps the relative std it had when dropped
  }
}

double MinEigenvalue(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

// Greedy D-then-E-optimal selection of num_cases candidates on the fitted columns: while the
// information is rank-deficient, maximise log det(FI + I); then the smallest eigenvalue.
// Appends the chosen cases to plan->cases and returns their candidate indices.
std::vector<int> GreedySelection(const std::vector<Candidate>& cands, const std::vector<int>& fit,
                                 int num_cases, ExperimentPlan* plan) {
  const int pf = static_cast<int>(fit.size());
  std::vector<Eigen::MatrixXd> Sf(cands.size());
  for (std::size_t c = 0; c < cands.size(); ++c) Sf[c] = Columns(cands[c].S, fit);
  Eigen::MatrixXd FI = Eigen::MatrixXd::Zero(pf, pf);
  std::vector<bool> taken(cands.size(), false);
  std::vector<int> chosen;
  for (int k = 0; k < num_cases; ++k) {
    const bool full_rank = MinEigenvalue(FI) > 1.0;
    int best = -1;
    double best_score = -1e300;
    for (std::size_t c = 0; c < cands.size(); ++c) {
      if (taken[c]) continue;
      const Eigen::MatrixXd A = FI + Sf[c].transpose() * Sf[c];
      double score;
      if (full_rank) {
        score = MinEigenvalue(A);
      } else {
        score = Eigen::LDLT<Eigen::MatrixXd>(A + Eigen::MatrixXd::Identity(pf, pf))
                    .vectorD()
                    .array()
                    .log()
                    .sum();
      }
      if (score > best_score) {
        best_score = score;
        best = static_cast<int>(c);
      }
    }
    taken[best] = true;
    chosen.push_back(best);
    FI += Sf[best].transpose() * Sf[best];
    PlannedCase pc;
    pc.config = cands[best].c;
    char name[32];
    std::snprintf(name, sizeof(name), "p%02d", k + 1);
    pc.config.name = name;
    pc.predicted_displacement_m = cands[best].d;
    pc.predicted_rotation_rad = cands[best].rot;
    pc.min_singular_value_after = std::sqrt(std::max(0.0, MinEigenvalue(FI)));
    plan->cases.push_back(pc);
  }
  return chosen;
}

// Final design quality on the fitted set, and of every joint as if fitted too.
void DesignQuality(const model::LegModel& leg, const std::vector<Candidate>& cands,
                   const std::vector<int>& chosen, const std::vector<int>& fit, PlanSummary* s) {
  const int nl = leg.num_links(), nj = leg.num_joints(), p = 2 * nl, P = p + nj;
  const int rows = static_cast<int>(cands[0].S.rows());
  Eigen::MatrixXd Sall(rows * chosen.size(), P);
  for (std::size_t c = 0; c < chosen.size(); ++c)
    Sall.middleRows(rows * c, rows) = cands[chosen[c]].S;
  const Eigen::MatrixXd Sfit = Columns(Sall, fit);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Sfit);
  s->singular_values = svd.singularValues();
  s->condition_number = s->singular_values.minCoeff() > 0
                            ? s->singular_values.maxCoeff() / s->singular_values.minCoeff()
                            : kInf;
  s->fitted_rel_std = RelStd(Sfit.transpose() * Sfit, 1e-12);
  s->predicted_rel_std = s->fitted_rel_std.head(p);
  for (int i = 0; i < nl; ++i) {
    s->parameter_names.push_back(leg.links[i].name + ".EI_x");
    s->parameter_names.push_back(leg.links[i].name + ".EI_z");
  }
  s->fitted_names = s->parameter_names;
  const Eigen::VectorXd all_rel_std = RelStd(Sall.transpose() * Sall, 1e-14);
  for (int j = 0; j < nj; ++j) {
    s->joint_names.push_back(leg.joints[j].name + ".stiffness");
    s->joint_rel_std.push_back(all_rel_std[p + j]);
    if (s->joint_fitted[j]) s->fitted_names.push_back(s->joint_names.back());
  }
}

}  // namespace

util::Expected<ExperimentPlan> PlanExperiment(const model::RobotModel& robot,
                                              const PlanOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  FGC_RETURN_IF_ERROR(opt.Validate());
  const int li = robot.LegIndex(opt.leg);
  if (li < 0)
    return util::InvalidArgument("leg: unknown leg '" + opt.leg + "' (robot has " +
                                 robot.LegNames() + ")");
  const model::LegModel& leg = robot.legs[li];
  const int nj = leg.num_joints(), p = 2 * leg.num_links();
  std::vector<Eigen::Vector3d> dirs = opt.directions;
  if (dirs.empty())
    for (int a = 0; a < 3; ++a)
      for (double s : {1.0, -1.0}) dirs.push_back(s * Eigen::Vector3d::Unit(a));

  ExperimentPlan plan;
  PlanSummary& s = plan.summary;
  const std::vector<Candidate> cands =
      FeasibleCandidates(robot, li, GridConfigurations(leg, opt), dirs, opt, &s);
  s.candidates = static_cast<int>(cands.size());
  s.rotation = opt.rotation;
  if (cands.empty())
    return util::InvalidArgument(
        "plan-experiment: no feasible candidate (check the grid and max displacement)");
  const int num_cases = std::min(opt.num_cases, static_cast<int>(cands.size()));
  ChooseFittedJoints(cands, num_cases, p, nj, opt.joints, &s);
  std::vector<int> fit;  // fitted columns: links, then the fitted joints
  for (int i = 0; i < p + nj; ++i)
    if (i < p || s.joint_fitted[i - p]) fit.push_back(i);
  const std::vector<int> chosen = GreedySelection(cands, fit, num_cases, &plan);
  DesignQuality(leg, cands, chosen, fit, &s);

  Experiment& ex = plan.experiment;
  ex.name = "planned bench test of " + robot.name + " leg " + leg.name;
  ex.robot_path = robot.source_path;
  ex.gravity_mps2 = opt.gravity_mps2;
  ex.default_sigma_mm = opt.sigma_mm;
  if (opt.rotation) ex.default_sigma_deg = opt.sigma_deg;
  for (const PlannedCase& pc : plan.cases) ex.cases.push_back(pc.config);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

nlohmann::json PlanJson(const ExperimentPlan& plan, const PlanOptions& opt) {
  nlohmann::json j;
  j["candidates"] = plan.summary.candidates;
  j["rejected"] = plan.summary.rejected;
  j["condition_number"] = plan.summary.condition_number;
  j["singular_values"] = std::vector<double>(
      plan.summary.singular_values.data(),
      plan.summary.singular_values.data() + plan.summary.singular_values.size());
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t i = 0; i < plan.summary.parameter_names.size(); ++i)
    params[plan.summary.parameter_names[i]] = plan.summary.predicted_rel_std[i];
  j["predicted_rel_std"] = params;
  nlohmann::json joints = nlohmann::json::object();
  for (std::size_t i = 0; i < plan.summary.joint_names.size(); ++i)
    joints[plan.summary.joint_names[i]] = plan.summary.joint_rel_std[i];
  j["joint_rel_std_if_fitted"] = joints;
  nlohmann::json fitted = nlohmann::json::object();
  for (std::size_t i = 0; i < plan.summary.fitted_names.size(); ++i)
    fitted[plan.summary.fitted_names[i]] = plan.summary.fitted_rel_std[i];
  j["fitted_parameters"] = fitted;
  j["rotation"] = opt.rotation;
  j["joints"] = ToString(opt.joints);
  if (opt.joints == JointTreatment::kAuto) {  // why auto fitted or held each joint
    nlohmann::json crit = nlohmann::json::object();
    for (std::size_t i = 0; i < plan.summary.joint_names.size(); ++i)
      crit[plan.summary.joint_names[i]] = plan.summary.joint_rel_std_all_candidates[i];
    j["auto_joint_rel_std"] = crit;
  }
  nlohmann::json cases = nlohmann::json::array();
  for (const PlannedCase& pc : plan.cases) {
    const Eigen::Vector3d d = pc.predicted_displacement_m * 1e3;
    cases.push_back(
        {{"name", pc.config.name},
         {"q_cmd_rad",
          std::vector<double>(pc.config.q_cmd_rad.data(),
                              pc.config.q_cmd_rad.data() + pc.config.q_cmd_rad.size())},
         {"force_N", {pc.config.force_N.x(), pc.config.force_N.y(), pc.config.force_N.z()}},
         {"predicted_displacement_mm", {d.x(), d.y(), d.z()}},
         {"predicted_rotation_deg",
          {pc.predicted_rotation_rad.x() * util::kDegPerRad,
           pc.predicted_rotation_rad.y() * util::kDegPerRad,
           pc.predicted_rotation_rad.z() * util::kDegPerRad}},
         {"min_singular_value_after", pc.min_singular_value_after}});
  }
  j["cases"] = cases;
  return j;
}

}  // namespace fgc::calib
