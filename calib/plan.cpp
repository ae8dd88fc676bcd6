#include "calib/plan.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "calib/bench_prediction.h"
#include "calib/stiffness_parameters.h"
#include "model/util/progress.h"

namespace fgc::calib {

util::Status PlanOptions::Validate() const {
  if (num_cases < 1) return util::InvalidArgument("num_cases: expected >= 1");
  if (!(mass_kg > 0)) return util::InvalidArgument("mass_kg: expected > 0 kg");
  if (!(sigma_mm > 0)) return util::InvalidArgument("sigma_mm: expected > 0 mm");
  if (grid_points < 1) return util::InvalidArgument("grid_points: expected >= 1");
  if (!(joint_range_rad >= 0)) return util::InvalidArgument("joint_range_rad: expected >= 0");
  if (!(max_displacement_mm > 0)) return util::InvalidArgument("max_displacement_mm: expected > 0");
  for (const Eigen::Vector3d& d : directions)
    if (d.norm() < 1e-12) return util::InvalidArgument("directions: zero direction");
  return util::Status::Ok();
}

std::string PlanSummary::BriefReport() const {
  std::ostringstream os;
  os << candidates << " candidates (" << rejected << " rejected), smallest singular value "
     << (singular_values.size() ? singular_values.minCoeff() : 0.0) << ", condition number "
     << condition_number << ", worst predicted relative std "
     << (predicted_rel_std.size() ? predicted_rel_std.maxCoeff() : 0.0) << ", " << seconds * 1e3
     << " ms";
  return os.str();
}

util::Status CaseSensitivity(const model::RobotModel& robot, const BenchCase& c, double sigma_m,
                             Eigen::MatrixXd* S, Eigen::Vector3d* displacement_m) {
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
  BenchCase probe = c;
  probe.measured_displacement_m.setZero();
  std::unique_ptr<ceres::CostFunction> cost(
      MakeBenchCaseCost(robot, probe, Eigen::Matrix3d::Identity() / sigma_m));
  std::vector<const double*> pv(n);
  std::vector<std::vector<double>> jac(n, std::vector<double>(3));
  std::vector<double*> jp(n);
  for (int i = 0; i < n; ++i) {
    pv[i] = &x[i];
    jp[i] = jac[i].data();
  }
  double r[3];
  if (!cost->Evaluate(pv.data(), r, jp.data()) || !std::isfinite(r[0]) || !std::isfinite(r[1]) ||
      !std::isfinite(r[2]))
    return util::Status(util::StatusCode::kNoConvergence,
                        "case '" + c.name + "': forward statics failed");
  S->resize(3, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) (*S)(k, i) = jac[i][k];
  *displacement_m = Eigen::Vector3d(r[0], r[1], r[2]) * sigma_m;
  return util::Status::Ok();
}

util::Expected<ExperimentPlan> PlanExperiment(const model::RobotModel& robot,
                                              const PlanOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (util::Status s = opt.Validate(); !s.ok()) return s;
  const int li = robot.LegIndex(opt.leg);
  if (li < 0)
    return util::InvalidArgument("leg: unknown leg '" + opt.leg + "' (robot has " +
                                 robot.LegNames() + ")");
  const model::LegModel& leg = robot.legs[li];
  const int nl = leg.num_links(), nj = leg.num_joints(), p = 2 * nl;
  std::vector<Eigen::Vector3d> dirs = opt.directions;
  if (dirs.empty())
    for (int a = 0; a < 3; ++a)
      for (double s : {1.0, -1.0}) dirs.push_back(s * Eigen::Vector3d::Unit(a));

  // Candidate grid.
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

  struct Candidate {
    BenchCase c;
    Eigen::MatrixXd S;  // 3 x (2 nl + nj)
    Eigen::Vector3d d;
  };
  std::vector<Candidate> cands;
  ExperimentPlan plan;
  util::Progress progress("plan-experiment", configs.size() * dirs.size(), "candidates");
  std::size_t done = 0;
  for (const Eigen::VectorXd& q : configs) {
    if (opt.min_foot_height_m != -1.0) {
      Eigen::Vector3d foot = model::BodyFootPosition<double>(leg, robot.bending, q.data(), nullptr);
      if (foot.z() > opt.min_foot_height_m) {
        plan.summary.rejected += static_cast<int>(dirs.size());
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
        ++plan.summary.rejected;
        continue;
      }
      if (!CaseSensitivity(robot, cand.c, opt.sigma_mm * 1e-3, &cand.S, &cand.d).ok() ||
          cand.d.norm() * 1e3 > opt.max_displacement_mm) {
        ++plan.summary.rejected;
        continue;
      }
      cands.push_back(std::move(cand));
    }
  }
  progress.Finish();
  plan.summary.candidates = static_cast<int>(cands.size());
  if (cands.empty())
    return util::InvalidArgument(
        "plan-experiment: no feasible candidate (check the grid and max displacement)");

  // Greedy selection on the link columns.
  Eigen::MatrixXd FI = Eigen::MatrixXd::Zero(p, p);
  std::vector<bool> taken(cands.size(), false);
  auto min_eig = [](const Eigen::MatrixXd& A) {
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly)
        .eigenvalues()[0];
  };
  for (int k = 0; k < opt.num_cases && k < static_cast<int>(cands.size()); ++k) {
    const bool full_rank = min_eig(FI) > 1.0;
    int best = -1;
    double best_score = -1e300;
    for (std::size_t c = 0; c < cands.size(); ++c) {
      if (taken[c]) continue;
      const Eigen::MatrixXd Sl = cands[c].S.leftCols(p);
      const Eigen::MatrixXd A = FI + Sl.transpose() * Sl;
      double score;
      if (full_rank) {
        score = min_eig(A);
      } else {
        score = Eigen::LDLT<Eigen::MatrixXd>(A + Eigen::MatrixXd::Identity(p, p))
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
    const Eigen::MatrixXd Sl = cands[best].S.leftCols(p);
    FI += Sl.transpose() * Sl;
    PlannedCase pc;
    pc.config = cands[best].c;
    char name[32];
    std::snprintf(name, sizeof(name), "p%02d", k + 1);
    pc.config.name = name;
    pc.predicted_displacement_m = cands[best].d;
    pc.min_singular_value_after = std::sqrt(std::max(0.0, min_eig(FI)));
    plan.cases.push_back(pc);
  }

  // Final design quality, and what the joints would look like if fitted too.
  PlanSummary& s = plan.summary;
  Eigen::MatrixXd Sall(3 * plan.cases.size(), p + nj);
  for (std::size_t c = 0; c < plan.cases.size(); ++c) {
    Eigen::MatrixXd Sc;
    Eigen::Vector3d d;
    util::Status st = CaseSensitivity(robot, plan.cases[c].config, opt.sigma_mm * 1e-3, &Sc, &d);
    FGC_CHECK(st.ok(), st.message());
    Sall.middleRows(3 * c, 3) = Sc;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Sall.leftCols(p));
  s.singular_values = svd.singularValues();
  s.condition_number = s.singular_values.minCoeff() > 0
                           ? s.singular_values.maxCoeff() / s.singular_values.minCoeff()
                           : std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd FIl = Sall.leftCols(p).transpose() * Sall.leftCols(p);
  s.predicted_rel_std = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::infinity());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(FIl);
  if (es.eigenvalues().minCoeff() > 1e-12 * es.eigenvalues().maxCoeff())
    s.predicted_rel_std = FIl.inverse().diagonal().cwiseSqrt();
  for (int i = 0; i < nl; ++i) {
    s.parameter_names.push_back(leg.links[i].name + ".EI_x");
    s.parameter_names.push_back(leg.links[i].name + ".EI_z");
  }
  const Eigen::MatrixXd FIall = Sall.transpose() * Sall;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> esa(FIall);
  const bool all_ok = esa.eigenvalues().minCoeff() > 1e-14 * esa.eigenvalues().maxCoeff();
  const Eigen::MatrixXd inv_all = all_ok ? Eigen::MatrixXd(FIall.inverse()) : Eigen::MatrixXd();
  for (int j = 0; j < nj; ++j) {
    s.joint_names.push_back(leg.joints[j].name + ".stiffness");
    s.joint_rel_std.push_back(all_ok ? std::sqrt(std::max(0.0, inv_all(p + j, p + j)))
                                     : std::numeric_limits<double>::infinity());
  }

  Experiment& ex = plan.experiment;
  ex.name = "planned bench test of " + robot.name + " leg " + leg.name;
  ex.robot_path = robot.source_path;
  ex.gravity_mps2 = opt.gravity_mps2;
  ex.default_sigma_mm = opt.sigma_mm;
  for (const PlannedCase& pc : plan.cases) ex.cases.push_back(pc.config);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace fgc::calib
