#pragma once
// Rigid inverse kinematics: the closed form of the EF-I legs (docs/ef1-facts.md §2)
// and a generic damped-Newton IK for any chain. Unreachable targets are
// reported as a status, never as NaN.

#include <Eigen/Core>

#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc::model {

struct IkOptions {
  bool prefer_closed_form = true;  // use LegModel::closed_form_ik when valid
  double tolerance_m = 1e-12;      // numeric IK: stop when |residual| below (m)
  int max_iterations = 100;        // numeric IK iterations
  util::Status Validate() const;   // names the field, the allowed range and the value
};

struct IkSummary {
  bool converged = false;
  bool closed_form = false;
  int iterations = 0;
  double residual_m = 0.0;
  std::string BriefReport() const;
};

// Joint angles q (size m) that put the rigid foot at body_p_foot_m. `q` is
// also the initial guess of the numeric IK (pass the nominal or the previous
// solution). Returns kUnreachable (with the distance to the workspace in the
// message) or kNoConvergence.
util::Status SolveRigidIk(const LegModel& leg, const Eigen::Vector3d& body_p_foot_m,
                          const IkOptions& options, Eigen::VectorXd* q,
                          IkSummary* summary = nullptr);

namespace detail {
// The EF-I closed form (docs/ef1-facts.md §2) on a shoulder-frame target; needs
// leg.closed_form_ik (signs) and links 0..2 (L1, L2, L3). Returns kUnreachable
// whose message is only the distance outside the workspace (m, "%.17g"), angles wrapped to (-pi,
// pi]. Does not check that the result reproduces the target (SolveRigidIk does).
util::Status ClosedFormIkShoulder(const LegModel& leg, const Eigen::Vector3d& shoulder_p_foot_m,
                                  double q[3]);
}  // namespace detail

}  // namespace fgc::model
