#include "fgc/gait.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fgc {

namespace {
// Transitions closer than this (s) are merged (floating-point products of T).
constexpr double kTimeEps = 1e-9;
}  // namespace

std::string StanceSet::ToString(const std::vector<std::string>& leg_names) const {
  std::string s;
  for (int i = 0; i < static_cast<int>(leg_names.size()); ++i) {
    if (!Has(i)) continue;
    if (!s.empty()) s += ",";
    s += leg_names[i];
  }
  return s;
}

const char* ToString(GaitType type) { return type == GaitType::kAmbling ? "ambling" : "trot"; }

bool FromString(const std::string& s, GaitType* type) {
  if (s == "ambling" || s == "amble") {
    *type = GaitType::kAmbling;
    return true;
  }
  if (s == "trot") {
    *type = GaitType::kTrot;
    return true;
  }
  return false;
}

util::Status GaitOptions::Validate() const {
  return util::OptionsCheck()
      .Positive("period_s", period_s, "s")
      .That(duty_factor < 1.0, "duty_factor", "a stance fraction < 1 (<= 0: the gait's default)",
            util::FormatNumber(duty_factor))
      .Finite("body_velocity_mps", body_velocity_mps, "m/s")
      .NonNegative("step_length_m", step_length_m, "m")
      .NonNegative("step_height_m", step_height_m, "m");
}

util::Expected<Gait> Gait::Create(const GaitOptions& options,
                                  const std::vector<std::string>& leg_names,
                                  const std::vector<Eigen::Vector3d>& nominal_body_p_foot_m) {
  if (util::Status s = options.Validate(); !s.ok())
    return util::InvalidArgument("gait: " + s.message());
  const int n = static_cast<int>(leg_names.size());
  if (n < 1 || n > kMaxLegs)
    return util::InvalidArgument("gait: expected 1.." + std::to_string(kMaxLegs) + " legs, got " +
                                 std::to_string(n));
  if (static_cast<int>(nominal_body_p_foot_m.size()) != n)
    return util::InvalidArgument("gait: expected one nominal foot per leg");
  Gait g;
  g.options_ = options;
  g.leg_names_ = leg_names;
  g.nominal_ = nominal_body_p_foot_m;
  const double T = options.period_s;
  const bool amble = options.type == GaitType::kAmbling;
  g.duty_ = options.duty_factor > 0.0 ? options.duty_factor : (amble ? 0.8125 : 0.5);
  g.velocity_ = options.step_length_m > 0.0 ? options.step_length_m / (g.duty_ * T)
                                            : options.body_velocity_mps;

  auto find = [&](const std::string& name) {
    auto it = std::find(leg_names.begin(), leg_names.end(), name);
    return it == leg_names.end() ? -1 : static_cast<int>(it - leg_names.begin());
  };
  std::vector<int> order = options.order;
  if (order.empty()) {
    for (const char* name : {"RF", "RH", "LF", "LH"}) {
      if (find(name) >= 0) order.push_back(find(name));
    }
    if (static_cast<int>(order.size()) != n) {
      order.clear();
      for (int i = 0; i < n; ++i) order.push_back(i);
    }
  }
  for (int leg : order) {
    if (leg < 0 || leg >= n) return util::InvalidArgument("gait: order has an invalid leg index");
  }

  g.swing_start_.assign(n, 0.0);
  std::vector<bool> assigned(n, false);
  if (amble) {
    if (static_cast<int>(order.size()) != n)
      return util::InvalidArgument("gait: ambling order must list every leg once");
    // One swing at a time: the swing must fit into its 1/n of the cycle.
    if ((1.0 - g.duty_) > 1.0 / n + kTimeEps)
      return util::InvalidArgument(
          "gait: ambling needs duty_factor >= 1 - 1/legs = " + std::to_string(1.0 - 1.0 / n) +
          ", got " + std::to_string(g.duty_));
    for (int k = 0; k < n; ++k) {
      if (assigned[order[k]]) return util::InvalidArgument("gait: order lists a leg twice");
      assigned[order[k]] = true;
      g.swing_start_[order[k]] = k * T / n;
    }
  } else {
    std::vector<std::pair<int, int>> pairs = options.trot_pairs;
    if (pairs.empty()) {
      if (n != 4 || find("LF") < 0 || find("RF") < 0 || find("LH") < 0 || find("RH") < 0)
        return util::InvalidArgument("gait: trot needs trot_pairs for a robot without LF/RF/LH/RH");
      pairs = {{find("RF"), find("LH")}, {find("LF"), find("RH")}};
    }
    if (pairs.size() != 2) return util::InvalidArgument("gait: trot needs exactly 2 leg pairs");
    if ((1.0 - g.duty_) > 0.5 + kTimeEps)
      return util::InvalidArgument("gait: trot needs duty_factor >= 0.5");
    // The pair holding order[0] swings first.
    if (!order.empty() && (pairs[1].first == order[0] || pairs[1].second == order[0]))
      std::swap(pairs[0], pairs[1]);
    for (int p = 0; p < 2; ++p) {
      for (int leg : {pairs[p].first, pairs[p].second}) {
        if (leg < 0 || leg >= n || assigned[leg])
          return util::InvalidArgument("gait: trot pairs must name distinct valid legs");
        assigned[leg] = true;
        g.swing_start_[leg] = p * T / 2.0;
      }
    }
    for (int i = 0; i < n; ++i) {
      if (!assigned[i]) return util::InvalidArgument("gait: trot pairs must cover every leg");
    }
  }

  // Phase boundaries: every swing start and end.
  std::vector<double> cuts = {0.0};
  for (int i = 0; i < n; ++i) {
    cuts.push_back(g.swing_start_[i]);
    cuts.push_back(std::fmod(g.swing_start_[i] + g.SwingDuration(), T));
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> unique;
  for (double c : cuts) {
    if (c > T - kTimeEps) c = 0.0;
    if (unique.empty() || c - unique.back() > kTimeEps) unique.push_back(c);
  }
  for (std::size_t k = 0; k < unique.size(); ++k) {
    GaitPhase ph;
    ph.start_s = unique[k];
    ph.end_s = k + 1 < unique.size() ? unique[k + 1] : T;
    const double mid = 0.5 * (ph.start_s + ph.end_s);
    for (int i = 0; i < n; ++i) ph.stance.Set(i, g.InStance(i, mid));
    // Merge neighbours with the same stance set (e.g. the wrap-around at 0).
    if (!g.phases_.empty() && g.phases_.back().stance == ph.stance) {
      g.phases_.back().end_s = ph.end_s;
    } else {
      g.phases_.push_back(ph);
    }
  }
  return g;
}

double Gait::Wrap(double t_s) const {
  const double T = options_.period_s;
  double t = std::fmod(t_s, T);
  if (t < 0) t += T;
  if (t >= T) t -= T;
  return t;
}

int Gait::PhaseIndex(double t_s) const {
  const double t = Wrap(t_s);
  for (int k = static_cast<int>(phases_.size()) - 1; k >= 0; --k) {
    if (t >= phases_[k].start_s - kTimeEps) return k;
  }
  return 0;
}

bool Gait::InStance(int leg, double t_s) const {
  // Time since the swing started, in [0, T).
  const double since = Wrap(t_s - swing_start_[leg] + kTimeEps) - kTimeEps;
  return since >= SwingDuration() - kTimeEps;
}

Eigen::Vector3d Gait::Foot(int leg, double t_s) const {
  const double T = options_.period_s;
  const double Ts = SwingDuration();
  const double L = stroke_m();
  const Eigen::Vector3d& nom = nominal_[leg];
  double since = Wrap(t_s - swing_start_[leg] + kTimeEps) - kTimeEps;  // time since lift-off
  since = std::max(since, 0.0);
  Eigen::Vector3d p = nom;
  if (since < Ts) {
    const double s = since / Ts;
    p.x() = nom.x() - 0.5 * L + L * (s - std::sin(2.0 * util::kPi * s) / (2.0 * util::kPi));
    p.z() = nom.z() + options_.step_height_m * 0.5 * (1.0 - std::cos(2.0 * util::kPi * s));
  } else {
    const double in_stance = std::min(since - Ts, T - Ts);
    p.x() = nom.x() + 0.5 * L - velocity_ * in_stance;
  }
  return p;
}

void Gait::Feet(double t_s, LegVectors* body_p_foot_m) const {
  for (int i = 0; i < num_legs(); ++i) (*body_p_foot_m)[i] = Foot(i, t_s);
}

std::vector<double> Gait::SamplingInstants(int samples_per_phase) const {
  std::vector<double> t;
  const int m = std::max(1, samples_per_phase);
  for (const GaitPhase& ph : phases_) {
    for (int k = 0; k < m; ++k) t.push_back(ph.start_s + (ph.end_s - ph.start_s) * k / m);
  }
  return t;
}

}  // namespace fgc
