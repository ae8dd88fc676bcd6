#pragma once
// Periodic gait generator in the body frame (paper Fig. gait; docs/ef1-facts.md §7).
//
//  ambling: one leg swings at a time; leg k of `order` swings during
//           [k T / n, k T / n + (1 - duty) T). EF-I defaults (T = 8 s, duty
//           0.8125, order RF RH LF LH): RF [0, 1.5], RH [2, 3.5], LF [4, 5.5],
//           LH [6, 7.5] s, with 0.5 s of four-foot support between swings.
//  trot:    diagonal pairs; the pair of order[0] (RF + LH on a quadruped)
//           swings during [0, (1 - duty) T), the other pair from T / 2.
//
// A stance foot moves backwards at the body velocity (x only, the body walks
// along +x); over one stance it travels the stroke L = v * duty * T, centred
// on its nominal position. A swing foot goes from the lift-off point
// (nominal - L/2) to the touch-down point (nominal + L/2) along a cycloid in x
// with a smooth lift z = nominal_z + h (1 - cos(2 pi s)) / 2 (s = swing
// progress 0..1); +z is away from the climbing surface, i.e. towards the body.
//
// Phases are the intervals between consecutive stance-set changes; the
// stance set is constant within a phase (right-continuous at transitions).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fgc/stance.h"
#include "fgc/util/status.h"

namespace fgc {

enum class GaitType { kAmbling, kTrot };
const char* ToString(GaitType type);
bool FromString(const std::string& s, GaitType* type);

struct GaitOptions {
  GaitType type = GaitType::kAmbling;
  double period_s = 8.0;  // cycle time T (s), > 0
  // Fraction of the cycle a foot is in stance; <= 0 picks the gait's default:
  // ambling 13/16 = 0.8125 (EF-I), trot 0.5.
  double duty_factor = 0.0;
  // Body velocity along +x (m/s). 3 mm/s as in the authors' test program.
  double body_velocity_mps = 0.003;
  // Stance stroke (m). > 0 overrides the velocity: v = L / (duty T).
  double step_length_m = 0.0;
  double step_height_m = 0.015;  // swing lift (m); docs/ef1-facts.md §7: 16 mm front, 14 mm hind
  // Swing order by leg index (ambling: every leg once; trot: the first entry
  // chooses the pair that swings first). Empty = the robot's order resolved
  // from names RF, RH, LF, LH when present, else 0..n-1.
  std::vector<int> order;
  // Trot pairs by leg index; empty = diagonal pairs from names (LF+RH, RF+LH).
  std::vector<std::pair<int, int>> trot_pairs;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct GaitPhase {
  double start_s = 0.0;
  double end_s = 0.0;
  StanceSet stance;
};

class Gait {
 public:
  // leg_names: the robot's legs in order; nominal_body_p_foot_m: per leg, the
  // centre of its stroke (body frame, m). Validates the options.
  static util::Expected<Gait> Create(const GaitOptions& options,
                                     const std::vector<std::string>& leg_names,
                                     const std::vector<Eigen::Vector3d>& nominal_body_p_foot_m);

  const GaitOptions& options() const { return options_; }
  double period_s() const { return options_.period_s; }
  double duty_factor() const { return duty_; }
  double body_velocity_mps() const { return velocity_; }
  double stroke_m() const { return velocity_ * duty_ * options_.period_s; }
  int num_legs() const { return static_cast<int>(leg_names_.size()); }
  const std::vector<std::string>& leg_names() const { return leg_names_; }
  const Eigen::Vector3d& nominal_foot(int leg) const { return nominal_[leg]; }

  // Swing window of a leg within [0, T): start and duration (s).
  double SwingStart(int leg) const { return swing_start_[leg]; }
  double SwingDuration() const { return (1.0 - duty_) * options_.period_s; }

  // Phases covering [0, T) in time order.
  const std::vector<GaitPhase>& phases() const { return phases_; }
  int PhaseIndex(double t_s) const;  // phase containing t (mod T)
  StanceSet Stance(double t_s) const { return phases_[PhaseIndex(t_s)].stance; }
  bool InStance(int leg, double t_s) const;

  // Desired foot position of a leg in the body frame at time t (s, any t, periodic).
  Eigen::Vector3d Foot(int leg, double t_s) const;
  // All legs at once (allocation-free).
  void Feet(double t_s, LegVectors* body_p_foot_m) const;

  // Sampling instants for the offline compensation: samples_per_phase evenly
  // spaced instants per phase starting at its beginning, in [0, T). With 1 per
  // phase these are the stance/swing transitions (the paper's t_i mod T).
  std::vector<double> SamplingInstants(int samples_per_phase) const;

 private:
  double Wrap(double t_s) const;  // into [0, T)
  GaitOptions options_;
  std::vector<std::string> leg_names_;
  std::vector<Eigen::Vector3d> nominal_;
  std::vector<double> swing_start_;
  std::vector<GaitPhase> phases_;
  double duty_ = 0.8125;
  double velocity_ = 0.0;
};

}  // namespace fgc
