// The markerless tracker on the real clip data/samples/video/ef1_fgc_underside.mp4
// (EF-I walking on a transparent ceiling, seen from below; 640x368, 24 fps, the
// footage starts at frame 72 after a title card). Frames 72..171 are tracked
// from the seeds documented in docs/markerless.md.
//
// Reference numbers (independent of the tracker): picked by hand on frames 72
// and 171 extracted with ffmpeg (`-vf "select=eq(n\,171)"`), cropped and
// enlarged 3x-6x with a 10 px grid drawn over them, reading feature positions
// off the grid (about +-1.5 px):
//   green LED on the body      frame 72 (358.3, 194.0)   frame 171 (330.0, 203.3)
//   board centre (mid-edges)   frame 72 (367.0, 178.3)   frame 171 (337.5, 188.0)
//   bolt of the rig's top-left corner bracket (static; moves with the hand-held
//   camera)                    frame 72 ( 81.7,  79.7)   frame 171 (114.2,  93.0)
//   LED across the lurch at 99 -> 100 (6x enlargement, 5 px grid):
//                              frame 99 (370.0, 200.0)   frame 100 (373.3, 195.3)
// The board centre is estimated from its four edges, so its displacement is
// the less precise one (+-3 px); the LED and the bolt are small features.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fgc/vision/point_tracker.h"
#include "fgc/vision/video_source.h"

namespace fgc::vision {
namespace {

TEST(PointTrackerRealClip, BodyWalksLeftAtTheHandMeasuredRate) {
  const std::string path = std::string(FGC_TEST_DATA_DIR) + "/samples/video/ef1_fgc_underside.mp4";
  VideoSourceOptions vo;
  vo.first_frame = 72;
  vo.last_frame = 171;
  vo.grey = true;
  auto src = VideoSource::Open(path, vo);
  ASSERT_TRUE(src.ok()) << src.status().message();
  // Seeds as documented: body centre, LED, rig bolt (all on frame 72).
  PointTracker tracker({}, {{72, 366.0, 178.0}, {72, 358.3, 194.0}, {72, 81.7, 79.7}}, 72, 171);
  Frame f;
  while (true) {
    util::Status st = src->Read(&f);
    if (st.code() == util::StatusCode::kNotFound) break;
    ASSERT_TRUE(st.ok()) << st.message();
    ASSERT_TRUE(tracker.AddFrame(f.index, f.image).ok());
  }
  auto t = tracker.Finish();
  ASSERT_TRUE(t.ok()) << t.status().message();
  ASSERT_EQ(t->num_frames(), 100);
  for (int p = 0; p < 3; ++p) EXPECT_EQ(t->summary.valid_frames[p], 100) << "point " << p + 1;

  const PointSample& body = t->at(0, 171);
  const PointSample& led = t->at(1, 171);
  const PointSample& bolt = t->at(2, 171);
  // Body centre displacement against the hand-measured board-centre displacement.
  EXPECT_NEAR(body.x_px - 366.0, 337.5 - 367.0, 4.0);
  EXPECT_NEAR(body.y_px - 178.0, 188.0 - 178.3, 4.0);
  // Small features against their hand-picked positions.
  EXPECT_NEAR(led.x_px, 330.0, 3.0);
  EXPECT_NEAR(led.y_px, 203.3, 3.0);
  EXPECT_NEAR(bolt.x_px, 114.2, 3.0);
  EXPECT_NEAR(bolt.y_px, 93.0, 3.0);
  // Walking direction and rate relative to the rig (camera motion removed):
  // by hand (-29.5 - 32.5, 9.7 - 13.3) = (-62, -3.6) px in 99 frames, i.e.
  // 15.0 px/s of video time (the clip is shown at x2 speed).
  const double dx = (body.x_px - 366.0) - (bolt.x_px - 81.7);
  const double dy = (body.y_px - 178.0) - (bolt.y_px - 79.7);
  const double speed_px_s = std::hypot(dx, dy) / (99.0 / 24.0);
  EXPECT_LT(dx, 0);  // walks towards -x (image left)
  EXPECT_NEAR(speed_px_s, 15.0, 2.0);
  // The body lurches by ~5.7 px in one frame at leg transitions (frames 100
  // and 148, half a gait period apart); the track follows the hand-picked LED.
  EXPECT_NEAR(t->at(1, 99).x_px, 370.0, 2.5);
  EXPECT_NEAR(t->at(1, 99).y_px, 200.0, 2.5);
  EXPECT_NEAR(t->at(1, 100).x_px, 373.3, 2.5);
  EXPECT_NEAR(t->at(1, 100).y_px, 195.3, 2.5);
  // Otherwise no jumps: at most 8 px per frame (the lurch is the largest step).
  for (int64_t k = 73; k <= 171; ++k) {
    const PointSample& a = t->at(0, k - 1);
    const PointSample& b = t->at(0, k);
    EXPECT_LT(std::hypot(b.x_px - a.x_px, b.y_px - a.y_px), 8.0) << "frame " << k;
  }
}

}  // namespace
}  // namespace fgc::vision
