#pragma once
// Fixed-capacity per-leg containers shared by the force distribution, the gait
// and the compensators (no heap: they are passed through control loops).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fgc {

inline constexpr int kMaxLegs = 8;

// Which legs are in stance (bit i = leg i, in the robot's leg order).
class StanceSet {
 public:
  StanceSet() = default;
  static StanceSet All(int num_legs) {
    StanceSet s;
    s.bits_ = num_legs >= 32 ? ~0u : ((1u << num_legs) - 1u);
    return s;
  }
  bool Has(int leg) const { return (bits_ >> leg) & 1u; }
  void Set(int leg, bool stance = true) {
    if (stance)
      bits_ |= (1u << leg);
    else
      bits_ &= ~(1u << leg);
  }
  int Count() const { return __builtin_popcount(bits_); }
  std::uint32_t bits() const { return bits_; }
  bool operator==(const StanceSet& o) const { return bits_ == o.bits_; }
  bool operator!=(const StanceSet& o) const { return bits_ != o.bits_; }
  // "RF,LH,RH" from leg names in the robot's order.
  std::string ToString(const std::vector<std::string>& leg_names) const;

 private:
  std::uint32_t bits_ = 0;
};

// One 3-vector per leg (positions in m, or forces in N), in the robot's leg order.
using LegVectors = std::array<Eigen::Vector3d, kMaxLegs>;

inline LegVectors ZeroLegVectors() {
  LegVectors v;
  for (auto& e : v) e.setZero();
  return v;
}

}  // namespace fgc
