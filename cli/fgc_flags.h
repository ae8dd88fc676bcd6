#pragma once
// Flags shared by the commands that build a gait or run the force QP (compensate, simulate,
// calibrate-walk, validate): parsed into fgc:: options with UsageErrors naming the flag.

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/compensator.h"
#include "fgc/force_distribution.h"
#include "fgc/gait.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/units.h"

namespace fgc::cli {

// Flags shared by the commands that run the force QP.
struct QpFlags {
  double angle_deg = 180.0;
  double s = 500.0;
  double alpha = 1.0;
  double bound_N = 5.0;
  void Add(CLI::App* c) {
    c->add_option("--angle-deg", angle_deg,
                  "climbing angle (deg): 0 floor, 90 wall, 180 ceiling (default 180)");
    c->add_option("--s", s, "wrench-balance weight s, S = s I6 (default 500)");
    c->add_option("--alpha", alpha, "force regularisation alpha, W = I (default 1)");
    c->add_option("--bound", bound_N, "force box per component, +-bound (N, default 5)");
  }
  ForceDistributionOptions Options() const {
    if (!(s > 0) || !std::isfinite(s)) throw UsageError("--s: expected a positive number");
    // alpha = 0 leaves the distribution over redundant stance feet undetermined (a
    // singular Hessian): the QP would fail later as "non_convex".
    if (!(alpha > 0) || !std::isfinite(alpha) || alpha > 1e12)
      throw UsageError("--alpha: expected 0 < alpha <= 1e12 (regularisation weight)");
    if (!(bound_N > 0)) throw UsageError("--bound: expected a positive force (N)");
    if (!std::isfinite(angle_deg)) throw UsageError("--angle-deg: expected a finite angle");
    ForceDistributionOptions o;
    o.climbing_angle_rad = angle_deg * util::kRadPerDeg;
    o.SetScalarS(s);
    o.alpha = alpha;
    o.lower_N.setConstant(-bound_N);
    o.upper_N.setConstant(bound_N);
    ThrowIfInvalidOptions(o.Validate(), {{"climbing_angle_rad", "--angle-deg"},
                                         {"S", "--s"},
                                         {"alpha", "--alpha"},
                                         {"lower_N, upper_N", "--bound"}});
    return o;
  }
};

// Flags of the gait generator.
struct GaitFlags {
  std::string gait = "ambling";
  double period_s = 8.0;
  double duty = 0.0;
  double velocity_mm_s = 3.0;
  double step_length_mm = 0.0;
  double step_height_mm = 15.0;
  void Add(CLI::App* c, bool gait_choice = true) {
    if (gait_choice) c->add_option("--gait", gait, "ambling|trot (default ambling)");
    c->add_option("--period", period_s, "gait cycle T (s, default 8)");
    c->add_option("--duty", duty, "duty factor (0..1); default ambling 0.8125 (EF-I), trot 0.5");
    c->add_option("--velocity-mm-s", velocity_mm_s, "body velocity along +x (mm/s, default 3)");
    c->add_option("--step-length-mm", step_length_mm,
                  "stance stroke (mm); > 0 overrides the velocity");
    c->add_option("--step-height-mm", step_height_mm, "swing lift (mm, default 15)");
  }
  Gait Make(const model::RobotModel& robot) const {
    GaitOptions o;
    if (!FromString(gait, &o.type))
      throw UsageError("--gait: expected ambling or trot, got '" + gait + "'");
    if (!(period_s > 0) || !(period_s <= 1e4))
      throw UsageError("--period: expected a positive time (s), at most 10000 s");
    if (!(duty >= 0 && duty < 1)) throw UsageError("--duty: expected a fraction in (0, 1)");
    // Bounds far beyond any legged robot, so absurd values are flag errors and not
    // an internal "force QP: invalid_input" or an unreachable foot 1e296 m away.
    if (!(std::abs(velocity_mm_s) <= 1e4))
      throw UsageError("--velocity-mm-s: expected a finite speed (mm/s) within +-10000 mm/s");
    if (!(step_length_mm >= 0) || !(step_length_mm <= 1e4))
      throw UsageError(
          "--step-length-mm: expected a stroke >= 0 mm, at most 10000 mm (0 = from the velocity)");
    if (!(step_height_mm >= 0) || !(step_height_mm <= 1e4))
      throw UsageError("--step-height-mm: expected a lift >= 0 mm, at most 10000 mm");
    o.period_s = period_s;
    o.duty_factor = duty;
    o.body_velocity_mps = velocity_mm_s * 1e-3;
    o.step_length_m = step_length_mm * 1e-3;
    o.step_height_m = step_height_mm * 1e-3;
    ThrowIfInvalidOptions(o.Validate(), {{"period_s", "--period"},
                                         {"duty_factor", "--duty"},
                                         {"body_velocity_mps", "--velocity-mm-s"},
                                         {"step_length_m", "--step-length-mm"},
                                         {"step_height_m", "--step-height-mm"}});
    std::vector<std::string> names;
    for (const auto& leg : robot.legs) names.push_back(leg.name);
    auto g = Gait::Create(o, names, NominalFeet(robot));
    if (!g.ok()) throw UsageError(g.status().message());
    return std::move(g).value();
  }
};

}  // namespace fgc::cli
