// The sub-pixel edge fit's inner loops (vision/edge_profile.h): the vectorised sampler and the
// interleaved area sums give the same doubles as their scalar definitions, bit for bit, so the
// detector's corners do not depend on which loop ran.
#include "fgc/vision/edge_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace fgc::vision {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(EdgeProfile, InsideForBilinearAtTheBorders) {
  const cv::Mat img(10, 20, CV_8UC1, cv::Scalar(0));
  EXPECT_TRUE(InsideForBilinear(img, 0, 0));
  EXPECT_TRUE(InsideForBilinear(img, 18.999, 8.999));  // reads columns 18, 19 and rows 8, 9
  EXPECT_FALSE(InsideForBilinear(img, 19, 0));         // would read column 20
  EXPECT_FALSE(InsideForBilinear(img, 0, 9));
  EXPECT_FALSE(InsideForBilinear(img, -1e-9, 3));
  EXPECT_FALSE(InsideForBilinear(img, 3, std::numeric_limits<double>::quiet_NaN()));
}

TEST(EdgeProfile, BilinearInsideInterpolates) {
  cv::Mat img(2, 2, CV_8UC1);
  img.at<uint8_t>(0, 0) = 0, img.at<uint8_t>(0, 1) = 100;
  img.at<uint8_t>(1, 0) = 200, img.at<uint8_t>(1, 1) = 40;
  // (0.25, 0.5): top row 0.75 * 0 + 0.25 * 100 = 25, bottom 0.75 * 200 + 0.25 * 40 = 160.
  EXPECT_DOUBLE_EQ(BilinearInside(img.data, img.step[0], 0.25, 0.5), 92.5);
  EXPECT_DOUBLE_EQ(BilinearInside(img.data, img.step[0], 0, 0), 0);
}

TEST(EdgeProfile, SampleProfileEqualsTheScalarDefinitionBitForBit) {
  std::mt19937 rng(11);
  cv::Mat img(480, 640, CV_8UC1);
  cv::randu(img, 0, 256);
  std::uniform_real_distribution<double> pos(20, 460), angle(0, 2 * M_PI), half(1.5, 6);
  for (int trial = 0; trial < 2000; ++trial) {
    const double h = half(rng), a = angle(rng);
    const int n = 13 + trial % 40;  // odd and even counts: the vector loop and its tail
    const double step = 2 * h / (n - 1);
    std::vector<double> off_x(n), off_y(n), got(n);
    for (int k = 0; k < n; ++k) {
      off_x[k] = (-h + k * step) * std::cos(a);
      off_y[k] = (-h + k * step) * std::sin(a);
    }
    const double px = pos(rng) + 0.123456789 * trial, py = pos(rng);
    if (!InsideForBilinear(img, px + off_x[0], py + off_y[0]) ||
        !InsideForBilinear(img, px + off_x[n - 1], py + off_y[n - 1]))
      continue;
    SampleProfile(img.data, img.step[0], px, py, off_x.data(), off_y.data(), n, got.data());
    for (int k = 0; k < n; ++k) {
      const double want = BilinearInside(img.data, img.step[0], px + off_x[k], py + off_y[k]);
      ASSERT_TRUE(SameBits(got[k], want))
          << "trial " << trial << " k " << k << ": " << got[k] << " vs " << want;
    }
  }
}

TEST(EdgeProfile, ProfileAreasEqualTheSequentialSumsBitForBit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> grey(0, 255);
  for (int trial = 0; trial < 500; ++trial) {
    const size_t nprof = 2 + trial % 50, count = 1 + trial % 4;
    std::vector<double> prof(nprof * count);
    for (double& v : prof) v = grey(rng);
    const double lo = 20 + trial % 7, range = 180.5 - trial % 11;
    double areas[4] = {-1, -1, -1, -1};
    ProfileAreas(prof.data(), nprof, count, lo, range, areas);
    for (size_t j = 0; j < count; ++j) {
      const double* p = &prof[j * nprof];
      double want = 0;  // the definition: trapezoid weights, in sample order
      for (size_t k = 0; k < nprof; ++k) {
        const double w = (k == 0 || k == nprof - 1) ? 0.5 : 1.0;
        want += w * (p[k] - lo) / range;
      }
      ASSERT_TRUE(SameBits(areas[j], want)) << "trial " << trial << " profile " << j;
    }
    for (size_t j = count; j < 4; ++j) EXPECT_EQ(areas[j], -1) << "wrote past count";
  }
}

}  // namespace
}  // namespace fgc::vision
