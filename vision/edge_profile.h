#pragma once
// The inner loops of the AprilTag detector's sub-pixel edge fit (SubpixelRefine in
// apriltag_detector.cpp): grey profiles sampled across an edge by bilinear interpolation, and
// the area under each normalised profile. Exposed so the vectorised loops can be tested against
// their scalar definitions, double for double.

#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

namespace fgc::vision {

// True if bilinear interpolation at (x, y) reads only pixels of img (8-bit, one channel).
bool InsideForBilinear(const cv::Mat& img, double x, double y);

// Bilinear interpolation at a point InsideForBilinear accepted (the definition of a sample).
inline double BilinearInside(const uint8_t* data, size_t stride, double x, double y) {
  // For x, y >= 0 the int conversion is floor() (libm's floor is a call without SSE4.1).
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const uint8_t* r0 = data + static_cast<size_t>(y0) * stride;
  const uint8_t* r1 = r0 + stride;
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
         fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

// prof[k] = BilinearInside(data, stride, px + off_x[k], py + off_y[k]) for k < n; every sample
// must be inside. With SSE2 (every x86-64) two samples at a time, the same operations in the
// same order per lane: the same doubles as the scalar loop.
void SampleProfile(const uint8_t* data, size_t stride, double px, double py, const double* off_x,
                   const double* off_y, int n, double* prof);

// areas[j] = 0.5 (p_0 - lo) / range + sum_{0<k<nprof-1} (p_k - lo) / range
//            + 0.5 (p_{nprof-1} - lo) / range, summed in that order, for the `count` (1..4)
// profiles p = prof + j * nprof (nprof >= 2). The profiles' sums are independent chains:
// computed together their additions overlap without reordering any one sum.
void ProfileAreas(const double* prof, size_t nprof, size_t count, double lo, double range,
                  double* areas);

}  // namespace fgc::vision
