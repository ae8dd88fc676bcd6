// TagRenderer::Render (samples only the pixels on a cell-colour edge) against
// RenderReference (every sample of every pixel): the frames must be identical, byte for
// byte, for scenes that reach every branch of the fast path.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::vision {
namespace {

// Tags at t: fronto-parallel, tilted up to ~75 deg, rolled, near (big cells), far (cells of
// ~2 px), partly outside each image edge, overlapping (painter's order), and one grazing
// the plane's horizon inside its box.
std::vector<TagPlacement> Scene(double t) {
  std::vector<TagPlacement> tags;
  auto add = [&](int id, double size_mm, cv::Vec3d r_rad, cv::Vec3d t_mm) {
    tags.push_back({id, size_mm * 1e-3, PoseFromRvecTvec(r_rad, t_mm * 1e-3)});
  };
  add(0, 30, {0, 0, 0}, {-60 + 3 * t, -20, 300});
  add(1, 30, {0.4, -0.5, 0.3 + 0.1 * t}, {60, 25, 280});
  add(2, 12, {0.1, 0.2, 1.0}, {10, 60, 500 + 20 * t});
  add(3, 40, {0, 0.9, 0}, {-175 + t, 0, 260});       // beyond the left edge
  add(4, 40, {-0.3, 0, 0.2}, {190, -40, 260});       // beyond the right edge
  add(5, 30, {0.2, 0, 0}, {0, -125 - t, 280});       // beyond the top
  add(6, 30, {0, 0.1, 0.7}, {-20, 130, 300});        // beyond the bottom
  add(7, 25, {1.3, 0.1, 0}, {-10, 0, 200});          // ~75 deg tilt
  add(8, 20, {0, 0, 0.3}, {-55 + 3 * t, -15, 290});  // in front of tag 0
  add(9, 6, {0, 0, 0}, {100, 80, 900});              // cells ~1 px
  return tags;
}

// A chessboard pattern (not a tag) behind the tags.
std::vector<PatternPlacement> Patterns() {
  PatternPlacement p;
  p.bitmap = cv::Mat(9, 13, CV_8UC1);
  for (int r = 0; r < p.bitmap.rows; ++r)
    for (int c = 0; c < p.bitmap.cols; ++c) p.bitmap.at<uint8_t>(r, c) = (r + c) % 2 ? 255 : 0;
  p.cell_m = 0.012;
  p.camera_T_pattern = PoseFromRvecTvec({0.2, 0.3, 0.1}, {0.0, 0.0, 0.6});
  return {p};
}

struct Case {
  std::string name;
  bool distortion;
  int supersample;
  double blur_sigma_px;
  double noise_sigma;
};

TEST(SynthRender, FastPathEqualsReference) {
  const std::vector<Case> cases = {
      {"distorted ss4 sharp", true, 4, 0.0, 2.0}, {"distorted ss4 blur", true, 4, 1.2, 2.0},
      {"distorted ss1 sharp", true, 1, 0.0, 2.0}, {"distorted ss1 blur", true, 1, 0.8, 0.0},
      {"pinhole ss4 sharp", false, 4, 0.0, 2.0},  {"pinhole ss4 blur", false, 4, 1.5, 2.0},
      {"pinhole ss1 sharp", false, 1, 0.0, 0.0},  {"pinhole ss3 blur", false, 3, 0.7, 2.0},
  };
  for (const Case& c : cases) {
    CameraModel cam = CameraModel::FromFov(640, 480, 60);
    if (c.distortion) cam.distortion = {-0.12, 0.03, 0.001, -0.0005, 0.0};
    SynthRenderOptions ro;
    ro.supersample = c.supersample;
    ro.blur_sigma_px = c.blur_sigma_px;
    ro.noise_sigma = c.noise_sigma;
    ro.black_level = 20.3;  // not integers: the sums of N levels round
    ro.white_level = 234.7;
    ro.background_level = 127.9;
    ro.seed = 7;
    const TagRenderer renderer(cam, "tag36h11", ro);
    for (int f = 0; f < 3; ++f) {
      const std::vector<TagPlacement> tags = Scene(f);
      const std::vector<PatternPlacement> patterns =
          f == 2 ? Patterns() : std::vector<PatternPlacement>{};
      const cv::Mat fast = renderer.Render(tags, static_cast<uint64_t>(f), patterns);
      const cv::Mat ref = renderer.RenderReference(tags, static_cast<uint64_t>(f), patterns);
      ASSERT_EQ(fast.type(), CV_8UC1);
      ASSERT_EQ(fast.size(), ref.size());
      EXPECT_EQ(cv::norm(fast, ref, cv::NORM_INF), 0) << c.name << ", frame " << f;
      // The frame is not trivially equal: the tags changed it.
      EXPECT_GT(cv::norm(ref, cv::Mat(ref.size(), CV_8UC1, cv::Scalar(128)), cv::NORM_INF), 60)
          << c.name;
    }
  }
}

// Without noise (the 8-bit rounding of the ideal image shows), pincushion distortion and a
// white border of several cells.
TEST(SynthRender, NoiseFreeFrameEqualsReferenceWithWideBorder) {
  CameraModel cam = CameraModel::FromFov(480, 360, 70);
  cam.distortion = {0.08, -0.02, 0, 0, 0};  // pincushion
  SynthRenderOptions ro;
  ro.white_border_cells = 4;
  ro.noise_sigma = 0;
  const TagRenderer renderer(cam, "tag36h11", ro);
  const std::vector<TagPlacement> tags = Scene(1.5);
  const cv::Mat fast = renderer.Render(tags, 0);
  const cv::Mat ref = renderer.RenderReference(tags, 0);
  EXPECT_EQ(cv::norm(fast, ref, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace fgc::vision
