// Displacement analysis on synthetic tracks (known speed, cosine vertical motion,
// NaN gaps) and the trial summary (hand-checked Wilson intervals and Fisher p).
#include <gtest/gtest.h>

#include <cmath>

#include "fgc/analysis/displacement.h"
#include "fgc/analysis/track.h"
#include "fgc/analysis/trials.h"
#include "fgc/util/csv.h"
#include "fgc/util/units.h"
#include "tests/analysis/synthetic.h"

namespace fgc::analysis {
namespace {

Track SynthTrackParsed(const testing::SynthTrack& s) {
  TrackReadOptions o;
  o.fps = s.fps;
  o.m_per_px = s.mm_per_px * 1e-3;
  return util::ValueOrThrow(ParseTrackText(testing::MakeXypts(s), "synth.csv", o));
}

TEST(DisplacementSynthetic, SpeedSpreadAndRun) {
  testing::SynthTrack s;
  DisplacementOptions o;
  o.period_s = s.period_s;
  auto r = AnalyseDisplacement(SynthTrackParsed(s), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->run_start_frame, s.nan_head);
  EXPECT_EQ(r->valid_frames, s.gap_begin - s.nan_head);  // longest run: before the gap
  EXPECT_EQ(r->cycles, 3);                               // 1500 frames = 24.98 s
  EXPECT_NEAR(r->speed_m_s * 1e3, s.speed_mm_s, 1e-6);
  EXPECT_EQ(r->direction, -1.0);
  // cos over uniform phase: 5-95 % range = 2 a cos(0.05 pi); p2p = 2 a.
  EXPECT_NEAR(r->vertical_spread_m * 1e3, 2 * s.amp_mm * std::cos(0.05 * util::kPi), 0.01);
  // The discrete LS line of a sampled cosine has a small slope (sum k cos = -N/2),
  // which tilts the detrended extremes by ~0.01 mm.
  EXPECT_NEAR(r->vertical_p2p_m * 1e3, 2 * s.amp_mm, 0.02);
  EXPECT_NEAR(r->vertical_line.slope * 1e3, s.trend_mm_s, 1e-3);  // y up: trend kept positive
  EXPECT_GT(r->Forward(r->x_m.size() - 1), 0.0);

  DisplacementOptions wide = o;
  wide.spread_low_percent = 0;
  wide.spread_high_percent = 100;
  auto w = AnalyseDisplacement(SynthTrackParsed(s), wide);
  ASSERT_TRUE(w.ok());
  EXPECT_NEAR(w->vertical_spread_m, w->vertical_p2p_m, 1e-12);

  const DisplacementBands b = ComputeBands({&*r}, s.period_s, 1.0 / s.fps);
  EXPECT_EQ(b.cycles, 3);
  ASSERT_EQ(b.phase_s.size(), 480u);
  EXPECT_NEAR(b.vertical_mean_m[0] * 1e3, s.amp_mm, 0.01);
  EXPECT_NEAR(b.vertical_mean_m[240] * 1e3, -s.amp_mm, 0.01);
  EXPECT_LT(b.vertical_std_m[100] * 1e3, 0.01);  // identical cycles
  EXPECT_NEAR(b.forward_mean_m[479] * 1e3, s.speed_mm_s * 479 / 60.0, 1e-6);
}

TEST(DisplacementSynthetic, ShortRunAndNanOnly) {
  testing::SynthTrack s;
  s.frames = 300;  // 5 s < T
  s.gap_begin = s.gap_end = 1000;
  DisplacementOptions o;
  o.period_s = s.period_s;
  auto r = AnalyseDisplacement(SynthTrackParsed(s), o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->cycles, 0);
  EXPECT_EQ(r->warnings.size(), 1u);
  s.nan_head = 300;  // every frame NaN
  auto n = AnalyseDisplacement(SynthTrackParsed(s), o);
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.status().message().find("no run of at least 2 valid frames"), std::string::npos);
  o.period_s = -1;
  EXPECT_FALSE(o.Validate().ok());
}

TEST(Trials, ManifestRatesIntervalsAndFisher) {
  auto m = ParseTrialManifest(
      "conditions:\n"
      "  - {name: no_fgc, label: No FGC, trials: [success, success, success, failure, failure,"
      " failure, failure, failure, failure, {outcome: failure, note: detached}]}\n"
      "  - {name: fgc, trials: [success, success, success, success, success, success, success,"
      " success, success, success]}\n",
      "t.yaml");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const TrialSummary s = SummariseTrials(*m);
  ASSERT_EQ(s.conditions.size(), 2u);
  EXPECT_EQ(s.conditions[0].successes, 3);
  EXPECT_EQ(s.conditions[0].trials, 10);
  EXPECT_EQ(s.conditions[1].label, "fgc");
  EXPECT_DOUBLE_EQ(s.conditions[1].rate, 1.0);
  // Wilson 95 %: 3/10 -> [0.1078, 0.6032], 10/10 -> [0.7225, 1] (standard tables).
  EXPECT_NEAR(s.conditions[0].wilson_low, 0.1078, 1e-4);
  EXPECT_NEAR(s.conditions[0].wilson_high, 0.6032, 1e-4);
  EXPECT_NEAR(s.conditions[1].wilson_low, 0.7225, 1e-4);
  // Fisher, margins 10/10 and 13 successes: P(3) = P(10) = C(10,3) / C(20,13) = 120 / 77520,
  // every other table is more likely, so p = 240 / 77520 = 0.0030960.
  EXPECT_NEAR(s.fisher_p, 0.0030960, 1e-6);
  EXPECT_NEAR(FisherExactTwoSided(1, 1, 1, 1), 1.0, 1e-12);
}

TEST(Trials, ManifestErrorsNameTheProblem) {
  auto bad = ParseTrialManifest("conditions:\n  - {name: a, trials: [success, maybe]}\n", "t.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'maybe'"), std::string::npos);
  EXPECT_NE(bad.status().message().find("t.yaml:2"), std::string::npos) << bad.status().message();
  EXPECT_FALSE(ParseTrialManifest("foo: 1\n", "t.yaml").ok());
  EXPECT_FALSE(ParseTrialManifest("conditions: [\n", "t.yaml").ok());
  EXPECT_FALSE(
      ParseTrialManifest("conditions:\n  - {name: a, trials: [success]}\n  - {name: a, trials: "
                         "[failure]}\n",
                         "t.yaml")
          .ok());
}

}  // namespace
}  // namespace fgc::analysis
