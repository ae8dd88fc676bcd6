// AprilTag detection on rendered tags: pixel convention (the C library's
// +0.5 px offset), corner order against the synth ground truth, sub-pixel
// accuracy, poses, ROI re-detection, and the tracks CSV round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::vision {
namespace {

Eigen::Isometry3d Pose(double tx_mm, double ty_mm, double tz_mm, double rx = 0, double ry = 0,
                       double rz = 0) {
  return PoseFromRvecTvec({rx, ry, rz}, {tx_mm * 1e-3, ty_mm * 1e-3, tz_mm * 1e-3});
}

// A head-on upright tag is an axis-aligned square in the image: its corners
// are known by hand, independently of the renderer's projection code:
// camera fx = fy = 500 px, cx = 319.5, cy = 239.5, tag 40 mm at 400 mm ->
// half edge = 500 * 20 / 400 = 25 px around (319.5, 239.5).
TEST(AprilTag, PixelConventionAndCornerOrderOnHeadOnTag) {
  CameraModel cam;
  cam.width = 640, cam.height = 480, cam.fx = cam.fy = 500, cam.cx = 319.5, cam.cy = 239.5;
  SynthRenderOptions ro;
  ro.noise_sigma = 0;
  TagRenderer r(cam, "tag36h11", ro);
  cv::Mat img = r.Render({{7, 0.040, Pose(0, 0, 400)}}, 0);
  // Corner order c0..c3 = bottom-left, bottom-right, top-right, top-left (image y down).
  const cv::Point2d expected[4] = {{294.5, 264.5}, {344.5, 264.5}, {344.5, 214.5}, {294.5, 214.5}};
  TagTruth truth = ComputeTagTruth(cam, {7, 0.040, Pose(0, 0, 400)});
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(cv::norm(truth.corners_px[k] - expected[k]), 0, 1e-9) << k;

  for (bool refine : {false, true}) {
    AprilTagDetectorOptions o;
    o.subpixel_refine = refine;
    AprilTagDetector det(o);
    auto d = det.Detect(img);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_EQ(d[0].id, 7);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(cv::norm(d[0].corners_px[k] - expected[k]), 0, refine ? 0.03 : 0.25)
          << "corner " << k << " refine " << refine << " got " << d[0].corners_px[k];
    EXPECT_NEAR(cv::norm(d[0].centre_px - cv::Point2d(319.5, 239.5)), 0, refine ? 0.02 : 0.2);
  }
}

// Tags 5 (40 mm, x = x5_mm) and 9 (30 mm, x = -60 mm) at ~400 mm from a 640x480 camera.
cv::Mat TwoTags(double x5_mm, double noise_sigma, uint64_t seed) {
  SynthRenderOptions ro;
  ro.noise_sigma = noise_sigma;
  TagRenderer r(CameraModel::FromFov(640, 480, 60), "tag36h11", ro);
  return r.Render({{5, 0.040, Pose(x5_mm, -5, 400)}, {9, 0.030, Pose(-60, 20, 380)}}, seed);
}

// Detectors of one family share its decoding table (built once per process): one destroyed
// first leaves the others working (a freed table would be a use-after-free under ASan), and a
// detector with other bits corrected has its own.
TEST(AprilTag, DetectorsShareTheFamilyTableSafely) {
  const cv::Mat img = TwoTags(10, 0, 0);
  auto first = std::make_unique<AprilTagDetector>();
  AprilTagDetector second;
  AprilTagDetectorOptions exact;
  exact.max_bits_corrected = 0;
  AprilTagDetector third(exact);
  const std::vector<TagDetection> before = first->Detect(img);
  ASSERT_EQ(before.size(), 2u);
  first.reset();
  for (const AprilTagDetector* d : {&second, &third}) {
    const std::vector<TagDetection> after = d->Detect(img);
    ASSERT_EQ(after.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(after[i].id, before[i].id);
      EXPECT_EQ(after[i].corners_px[0], before[i].corners_px[0]);
    }
  }
  AprilTagDetector fourth;  // after a detector of the family was destroyed
  EXPECT_EQ(fourth.Detect(img).size(), 2u);
}

// Several regions in one call: each region's detections in region order, the same as one call
// per region.
TEST(AprilTag, SeveralRegionsInOneCallEqualOneCallEach) {
  const cv::Mat img = TwoTags(60, 1, 3);
  const AprilTagDetector det;
  const std::vector<cv::Rect> rois = {cv::Rect(0, 0, 320, 480), cv::Rect(300, 0, 340, 480),
                                      cv::Rect(0, 0, 640, 480), cv::Rect(5, 5, 10, 10)};
  std::vector<TagDetection> one_by_one;
  for (const cv::Rect& roi : rois) {
    const std::vector<TagDetection> d = det.Detect(img, roi);
    one_by_one.insert(one_by_one.end(), d.begin(), d.end());
  }
  const std::vector<TagDetection> together = det.Detect(img, rois);
  ASSERT_EQ(together.size(), 4u);  // each tag in its half and in the whole frame; none in 10x10
  ASSERT_EQ(together.size(), one_by_one.size());
  for (size_t i = 0; i < together.size(); ++i) {
    EXPECT_EQ(together[i].id, one_by_one[i].id);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(together[i].corners_px[k], one_by_one[i].corners_px[k]);
  }
  EXPECT_TRUE(det.Detect(img, std::vector<cv::Rect>{}).empty());
}

// The library's raw coordinates are +0.5 px from OpenCV's: undoing our shift
// on a tag at a known place shows the sign.
TEST(AprilTag, LibraryOffsetIsPlusHalfPixel) {
  CameraModel cam;
  cam.width = 640, cam.height = 480, cam.fx = cam.fy = 500, cam.cx = 300.25, cam.cy = 250.75;
  SynthRenderOptions ro;
  ro.noise_sigma = 0;
  TagRenderer r(cam, "tag36h11", ro);
  cv::Mat img = r.Render({{3, 0.050, Pose(0, 0, 400)}}, 0);
  AprilTagDetectorOptions o;
  o.subpixel_refine = false;
  auto d = AprilTagDetector(o).Detect(img);
  ASSERT_EQ(d.size(), 1u);
  const double raw_x = d[0].centre_px.x - kAprilTagPixelOffset;
  const double raw_y = d[0].centre_px.y - kAprilTagPixelOffset;
  EXPECT_NEAR(raw_x - 300.25, 0.5, 0.15);
  EXPECT_NEAR(raw_y - 250.75, 0.5, 0.15);
}

// Tilted tags with distortion and noise: corners and centre against the
// renderer's ground truth, pose against the true camera_T_tag.
TEST(AprilTag, TiltedTagsWithDistortionMatchTruth) {
  CameraModel cam = CameraModel::FromFov(640, 480, 60);
  cam.distortion = {-0.12, 0.05, 0.0005, -0.0003, 0.0};
  SynthRenderOptions ro;
  ro.noise_sigma = 2.0;
  TagRenderer r(cam, "tag36h11", ro);
  std::vector<TagPlacement> tags = {{0, 0.04, Pose(-60, -20, 350, 0.3, -0.2, 0.1)},
                                    {5, 0.04, Pose(70, 30, 320, -0.2, 0.4, 2.5)},
                                    {9, 0.03, Pose(0, 70, 300, 0.1, 0.1, -1.0)}};
  cv::Mat img = r.Render(tags, 0);
  TagTrackerOptions to;
  to.tag_size_by_id_m = {{0, 0.04}, {5, 0.04}, {9, 0.03}};
  to.camera = cam;
  AprilTagTracker tracker(to);
  auto obs = tracker.Process(img, 0, 0.0);
  ASSERT_EQ(obs.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    TagTruth t = ComputeTagTruth(cam, tags[i]);
    ASSERT_EQ(obs[i].detection.id, t.id);
    for (int k = 0; k < 4; ++k)
      EXPECT_LT(cv::norm(obs[i].detection.corners_px[k] - t.corners_px[k]), 0.15)
          << "tag " << t.id << " corner " << k;
    ASSERT_TRUE(obs[i].has_pose);
    EXPECT_LT((obs[i].camera_T_tag.translation() - t.camera_T_tag.translation()).norm(), 2e-3)
        << "tag " << t.id;
    Eigen::AngleAxisd dr(obs[i].camera_T_tag.rotation().transpose() * t.camera_T_tag.rotation());
    EXPECT_LT(dr.angle(), 0.03) << "tag " << t.id;
    EXPECT_LT(obs[i].reproj_px, 0.3);
  }
}

// ROI re-detection gives the same answers as full-frame detection, searches
// the whole frame only on the first frame, and finds a hidden tag again where it was.
TEST(AprilTag, RoiRedetectionMatchesFullFrame) {
  CameraModel cam = CameraModel::FromFov(640, 480, 60);
  SynthRenderOptions ro;
  TagRenderer r(cam, "tag36h11", ro);
  TagTrackerOptions roi_opt, full_opt;
  full_opt.roi_redetect = false;
  AprilTagTracker roi(roi_opt), full(full_opt);
  for (int f = 0; f < 12; ++f) {
    std::vector<TagPlacement> tags = {{1, 0.04, Pose(-50 + 2 * f, 0, 350, 0, 0.2, 0)}};
    if (f != 6)
      tags.push_back({2, 0.04, Pose(60, 10 - f, 330, 0.1, 0, 0.3)});  // tag 2 hidden in frame 6
    cv::Mat img = r.Render(tags, static_cast<uint64_t>(f));
    auto a = roi.Process(img, f, f / 30.0);
    auto b = full.Process(img, f, f / 30.0);
    ASSERT_EQ(a.size(), tags.size()) << "frame " << f;
    ASSERT_EQ(b.size(), tags.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].detection.id, b[i].detection.id);
      EXPECT_LT(cv::norm(a[i].detection.centre_px - b[i].detection.centre_px), 0.02)
          << "frame " << f;
    }
  }
  // One full search (frame 0); tag 2, hidden in frame 6, is looked for by one bounded search
  // there and found in frame 7 in the region where it was last seen.
  EXPECT_EQ(full.stats().full_frame_detections, 12);
  EXPECT_EQ(roi.stats().full_frame_detections, 1);
  EXPECT_EQ(roi.stats().roi_detections, 11);
  EXPECT_EQ(roi.stats().lost_searches, 1);
}

// A tag hidden for longer than the old 30-frame limit and reappearing far from where it
// vanished is found again by the bounded whole-frame searches (every lost_search_interval-th
// frame, coarse first), within that many frames, at the precision of normal tracking; the
// searches stay bounded while it is away.
TEST(AprilTag, HiddenTagIsFoundAgainByBoundedSearches) {
  CameraModel cam = CameraModel::FromFov(640, 480, 60);
  TagRenderer r(cam, "tag36h11", SynthRenderOptions{});
  TagTrackerOptions opt;  // defaults: interval 4
  TagTrackerOptions coarse_opt;
  coarse_opt.lost_search_decimate = 2;
  TagTrackerOptions full_opt;
  full_opt.roi_redetect = false;
  AprilTagTracker roi(opt), full(full_opt), coarse(coarse_opt);
  constexpr int kHiddenFrom = 5, kHiddenTo = 65;  // 60 frames: 1 s at 60 fps
  int first_seen_again = -1;
  for (int f = 0; f < 80; ++f) {
    std::vector<TagPlacement> tags = {{1, 0.04, Pose(-60, 0, 350, 0, 0.2, 0)}};
    const bool visible = f < kHiddenFrom || f >= kHiddenTo;
    // Reappears on the other side of the image from where it vanished.
    if (visible)
      tags.push_back(
          {2, 0.04,
           Pose(f < kHiddenFrom ? 70 : -10, f < kHiddenFrom ? 60 : -70, 330, 0.1, 0, 0.3)});
    cv::Mat img = r.Render(tags, static_cast<uint64_t>(f));
    auto a = roi.Process(img, f, f / 60.0);
    auto b = full.Process(img, f, f / 60.0);
    auto c = coarse.Process(img, f, f / 60.0);
    ASSERT_EQ(b.size(), tags.size()) << "frame " << f;
    if (f >= kHiddenTo + opt.lost_search_interval) {  // the coarse searches find it too
      ASSERT_EQ(c.size(), 2u) << "frame " << f;
      EXPECT_LT(cv::norm(c[1].detection.centre_px - b[1].detection.centre_px), 0.02);
    }
    if (f >= kHiddenTo && a.size() == 2 && first_seen_again < 0) first_seen_again = f;
    if (first_seen_again >= 0) {
      ASSERT_EQ(a.size(), 2u) << "frame " << f;
      for (size_t i = 0; i < a.size(); ++i)
        EXPECT_LT(cv::norm(a[i].detection.centre_px - b[i].detection.centre_px), 0.02)
            << "frame " << f;
    }
  }
  ASSERT_GE(first_seen_again, kHiddenTo);
  EXPECT_LT(first_seen_again, kHiddenTo + opt.lost_search_interval);
  // One coarse search per 4 frames while it was away (60 frames) and until it was found.
  const int64_t away = first_seen_again - kHiddenFrom + 1;
  EXPECT_LE(roi.stats().lost_searches,
            (away + opt.lost_search_interval - 1) / opt.lost_search_interval);
  EXPECT_GE(roi.stats().lost_searches, away / opt.lost_search_interval);
  EXPECT_EQ(roi.stats().full_frame_detections, 1);
  EXPECT_EQ(coarse.stats().lost_searches, roi.stats().lost_searches);
}

// tracks.csv from text (fuzzed in tests/fuzz): frame and tag_id must be integers that
// fit, not cast with overflow (UBSan); errors name file, line and column.
TEST(TracksCsv, ParsesTextAndRejectsHugeFrameAndTagId) {
  const std::string head =
      "frame,time_s,tag_id,cx_px,cy_px,c0x_px,c0y_px,c1x_px,c1y_px,c2x_px,c2y_px,c3x_px,c3y_px,"
      "margin\n";
  auto ok = ParseTracksCsv(head + "4,0.1,7,1,2,3,4,5,6,7,8,9,10,50\n", "t.csv");
  ASSERT_TRUE(ok.ok()) << ok.status().message();
  ASSERT_EQ(ok->size(), 1u);
  EXPECT_EQ((*ok)[0].frame, 4);
  EXPECT_EQ((*ok)[0].detection.id, 7);
  EXPECT_FALSE((*ok)[0].has_pose);
  auto frame = ParseTracksCsv(head + "1e30,0.1,7,1,2,3,4,5,6,7,8,9,10,50\n", "t.csv");
  ASSERT_FALSE(frame.ok());
  EXPECT_EQ(frame.status().message(), "t.csv:2: column 'frame': expected an integer, got '1e30'");
  auto id = ParseTracksCsv(head + "4,0.1,3e9,1,2,3,4,5,6,7,8,9,10,50\n", "t.csv");
  ASSERT_FALSE(id.ok());
  EXPECT_EQ(id.status().message(), "t.csv:2: column 'tag_id': expected an integer, got '3e9'");
}

}  // namespace
}  // namespace fgc::vision
