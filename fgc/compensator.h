#pragma once
// Feedforward gravity compensation (paper Fig. 2), online form: for the
// current stance set and desired body-frame feet, distribute the weight over
// the stance feet (ForceDistributor), solve each stance leg's inverse compliant
// statics (model::LegStaticsSolver::SolveInverse) for the command q_cmd that
// puts the DEFLECTED foot on the target, and the rigid IK q_rigid of the same
// target (the paper's q_t). The compensation is dq = q_cmd - q_rigid; swing
// legs get dq = 0 (their command is q_rigid). With `enabled = false` ("No FGC")
// the same pipeline runs with dq = 0 exactly.
//
// Owns every workspace (QP, per-leg statics, IK guesses) and warm-starts each
// from the previous Update(); no heap allocation in the steady state (tested).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "fgc/force_distribution.h"
#include "fgc/model/leg_ik.h"
#include "fgc/model/leg_statics.h"
#include "fgc/model/robot_model.h"
#include "fgc/stance.h"
#include "fgc/util/status.h"

namespace fgc {

struct CompensatorOptions {
  ForceDistributionOptions forces;  // QP weights, bounds, climbing angle
  model::LegStaticsOptions statics;
  model::IkOptions ik;
  bool enabled = true;  // false: "No FGC", dq = 0 and no QP / statics solves
  // When the stance set cannot balance the load exactly (ForceDistributor
  // status kInfeasible) the QP optimum is still the best compromise of eq. 5,
  // as in the paper; true makes Update() fail instead.
  bool fail_if_unbalanced = false;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, model::kMaxJoints, 1>;

// Output of one leg.
struct LegCommand {
  bool stance = false;
  JointVector q_rigid_rad;  // rigid IK of the target (paper's q_t)
  JointVector q_cmd_rad;    // command sent to the servos (q_rigid + dq)
  JointVector dq_rad;       // compensation q_cmd - q_rigid (0 for swing / No FGC)
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();          // surface on foot, body axes
  Eigen::Vector3d body_p_target_m = Eigen::Vector3d::Zero();  // desired foot
};

struct CompensatorSummary {
  util::Status status;  // first failure (QP infeasible, IK unreachable, statics)
  bool converged = false;
  ForceDistributionSummary forces;
  bool balanced = true;        // forces.status.ok(): the load is balanced within tolerance
  int statics_iterations = 0;  // summed over the stance legs
  double max_statics_residual_m = 0.0;
  std::string BriefReport() const;
};

// Shares ownership of its robot: the solvers inside point into it, so it must stay at one address
// for the compensator's lifetime (a temporary passed in used to dangle). Copies of the compensator
// share the same const robot.
class OnlineCompensator {
 public:
  OnlineCompensator(std::shared_ptr<const model::RobotModel> robot,
                    CompensatorOptions options = {});
  // Copies `robot` into an owned one (later changes to the caller's robot are not seen).
  OnlineCompensator(const model::RobotModel& robot, CompensatorOptions options = {});

  // One control tick. body_p_foot_m: desired feet of all legs (body frame, m).
  CompensatorSummary Update(const StanceSet& stance, const LegVectors& body_p_foot_m);

  const LegCommand& command(int leg) const { return commands_[leg]; }
  const model::RobotModel& robot() const { return *robot_; }
  const std::shared_ptr<const model::RobotModel>& shared_robot() const { return robot_; }
  const CompensatorOptions& options() const { return options_; }
  // Forget warm starts (next Update() is a cold start).
  void Reset();

 private:
  // Turns states_[leg] (the last solution) into the next warm start; keeps it in previous_states_.
  void PredictWarmStart(int leg);

  std::shared_ptr<const model::RobotModel> robot_;  // never null
  CompensatorOptions options_;
  ForceDistributor distributor_;
  std::vector<model::LegStaticsSolver> statics_;
  std::vector<model::LegState> states_;
  std::vector<bool> state_valid_;
  // Predictor: the solution one tick before states_ (deflection, q_actual), and how
  // many of the leg's last solves (0..2) converged in a row under the current stance
  // set (the foot forces change smoothly only while the stance set holds).
  std::vector<model::LegState> previous_states_;
  std::vector<int> smooth_history_;
  StanceSet last_stance_;
  std::vector<Eigen::VectorXd> q_ik_;  // IK guesses (sized once)
  std::vector<LegCommand> commands_;
  LegVectors forces_;
};

// Nominal feet of a robot: rigid FK at each leg's q_nominal (body frame, m).
std::vector<Eigen::Vector3d> NominalFeet(const model::RobotModel& robot);

}  // namespace fgc
