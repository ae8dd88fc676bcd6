#include "fgc/compensator.h"

#include <algorithm>
#include <memory>
#include <sstream>
#include <utility>

#include "fgc/model/leg_kinematics.h"
#include "fgc/util/options_check.h"

namespace fgc {

std::string CompensatorSummary::BriefReport() const {
  std::ostringstream os;
  os << "Compensator: " << (status.ok() ? "ok" : status.ToString()) << "; " << forces.BriefReport()
     << "; statics iterations " << statics_iterations << ", max residual " << max_statics_residual_m
     << " m" << (balanced ? "" : " (UNBALANCED)");
  return os.str();
}

std::vector<Eigen::Vector3d> NominalFeet(const model::RobotModel& robot) {
  std::vector<Eigen::Vector3d> feet;
  for (const model::LegModel& leg : robot.legs) {
    Eigen::VectorXd q = leg.q_nominal_rad.size() == leg.num_joints()
                            ? leg.q_nominal_rad
                            : Eigen::VectorXd::Zero(leg.num_joints());
    feet.push_back(model::BodyFootPosition<double>(leg, robot.bending, q.data(), nullptr));
  }
  return feet;
}

util::Status CompensatorOptions::Validate() const {
  return util::OptionsCheck()
      .Nested("forces", forces.Validate())
      .Nested("statics", statics.Validate())
      .Nested("ik", ik.Validate());
}

OnlineCompensator::OnlineCompensator(const model::RobotModel& robot, CompensatorOptions options)
    : OnlineCompensator(std::make_shared<const model::RobotModel>(robot), std::move(options)) {}

namespace {
std::shared_ptr<const model::RobotModel> NonNull(std::shared_ptr<const model::RobotModel> robot) {
  FGC_CHECK(robot != nullptr, "OnlineCompensator: null robot");
  return robot;
}
}  // namespace

// The distributor and the statics solvers keep pointers to *robot_ (owned), never to a caller's.
OnlineCompensator::OnlineCompensator(std::shared_ptr<const model::RobotModel> robot_ptr,
                                     CompensatorOptions options)
    : robot_(NonNull(std::move(robot_ptr))),
      options_(options),
      distributor_(*robot_, options.forces) {
  const model::RobotModel& robot = *robot_;
  const util::Status valid = options_.Validate();
  FGC_CHECK(valid.ok(), "CompensatorOptions: " + valid.message());
  const int n = robot.num_legs();
  statics_.reserve(n);
  for (int i = 0; i < n; ++i) {
    statics_.emplace_back(robot, i, options_.statics);
    const int m = robot.legs[i].num_joints();
    model::LegState st;
    st.q_cmd_rad.setZero(m);
    st.q_actual_rad.setZero(m);
    st.deflection_m.setZero(robot.legs[i].num_deflections());
    states_.push_back(st);
    Eigen::VectorXd q = robot.legs[i].q_nominal_rad.size() == m ? robot.legs[i].q_nominal_rad
                                                                : Eigen::VectorXd::Zero(m);
    q_ik_.push_back(q);
    LegCommand c;
    c.q_rigid_rad.setZero(m);
    c.q_cmd_rad.setZero(m);
    c.dq_rad.setZero(m);
    commands_.push_back(c);
  }
  state_valid_.assign(n, false);
  previous_states_ = states_;
  smooth_history_.assign(n, 0);
  forces_ = ZeroLegVectors();
}

void OnlineCompensator::Reset() {
  for (int i = 0; i < robot_->num_legs(); ++i) {
    state_valid_[i] = false;
    smooth_history_[i] = 0;
    const model::LegModel& leg = robot_->legs[i];
    if (leg.q_nominal_rad.size() == leg.num_joints())
      q_ik_[i] = leg.q_nominal_rad;
    else
      q_ik_[i].setZero();
  }
  distributor_.Reset();  // cold QP start without rebuilding its workspace
}

void OnlineCompensator::PredictWarmStart(int leg) {
  model::LegState& st = states_[leg];
  model::LegState& prev = previous_states_[leg];
  // Linear extrapolation of the last two equilibria: along a smooth gait the warm
  // start then needs one Newton iteration instead of two. Only over small changes
  // (an irregular caller gets the plain warm start from the last solution).
  constexpr double kMaxChange = 0.1;  // rad (joints), m (deflections)
  bool predict = smooth_history_[leg] >= 2 && prev.q_actual_rad.size() == st.q_actual_rad.size() &&
                 prev.deflection_m.size() == st.deflection_m.size();
  prev.q_actual_rad.resize(st.q_actual_rad.size());  // fixed capacity: no allocation
  prev.deflection_m.resize(st.deflection_m.size());
  if (predict)
    predict = (st.q_actual_rad - prev.q_actual_rad).cwiseAbs().maxCoeff() <= kMaxChange &&
              (st.deflection_m - prev.deflection_m).cwiseAbs().maxCoeff() <= kMaxChange;
  // start <- 2 now - prev (when predicting), prev <- now.
  auto step = [predict](auto& start, auto& previous) {
    for (int k = 0; k < start.size(); ++k) {
      const double now = start[k];
      if (predict) start[k] = 2.0 * now - previous[k];
      previous[k] = now;
    }
  };
  step(st.q_actual_rad, prev.q_actual_rad);
  step(st.deflection_m, prev.deflection_m);
}

CompensatorSummary OnlineCompensator::Update(const StanceSet& stance,
                                             const LegVectors& body_p_foot_m) {
  CompensatorSummary sum;
  const int n = robot_->num_legs();
  if (options_.enabled) {
    sum.forces = distributor_.Solve(stance, body_p_foot_m, &forces_);
    if (!sum.forces.converged) {
      sum.status = sum.forces.status;
      return sum;
    }
    sum.balanced = sum.forces.status.ok();
    if (!sum.balanced && options_.fail_if_unbalanced) {
      sum.status = sum.forces.status;
      return sum;
    }
  } else {
    for (int i = 0; i < n; ++i) forces_[i].setZero();
  }
  if (stance != last_stance_) {
    for (int i = 0; i < n; ++i) smooth_history_[i] = 0;
    last_stance_ = stance;
  }
  for (int i = 0; i < n; ++i) {
    LegCommand& c = commands_[i];
    c.stance = stance.Has(i);
    c.body_p_target_m = body_p_foot_m[i];
    c.force_N = c.stance ? forces_[i] : Eigen::Vector3d::Zero();
    util::Status ik =
        model::SolveRigidIk(robot_->legs[i], body_p_foot_m[i], options_.ik, &q_ik_[i]);
    if (!ik.ok()) {
      smooth_history_[i] = 0;
      if (sum.status.ok()) sum.status = ik;
      q_ik_[i] = c.q_rigid_rad;  // keep the last good guess
      continue;
    }
    c.q_rigid_rad = q_ik_[i];
    if (!options_.enabled || !c.stance) {
      smooth_history_[i] = 0;
      c.q_cmd_rad = c.q_rigid_rad;
      c.dq_rad.setZero();
      continue;
    }
    model::LegState& st = states_[i];
    if (!state_valid_[i]) {
      // Cold start of the statics from the rigid solution.
      st.q_cmd_rad = c.q_rigid_rad;
      st.q_actual_rad = c.q_rigid_rad;
      st.deflection_m.setZero();
      smooth_history_[i] = 0;
    } else {
      PredictWarmStart(i);
    }
    model::LegStaticsSummary ls = statics_[i].SolveInverse(body_p_foot_m[i], c.force_N, &st);
    sum.statics_iterations += ls.iterations;
    sum.max_statics_residual_m = std::max(sum.max_statics_residual_m, ls.residual_m);
    if (!ls.converged) {
      state_valid_[i] = false;
      smooth_history_[i] = 0;
      if (sum.status.ok())
        sum.status =
            ls.status.ok()
                ? util::Status(util::StatusCode::kNoConvergence,
                               "leg " + robot_->legs[i].name + ": inverse statics did not converge")
                : ls.status;
      c.q_cmd_rad = c.q_rigid_rad;
      c.dq_rad.setZero();
      continue;
    }
    state_valid_[i] = true;
    smooth_history_[i] = std::min(smooth_history_[i] + 1, 2);
    c.q_cmd_rad = st.q_cmd_rad;
    c.dq_rad = c.q_cmd_rad - c.q_rigid_rad;
  }
  sum.converged = sum.status.ok();
  return sum;
}

}  // namespace fgc
