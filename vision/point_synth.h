#pragma once
// Synthetic ground truth for the markerless tracker: a textured square target
// (band-limited random texture) moving and turning along a known sub-pixel
// trajectory over a second, static random texture, with sensor noise and an
// optional occluder. Frames are rendered on demand (a 600-frame benchmark
// never holds the clip in memory).
//
// Rendering of frame k: the target texture T (side target_side_px) is mapped
// into the image by x = c_k + R(theta_k) (u - u0), with bicubic interpolation
// of T and a bilinearly warped coverage mask for anti-aliased edges, over the
// background B; then Gaussian noise (noise_sigma grey levels) and rounding to
// 8 bit. Positions use the OpenCV pixel convention (pixel centres at integers).
//
// Trajectory: c_k = centre + (amp_x sin(2 pi k / period_x),
//                             amp_y sin(2 pi k / period_y + phase)),
//             theta_k = rot_amp sin(2 pi k / period_rot).

#include <cstdint>

#include <opencv2/core.hpp>
#include "fgc/util/status.h"

namespace fgc::vision {

struct TexturedTargetOptions {
  cv::Size image_size{640, 480};            // [px]
  int target_side_px = 121;                 // side of the square target [px]
  double texture_blur_sigma_px = 2.0;       // correlation length of both textures [px]
  double texture_contrast = 40.0;           // grey-level standard deviation of the textures
  cv::Point2d centre_px{320.0, 240.0};      // mean target centre [px]
  double amp_x_px = 60.0, amp_y_px = 40.0;  // trajectory amplitudes [px]
  double period_x_frames = 200.0, period_y_frames = 150.0;  // [frames]
  double phase_rad = 0.7;
  double rot_amp_rad = 0.0;          // turning amplitude [rad] (0: pure translation)
  double period_rot_frames = 300.0;  // [frames]
  double noise_sigma = 2.0;          // sensor noise [grey levels]
  // Occluder: a flat grey square of this side [px] covering the target centre
  // for frames occlude_first..occlude_last (inclusive); side 0 = none.
  int occluder_side_px = 0;
  int64_t occlude_first = -1, occlude_last = -1;
  uint64_t seed = 1;              // textures and noise
  util::Status Validate() const;  // names the field, the allowed range and the value
};

class TexturedTargetClip {
 public:
  explicit TexturedTargetClip(const TexturedTargetOptions& options);
  // Frame k (CV_8UC1). Deterministic: the noise of frame k depends on (seed, k) only.
  cv::Mat Render(int64_t k) const;
  // True image position of a point given in target coordinates relative to the
  // target centre (target_offset_px = 0: the centre) in frame k [px].
  cv::Point2d TruePoint(int64_t k, cv::Point2d target_offset_px = {0, 0}) const;
  double Angle(int64_t k) const;
  bool Occluded(int64_t k) const;
  const TexturedTargetOptions& options() const { return opt_; }

 private:
  TexturedTargetOptions opt_;
  cv::Mat background_, target_, mask_;  // CV_32F
};

}  // namespace fgc::vision
