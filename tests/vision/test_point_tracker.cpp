// Markerless point tracker on short synthetic clips (vision/point_synth.h gives
// the exact sub-pixel truth): accuracy (loose bounds; the 600-frame number is in
// bench_point_tracker), backward tracking from a later seed, loss -> NaN under
// occlusion and re-acquisition, the forward-backward check, the xypts layout,
// and errors for bad seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fgc/util/csv.h"
#include "fgc/vision/point_synth.h"
#include "fgc/vision/point_tracker.h"

namespace fgc::vision {
namespace {

TexturedTargetOptions SmallClip() {
  TexturedTargetOptions o;
  o.image_size = {320, 240};
  o.centre_px = {160.0, 120.0};
  o.target_side_px = 81;
  o.amp_x_px = 30;
  o.amp_y_px = 20;
  o.period_x_frames = 80;  // up to ~2.4 px/frame
  o.period_y_frames = 60;
  return o;
}

std::vector<cv::Mat> Render(const TexturedTargetClip& clip, int n) {
  std::vector<cv::Mat> f;
  for (int k = 0; k < n; ++k) f.push_back(clip.Render(k));
  return f;
}

// RMS error of point i over frames [from, to) that are valid; *valid counts them.
double RmsError(const PointTracks& t, const TexturedTargetClip& clip, int i, int from, int to,
                int* valid, cv::Point2d off = {0, 0}) {
  double se = 0;
  *valid = 0;
  for (int k = from; k < to; ++k) {
    const PointSample& s = t.at(i, k);
    if (!s.valid()) continue;
    const cv::Point2d g = clip.TruePoint(k, off);
    se += (s.x_px - g.x) * (s.x_px - g.x) + (s.y_px - g.y) * (s.y_px - g.y);
    ++*valid;
  }
  return *valid ? std::sqrt(se / *valid) : NAN;
}

TEST(PointTracker, TracksTranslatingTextureToSubPixel) {
  TexturedTargetClip clip(SmallClip());
  const int n = 120;
  const cv::Point2d p0 = clip.TruePoint(0);
  auto t = TrackPoints(Render(clip, n), {{0, p0.x, p0.y}});
  ASSERT_TRUE(t.ok()) << t.status().message();
  int valid = 0;
  const double rms = RmsError(*t, clip, 0, 0, n, &valid);
  EXPECT_EQ(valid, n);
  EXPECT_LT(rms, 0.2);  // bench: ~0.06 px over 600 frames
  EXPECT_EQ(t->at(0, 0).state, TrackState::kSeed);
  EXPECT_GT(t->summary.anchored, n - 5);
}

TEST(PointTracker, TurningTargetKeepsItsTemplateWithEuclideanAnchoring) {
  TexturedTargetOptions o = SmallClip();
  o.rot_amp_rad = 0.35;  // +-20 deg
  o.period_rot_frames = 100;
  TexturedTargetClip clip(o);
  const int n = 100;
  const cv::Point2d off(20, -15);  // off-centre: moves along an arc as the target turns
  const cv::Point2d p0 = clip.TruePoint(0, off);
  std::vector<cv::Mat> frames = Render(clip, n);
  auto t = TrackPoints(frames, {{0, p0.x, p0.y}});
  ASSERT_TRUE(t.ok()) << t.status().message();
  int valid = 0;
  EXPECT_LT(RmsError(*t, clip, 0, 0, n, &valid, off), 0.3);
  EXPECT_EQ(valid, n);
  EXPECT_EQ(t->summary.flow_only, 0);  // no re-anchoring needed
  // With a shift-only template the turn forces re-anchors (the drift path).
  PointTrackerOptions tr;
  tr.anchor_motion = AnchorMotion::kTranslation;
  auto t2 = TrackPoints(frames, {{0, p0.x, p0.y}}, tr);
  ASSERT_TRUE(t2.ok());
  EXPECT_GT(t2->summary.flow_only, 0);
}

TEST(PointTracker, TracksBackwardsFromALaterSeed) {
  TexturedTargetClip clip(SmallClip());
  const int n = 90, s = 60;
  const cv::Point2d ps = clip.TruePoint(s);
  const cv::Point2d off(-25, 20);
  const cv::Point2d ps2 = clip.TruePoint(20, off);
  auto t = TrackPoints(Render(clip, n), {{s, ps.x, ps.y}, {20, ps2.x, ps2.y}});
  ASSERT_TRUE(t.ok()) << t.status().message();
  int valid = 0;
  EXPECT_LT(RmsError(*t, clip, 0, 0, s, &valid), 0.2);
  EXPECT_EQ(valid, s);  // every frame before the seed
  EXPECT_LT(RmsError(*t, clip, 0, s, n, &valid), 0.2);
  EXPECT_EQ(valid, n - s);
  EXPECT_EQ(t->at(0, s).state, TrackState::kSeed);
  EXPECT_LT(RmsError(*t, clip, 1, 0, n, &valid, off), 0.2);
  EXPECT_EQ(valid, n);
}

TEST(PointTracker, OcclusionGivesNaNThenReacquires) {
  TexturedTargetOptions o = SmallClip();
  o.occluder_side_px = 50;  // hides the whole template (25 px) around the centre
  o.occlude_first = 30;
  o.occlude_last = 44;
  TexturedTargetClip clip(o);
  const int n = 80;
  const cv::Point2d p0 = clip.TruePoint(0);
  auto t = TrackPoints(Render(clip, n), {{0, p0.x, p0.y}});
  ASSERT_TRUE(t.ok()) << t.status().message();
  for (int k = 30; k <= 44; ++k) {
    EXPECT_FALSE(t->at(0, k).valid()) << "frame " << k;
    EXPECT_TRUE(std::isnan(t->at(0, k).x_px)) << "frame " << k;
  }
  // The search window widens while the point is hidden, so it is found on the
  // first frame it shows again.
  EXPECT_EQ(t->at(0, 45).state, TrackState::kReacquired);
  int valid = 0;
  EXPECT_LT(RmsError(*t, clip, 0, 45, n, &valid), 0.2);
  EXPECT_EQ(valid, n - 45);
  EXPECT_LT(RmsError(*t, clip, 0, 0, 30, &valid), 0.2);
  EXPECT_EQ(valid, 30);
  EXPECT_EQ(t->summary.losses, 1);
  EXPECT_GE(t->summary.reacquisitions, 1);
}

TEST(PointTracker, NoReacquisitionWithoutAConfidentMatch) {
  TexturedTargetOptions o = SmallClip();
  o.occluder_side_px = 50;
  o.occlude_first = 30;
  o.occlude_last = 79;  // hidden to the end
  TexturedTargetClip clip(o);
  const cv::Point2d p0 = clip.TruePoint(0);
  auto t = TrackPoints(Render(clip, 80), {{0, p0.x, p0.y}});
  ASSERT_TRUE(t.ok());
  for (int k = 30; k < 80; ++k) EXPECT_FALSE(t->at(0, k).valid()) << "frame " << k;
}

TEST(PointTracker, ForwardBackwardCheckRejectsInconsistentFlow) {
  TexturedTargetClip clip(SmallClip());
  std::vector<cv::Mat> frames = Render(clip, 40);
  // A cut to unrelated content for two frames: LK "converges" somewhere, but
  // the flow back does not return to the start (or the template does not match).
  TexturedTargetOptions other = SmallClip();
  other.seed = 99;
  TexturedTargetClip cut(other);
  frames[20] = cut.Render(20);
  frames[21] = cut.Render(21);
  const cv::Point2d p0 = clip.TruePoint(0);
  auto t = TrackPoints(frames, {{0, p0.x, p0.y}});
  ASSERT_TRUE(t.ok());
  EXPECT_FALSE(t->at(0, 20).valid());
  EXPECT_FALSE(t->at(0, 21).valid());
  EXPECT_TRUE(t->at(0, 22).valid());  // back on the real scene: re-acquired
  int valid = 0;
  EXPECT_LT(RmsError(*t, clip, 0, 22, 40, &valid), 0.2);

  // A threshold no LK step can meet: every step is rejected by the FB check
  // (counted), and the point survives only through template re-acquisition.
  PointTrackerOptions strict;
  strict.fb_max_error_px = 1e-7;
  auto s = TrackPoints(Render(clip, 20), {{0, p0.x, p0.y}}, strict);
  ASSERT_TRUE(s.ok());
  EXPECT_GE(s->summary.fb_rejections, 15);
  EXPECT_EQ(s->summary.anchored, 0);
  for (int k = 1; k < 20; ++k) EXPECT_NE(s->at(0, k).state, TrackState::kAnchored) << "frame " << k;
}

TEST(PointTracker, XyptsLayoutIsDltdv) {
  PointTracks t;
  t.first_frame = 2;
  t.samples.assign(2, std::vector<PointSample>(3));
  t.samples[0][0] = {10.5, 20.25, TrackState::kSeed, 1, 0};
  t.samples[0][1] = {11.0, 21.0, TrackState::kAnchored, 0.9f, 0.1f};
  t.samples[1][1] = {1.0 / 3.0, 7.0, TrackState::kAnchored, 0.9f, 0.1f};
  // samples[0][2], [1][0], [1][2] stay lost.
  const std::string all = FormatXyptsCsv(t, true);
  EXPECT_EQ(all,
            "pt1_cam1_X,pt1_cam1_Y,pt2_cam1_X,pt2_cam1_Y\n"
            "NaN,NaN,NaN,NaN\n"
            "NaN,NaN,NaN,NaN\n"
            "10.500000,20.250000,NaN,NaN\n"
            "11.000000,21.000000,0.333333,7.000000\n"
            "NaN,NaN,NaN,NaN\n");
  const std::string range = FormatXyptsCsv(t, false);
  auto table = util::ParseCsv(range, "range.csv");
  ASSERT_TRUE(table.ok());
  ASSERT_EQ(table->rows.size(), 3u);
  EXPECT_EQ(table->header.size(), 4u);
  EXPECT_DOUBLE_EQ(*table->Number(0, *table->Require("pt1_cam1_Y")), 20.25);
  EXPECT_TRUE(std::isnan(*table->Number(0, *table->Require("pt2_cam1_X"), true)));
}

// DLTdv8's own convention: 1-based, y up from the bottom row (image height 100: the top row
// y_opencv = 0 becomes 100, the bottom row 99 becomes 1). The default is OpenCV's, unchanged.
TEST(PointTracker, XyptsOriginAndYDirection) {
  PointTracks t;
  t.samples.assign(1, std::vector<PointSample>(2));
  t.samples[0][0] = {10.5, 0.0, TrackState::kSeed, 1, 0};
  t.samples[0][1] = {11.0, 99.0, TrackState::kAnchored, 0.9f, 0.1f};
  const std::string head = "pt1_cam1_X,pt1_cam1_Y\n";
  EXPECT_EQ(FormatXyptsCsv(t, true, {}), head + "10.500000,0.000000\n11.000000,99.000000\n");
  XyptsConvention c;
  c.origin_px = 1;
  EXPECT_EQ(FormatXyptsCsv(t, true, c), head + "11.500000,1.000000\n12.000000,100.000000\n");
  c.y_up = true;
  c.image_height_px = 100;
  EXPECT_EQ(FormatXyptsCsv(t, true, c), head + "11.500000,100.000000\n12.000000,1.000000\n");
  c.origin_px = 0;
  EXPECT_EQ(FormatXyptsCsv(t, true, c), head + "10.500000,99.000000\n11.000000,0.000000\n");
  c.image_height_px = 0;
  const util::Status st = WriteXyptsCsv(::testing::TempDir() + "/never.csv", t, true, c);
  EXPECT_NE(st.message().find("image_height_px: expected an image height > 0 px"),
            std::string::npos)
      << st.message();
  EXPECT_THROW(FormatXyptsCsv(t, true, c), std::logic_error);
}

TEST(PointTracker, BadSeedsAreClearErrors) {
  TexturedTargetClip clip(SmallClip());
  std::vector<cv::Mat> frames = Render(clip, 5);
  // Outside the 320x240 image (x in 0..319).
  auto a = TrackPoints(frames, {{0, 100, 100}, {2, 320.5, 10}});
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("seed 2 (frame 2)"), std::string::npos)
      << a.status().message();
  EXPECT_NE(a.status().message().find("outside the 320x240 image"), std::string::npos);
  auto neg = TrackPoints(frames, {{0, -0.6, 10}});
  EXPECT_FALSE(neg.ok());
  // A frame beyond the clip.
  auto b = TrackPoints(frames, {{7, 10, 10}});
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("outside the tracked range 0..4"), std::string::npos)
      << b.status().message();
  // Open-ended range: the error comes at Finish().
  PointTracker tr({}, {{9, 10, 10}}, 0, -1);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(tr.AddFrame(k, frames[k]).ok());
  auto c = tr.Finish();
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("beyond the last frame read (4)"), std::string::npos)
      << c.status().message();
  // No seeds, NaN positions, bad options.
  EXPECT_FALSE(PointTracker::Check({}, {}, 0, 4).ok());
  EXPECT_FALSE(PointTracker::Check({}, {{0, NAN, 1}}, 0, 4).ok());
  PointTrackerOptions bad;
  bad.lk_window_px = 20;
  EXPECT_FALSE(bad.Validate().ok());
  // Frames out of order.
  PointTracker order({}, {{0, 10, 10}}, 0, 4);
  EXPECT_FALSE(order.AddFrame(1, frames[1]).ok());
}

}  // namespace
}  // namespace fgc::vision
