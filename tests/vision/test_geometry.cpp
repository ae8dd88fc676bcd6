// Small vision helpers against hand-computed values (issue 18 mutation check):
// planar scale, camera from a field of view, undistortion without distortion,
// pose interpolation. Every expected number is derived in the comment beside it.
#include <gtest/gtest.h>

#include <cmath>

#include "fgc/util/units.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/scale.h"

namespace fgc::vision {
namespace {

// Points (10, 20) and (40, 60) px are 50 px apart (3-4-5); 100 mm -> 2 mm/px.
TEST(VisionGeometry, ScaleFromPointsIsMillimetresPerPixel) {
  auto s = ScaleFromPoints({10, 20}, {40, 60}, 100.0);
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->length_px, 50.0);
  EXPECT_DOUBLE_EQ(s->mm_per_px, 2.0);
  EXPECT_FALSE(ScaleFromPoints({1, 1}, {1, 1}, 10.0).ok());
}

// A tag seen head-on as a 25 px square (two observations): 20 mm / 25 px = 0.8 mm/px,
// edge spread 0.
TEST(VisionGeometry, ScaleFromTagAveragesTheEdges) {
  std::vector<TagObservation> rows(2);
  for (int k = 0; k < 2; ++k) {
    rows[k].detection.id = 7;
    const double x0 = 100 + 3 * k, y0 = 50;
    rows[k].detection.corners_px = {cv::Point2d(x0, y0), cv::Point2d(x0 + 25, y0),
                                    cv::Point2d(x0 + 25, y0 + 25), cv::Point2d(x0, y0 + 25)};
  }
  auto s = ScaleFromTag(rows, 7, 20.0);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->samples, 8);
  EXPECT_DOUBLE_EQ(s->length_px, 25.0);
  EXPECT_DOUBLE_EQ(s->mm_per_px, 0.8);
  EXPECT_NEAR(s->spread_px, 0.0, 1e-9);
  EXPECT_FALSE(ScaleFromTag(rows, 8, 20.0).ok());
}

// 640 x 480, 90 deg: f = 320 / tan(45 deg) = 320 px; the principal point is the
// image centre in OpenCV's pixel-centre convention, ((640 - 1) / 2, (480 - 1) / 2).
TEST(VisionGeometry, CameraFromFovCentreConvention) {
  const CameraModel c = CameraModel::FromFov(640, 480, 90.0);
  EXPECT_NEAR(c.fx, 320.0, 1e-9);
  EXPECT_NEAR(c.fy, 320.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.cy, 239.5);
}

// No distortion: x = (u - cx) / fx, y = (v - cy) / fy, with fx != fy.
TEST(VisionGeometry, UndistortWithoutDistortionUsesEachFocalLength) {
  CameraModel c;
  c.width = 100, c.height = 80;
  c.fx = 200, c.fy = 100, c.cx = 50, c.cy = 40;
  const std::vector<cv::Point2d> n = c.Undistort({{90, 60}});
  ASSERT_EQ(n.size(), 1u);
  EXPECT_DOUBLE_EQ(n[0].x, 0.2);  // 40 / 200
  EXPECT_DOUBLE_EQ(n[0].y, 0.2);  // 20 / 100
  const cv::Point2d p = c.Project(Eigen::Vector3d(0.2, 0.2, 1.0));
  EXPECT_NEAR(p.x, 90, 1e-9);
  EXPECT_NEAR(p.y, 60, 1e-9);
}

// Interpolation at s = 0.25 between translations (0, 0, 0) and (4, -8, 2):
// (1, -2, 0.5); rotation about z from 0 to 80 deg: 20 deg.
TEST(VisionGeometry, InterpolatePoseWeights) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(4, -8, 2);
  b.linear() =
      Eigen::AngleAxisd(80 * util::kRadPerDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d t = InterpolatePose(a, b, 0.25);
  EXPECT_LT((t.translation() - Eigen::Vector3d(1, -2, 0.5)).norm(), 1e-12);
  EXPECT_LT((RotationVector(t.rotation()) - Eigen::Vector3d(0, 0, 20 * util::kRadPerDeg)).norm(),
            1e-12);
}

}  // namespace
}  // namespace fgc::vision
