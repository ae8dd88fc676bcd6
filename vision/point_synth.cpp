#include "fgc/vision/point_synth.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace fgc::vision {
namespace {

cv::Mat RandomTexture(cv::Size size, double sigma, double contrast, cv::RNG& rng) {
  cv::Mat t(size, CV_32F);
  rng.fill(t, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(t, t, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
  cv::Scalar mean, sd;
  cv::meanStdDev(t, mean, sd);
  t = (t - mean[0]) * (contrast / sd[0]) + 128.0;
  return t;
}

}  // namespace

util::Status TexturedTargetOptions::Validate() const {
  return util::OptionsCheck()
      .AtLeast("image_size.width", image_size.width, 8)
      .AtLeast("image_size.height", image_size.height, 8)
      .IntInRange("target_side_px", target_side_px, 3,
                  std::min(image_size.width, image_size.height))
      .NonNegative("texture_blur_sigma_px", texture_blur_sigma_px, "px")
      .NonNegative("texture_contrast", texture_contrast, "grey levels")
      .Finite("centre_px.x", centre_px.x, "px")
      .Finite("centre_px.y", centre_px.y, "px")
      .Finite("amp_x_px", amp_x_px, "px")
      .Finite("amp_y_px", amp_y_px, "px")
      .Positive("period_x_frames", period_x_frames, "frames")
      .Positive("period_y_frames", period_y_frames, "frames")
      .Finite("phase_rad", phase_rad, "rad")
      .Finite("rot_amp_rad", rot_amp_rad, "rad")
      .Positive("period_rot_frames", period_rot_frames, "frames")
      .NonNegative("noise_sigma", noise_sigma, "grey levels")
      .AtLeast("occluder_side_px", occluder_side_px, 0);
}

TexturedTargetClip::TexturedTargetClip(const TexturedTargetOptions& options) : opt_(options) {
  const util::Status valid = opt_.Validate();  // test and bench scenes: a programmer error
  FGC_CHECK(valid.ok(), "TexturedTargetOptions: " + valid.message());
  cv::RNG rng(opt_.seed);
  background_ =
      RandomTexture(opt_.image_size, opt_.texture_blur_sigma_px, opt_.texture_contrast, rng);
  const int s = opt_.target_side_px;
  // Target texture with a margin so bicubic samples near its edge are defined.
  target_ =
      RandomTexture(cv::Size(s + 8, s + 8), opt_.texture_blur_sigma_px, opt_.texture_contrast, rng);
  mask_ = cv::Mat::zeros(target_.size(), CV_32F);
  mask_(cv::Rect(4, 4, s, s)).setTo(1.0);
}

double TexturedTargetClip::Angle(int64_t k) const {
  return opt_.rot_amp_rad * std::sin(2 * util::kPi * k / opt_.period_rot_frames);
}

cv::Point2d TexturedTargetClip::TruePoint(int64_t k, cv::Point2d off) const {
  const cv::Point2d c =
      opt_.centre_px +
      cv::Point2d(
          opt_.amp_x_px * std::sin(2 * util::kPi * k / opt_.period_x_frames),
          opt_.amp_y_px * std::sin(2 * util::kPi * k / opt_.period_y_frames + opt_.phase_rad));
  const double a = Angle(k), ca = std::cos(a), sa = std::sin(a);
  return c + cv::Point2d(ca * off.x - sa * off.y, sa * off.x + ca * off.y);
}

bool TexturedTargetClip::Occluded(int64_t k) const {
  return opt_.occluder_side_px > 0 && k >= opt_.occlude_first && k <= opt_.occlude_last;
}

cv::Mat TexturedTargetClip::Render(int64_t k) const {
  // Target pixel (u, v) has centre offset (u - u0, v - u0), u0 = (side + 8 - 1) / 2.
  const double u0 = (target_.cols - 1) / 2.0;
  const cv::Point2d c = TruePoint(k);
  const double a = Angle(k), ca = std::cos(a), sa = std::sin(a);
  cv::Mat m = (cv::Mat_<double>(2, 3) << ca, -sa, c.x - (ca * u0 - sa * u0), sa, ca,
               c.y - (sa * u0 + ca * u0));
  // Warp only into the target's bounding box (the rest is background).
  const double r = (target_.cols + 4) * 0.5 * std::sqrt(2.0);
  cv::Rect box(cvFloor(c.x - r), cvFloor(c.y - r), cvCeil(2 * r) + 1, cvCeil(2 * r) + 1);
  box &= cv::Rect(cv::Point(), opt_.image_size);
  m.at<double>(0, 2) -= box.x;
  m.at<double>(1, 2) -= box.y;
  cv::Mat img = background_.clone();
  if (!box.empty()) {
    cv::Mat tex, cover;
    cv::warpAffine(target_, tex, m, box.size(), cv::INTER_CUBIC, cv::BORDER_CONSTANT, 0);
    cv::warpAffine(mask_, cover, m, box.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    cv::Mat roi = img(box);
    roi = roi.mul(1.0 - cover) + tex.mul(cover);
    roi.copyTo(img(box));
  }
  if (Occluded(k)) {
    const int h = opt_.occluder_side_px / 2;
    cv::Rect occ(cvRound(c.x) - h, cvRound(c.y) - h, opt_.occluder_side_px, opt_.occluder_side_px);
    img(occ & cv::Rect(cv::Point(), opt_.image_size)).setTo(100.0);
  }
  if (opt_.noise_sigma > 0) {
    cv::RNG rng(opt_.seed * 1000003ULL + static_cast<uint64_t>(k) + 1);
    cv::Mat noise(opt_.image_size, CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, opt_.noise_sigma);
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

}  // namespace fgc::vision
