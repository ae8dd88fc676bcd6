// Gait generator: the paper's sampling instants, the EF-I swing windows
// (docs/ef1-facts.md §7), trot pairs and the body-frame foot trajectories.
#include <gtest/gtest.h>

#include <cmath>

#include "fgc/gait.h"

using namespace fgc;

namespace {
const std::vector<std::string> kLegs = {"LF", "RF", "LH", "RH"};
std::vector<Eigen::Vector3d> Nominal() {
  return {
      {0.115, 0.09, -0.03}, {0.115, -0.09, -0.03}, {-0.115, 0.09, -0.03}, {-0.115, -0.09, -0.03}};
}
Gait Make(GaitOptions o) {
  auto g = Gait::Create(o, kLegs, Nominal());
  EXPECT_TRUE(g.ok()) << g.status().message();
  return std::move(g).value();
}
}  // namespace

TEST(Gait, AmblingSamplingInstantsAreThePapersTi) {
  for (double T : {8.0, 4.0, 10.0}) {
    GaitOptions o;
    o.period_s = T;
    Gait g = Make(o);
    // Paper: t0 = 3T/16, t1 = t0 + T/16, t_i = t_{i-2} + T/4 (i = 2..7).
    std::vector<double> paper(8);
    paper[0] = 3 * T / 16;
    paper[1] = paper[0] + T / 16;
    for (int i = 2; i < 8; ++i) paper[i] = paper[i - 2] + T / 4;
    std::vector<double> ours = g.SamplingInstants(1);
    ASSERT_EQ(ours.size(), 8u);
    std::vector<double> wrapped;
    for (double t : paper) wrapped.push_back(std::fmod(t, T));
    std::sort(wrapped.begin(), wrapped.end());
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(ours[i], wrapped[i], 1e-12) << "T " << T << " i " << i;
  }
}

TEST(Gait, AmblingSwingWindowsOfEf1) {
  Gait g = Make(GaitOptions{});
  // docs/ef1-facts.md §7: RF [0, 1.5], RH [2, 3.5], LF [4, 5.5], LH [6, 7.5] s.
  EXPECT_NEAR(g.SwingStart(1), 0.0, 1e-12);
  EXPECT_NEAR(g.SwingStart(3), 2.0, 1e-12);
  EXPECT_NEAR(g.SwingStart(0), 4.0, 1e-12);
  EXPECT_NEAR(g.SwingStart(2), 6.0, 1e-12);
  EXPECT_NEAR(g.SwingDuration(), 1.5, 1e-12);
  EXPECT_FALSE(g.InStance(1, 0.7));
  EXPECT_TRUE(g.InStance(1, 1.7));
  EXPECT_FALSE(g.InStance(0, 5.0));
  EXPECT_EQ(g.Stance(1.75).Count(), 4);
  EXPECT_EQ(g.Stance(4.5).ToString(kLegs), "RF,LH,RH");
  // Right-continuous at transitions: at t = 1.5 RF has landed, at 2.0 RH lifts.
  EXPECT_EQ(g.Stance(1.5).Count(), 4);
  EXPECT_FALSE(g.Stance(2.0).Has(3));
  ASSERT_EQ(g.phases().size(), 8u);
  for (std::size_t k = 0; k < g.phases().size(); ++k) {
    const int expected = k % 2 == 0 ? 3 : 4;
    EXPECT_EQ(g.phases()[k].stance.Count(), expected) << "phase " << k;
  }
}

TEST(Gait, SamplesPerPhaseSubdivideEachPhase) {
  Gait g = Make(GaitOptions{});
  std::vector<double> t = g.SamplingInstants(3);
  ASSERT_EQ(t.size(), 24u);
  EXPECT_NEAR(t[1], 0.5, 1e-12);  // RF swing [0, 1.5] / 3
  EXPECT_NEAR(t[4], 1.5 + 0.5 / 3, 1e-12);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(g.PhaseIndex(t[i]), static_cast<int>(i / 3));
}

TEST(Gait, StanceFeetMoveBackAtBodyVelocityAndSwingReturns) {
  GaitOptions o;
  o.body_velocity_mps = 0.006;
  Gait g = Make(o);
  const double L = 0.006 * 0.8125 * 8.0;  // 39 mm stroke (docs/ef1-facts.md §7)
  EXPECT_NEAR(g.stroke_m(), L, 1e-15);
  // RF touches down at 1.5 s at nominal + L/2, then moves at -v.
  EXPECT_NEAR(g.Foot(1, 1.5).x(), 0.115 + L / 2, 1e-12);
  EXPECT_NEAR(g.Foot(1, 3.5).x(), 0.115 + L / 2 - 0.006 * 2.0, 1e-12);
  EXPECT_NEAR(g.Foot(1, 3.5).z(), -0.03, 1e-15);
  // Lift-off at 8 s (= 0) at nominal - L/2; mid-swing apex at step height.
  EXPECT_NEAR(g.Foot(1, 7.999999).x(), 0.115 - L / 2, 1e-8);
  EXPECT_NEAR(g.Foot(1, 0.75).z(), -0.03 + 0.015, 1e-12);
  EXPECT_NEAR(g.Foot(1, 0.75).x(), 0.115, 1e-12);
  EXPECT_NEAR(g.Foot(1, 0.0).x(), 0.115 - L / 2, 1e-12);
  // y never changes (straight walking).
  for (double t = 0; t < 8; t += 0.1) EXPECT_EQ(g.Foot(2, t).y(), 0.09);
  // Periodic.
  EXPECT_NEAR((g.Foot(3, 2.7) - g.Foot(3, 10.7)).norm(), 0.0, 1e-12);
}

TEST(Gait, TrotSwingsDiagonalPairs) {
  GaitOptions o;
  o.type = GaitType::kTrot;
  Gait g = Make(o);
  EXPECT_NEAR(g.duty_factor(), 0.5, 0);
  // RF + LH swing first, LF + RH from T/2.
  EXPECT_EQ(g.Stance(1.0).ToString(kLegs), "LF,RH");
  EXPECT_EQ(g.Stance(5.0).ToString(kLegs), "RF,LH");
  EXPECT_EQ(g.phases().size(), 2u);
  o.duty_factor = 0.75;
  Gait g2 = Make(o);
  EXPECT_EQ(g2.phases().size(), 4u);
  EXPECT_EQ(g2.Stance(2.5).Count(), 4);
}

TEST(Gait, RejectsBadOptions) {
  GaitOptions o;
  o.period_s = -1;
  EXPECT_FALSE(Gait::Create(o, kLegs, Nominal()).ok());
  o = GaitOptions{};
  o.duty_factor = 0.6;  // two legs would swing at once in an amble
  EXPECT_FALSE(Gait::Create(o, kLegs, Nominal()).ok());
  o = GaitOptions{};
  o.order = {0, 1, 2};
  EXPECT_FALSE(Gait::Create(o, kLegs, Nominal()).ok());
}
