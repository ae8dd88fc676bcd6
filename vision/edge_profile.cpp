#include "fgc/vision/edge_profile.h"

#include <algorithm>

#include "fgc/util/status.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace fgc::vision {

bool InsideForBilinear(const cv::Mat& img, double x, double y) {
  if (!(x >= 0) || !(y >= 0)) return false;
  return static_cast<int>(x) + 1 < img.cols && static_cast<int>(y) + 1 < img.rows;
}

void SampleProfile(const uint8_t* data, size_t stride, double px, double py, const double* off_x,
                   const double* off_y, int n, double* prof) {
  int k = 0;
#if defined(__SSE2__)
  const __m128d vpx = _mm_set1_pd(px), vpy = _mm_set1_pd(py), one = _mm_set1_pd(1.0);
  for (; k + 2 <= n; k += 2) {
    const __m128d x = _mm_add_pd(vpx, _mm_loadu_pd(off_x + k));
    const __m128d y = _mm_add_pd(vpy, _mm_loadu_pd(off_y + k));
    const __m128i xi = _mm_cvttpd_epi32(x), yi = _mm_cvttpd_epi32(y);  // truncation, as the cast
    const __m128d fx = _mm_sub_pd(x, _mm_cvtepi32_pd(xi));
    const __m128d fy = _mm_sub_pd(y, _mm_cvtepi32_pd(yi));
    const int xa = _mm_cvtsi128_si32(xi), xb = _mm_cvtsi128_si32(_mm_srli_si128(xi, 4));
    const int ya = _mm_cvtsi128_si32(yi), yb = _mm_cvtsi128_si32(_mm_srli_si128(yi, 4));
    const uint8_t* a0 = data + static_cast<size_t>(ya) * stride + xa;
    const uint8_t* b0 = data + static_cast<size_t>(yb) * stride + xb;
    const uint8_t* a1 = a0 + stride;
    const uint8_t* b1 = b0 + stride;
    const __m128d v00 = _mm_cvtepi32_pd(_mm_setr_epi32(a0[0], b0[0], 0, 0));
    const __m128d v01 = _mm_cvtepi32_pd(_mm_setr_epi32(a0[1], b0[1], 0, 0));
    const __m128d v10 = _mm_cvtepi32_pd(_mm_setr_epi32(a1[0], b1[0], 0, 0));
    const __m128d v11 = _mm_cvtepi32_pd(_mm_setr_epi32(a1[1], b1[1], 0, 0));
    const __m128d gx = _mm_sub_pd(one, fx), gy = _mm_sub_pd(one, fy);
    const __m128d top = _mm_add_pd(_mm_mul_pd(gx, v00), _mm_mul_pd(fx, v01));
    const __m128d bottom = _mm_add_pd(_mm_mul_pd(gx, v10), _mm_mul_pd(fx, v11));
    _mm_storeu_pd(prof + k, _mm_add_pd(_mm_mul_pd(gy, top), _mm_mul_pd(fy, bottom)));
  }
#endif
  for (; k < n; ++k) prof[k] = BilinearInside(data, stride, px + off_x[k], py + off_y[k]);
}

void ProfileAreas(const double* prof, size_t nprof, size_t count, double lo, double range,
                  double* areas) {
  FGC_CHECK(count >= 1 && count <= 4 && nprof >= 2, "ProfileAreas: 1..4 profiles of >= 2 samples");
  double a[4] = {0, 0, 0, 0};
  const double* p[4];
  for (size_t j = 0; j < 4; ++j) p[j] = prof + std::min(j, count - 1) * nprof;
  for (size_t j = 0; j < 4; ++j) a[j] += 0.5 * (p[j][0] - lo) / range;
  for (size_t k = 1; k + 1 < nprof; ++k)
    for (size_t j = 0; j < 4; ++j) a[j] += (p[j][k] - lo) / range;
  for (size_t j = 0; j < 4; ++j) a[j] += 0.5 * (p[j][nprof - 1] - lo) / range;
  for (size_t j = 0; j < count; ++j) areas[j] = a[j];
}

}  // namespace fgc::vision
