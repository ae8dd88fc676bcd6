#pragma once
// JSON of one force distribution (`fgc distribute --json`): forces_N {leg: [fx,fy,fz]},
// wrench_residual (|A f + F_c|), wrench_residual_vector, kkt_residual, active_bounds
// [{leg, axis, bound, value_N}], qp_iterations, status ("ok" or the code) and message.

#include <nlohmann/json.hpp>

#include "fgc/force_distribution.h"
#include "fgc/model/robot_model.h"
#include "fgc/stance.h"

namespace fgc {

// `forces_N` and `summary` as ForceDistributor::Solve returned them for `stance`; `options` are
// the distributor's (for the bound values).
nlohmann::json ToJson(const ForceDistributionSummary& summary, const model::RobotModel& robot,
                      const StanceSet& stance, const LegVectors& forces_N,
                      const ForceDistributionOptions& options);

}  // namespace fgc
