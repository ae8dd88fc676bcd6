#include "fgc/vision/point_overlay.h"
#include "fgc/util/options_check.h"

#include <string>

#include <opencv2/imgproc.hpp>

namespace fgc::vision {

cv::Scalar PointColour(int i) {
  static const cv::Scalar kPalette[] = {{0, 255, 255}, {255, 0, 255}, {0, 255, 0},
                                        {255, 128, 0}, {0, 128, 255}, {255, 255, 0}};
  return kPalette[i % 6];
}

util::Status PointOverlayOptions::Validate() const {
  return util::OptionsCheck()
      .AtLeast("trail_frames", trail_frames, 0)
      .IntInRange("marker_radius_px", marker_radius_px, 1, 1000)
      .IntInRange("thickness_px", thickness_px, 1, 100);
}

void DrawPointOverlay(const PointTracks& tracks, int64_t frame, const PointOverlayOptions& options,
                      cv::Mat* bgr) {
  const util::Status valid = options.Validate();  // flags are checked by the CLI first
  FGC_CHECK(valid.ok(), "PointOverlayOptions: " + valid.message());
  if (bgr->channels() == 1) cv::cvtColor(*bgr, *bgr, cv::COLOR_GRAY2BGR);
  if (frame < tracks.first_frame || frame >= tracks.first_frame + tracks.num_frames()) return;
  constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px
  constexpr double kScale = 1 << kShift;
  auto fixed = [&](const PointSample& s) {
    return cv::Point(cvRound(s.x_px * kScale), cvRound(s.y_px * kScale));
  };
  for (int i = 0; i < static_cast<int>(tracks.samples.size()); ++i) {
    const cv::Scalar colour = PointColour(i);
    const int64_t from = std::max(tracks.first_frame, frame - options.trail_frames);
    for (int64_t f = from; f < frame; ++f) {
      const PointSample& a = tracks.at(i, f);
      const PointSample& b = tracks.at(i, f + 1);
      if (a.valid() && b.valid())
        cv::line(*bgr, fixed(a), fixed(b), colour, options.thickness_px, cv::LINE_AA, kShift);
    }
    const PointSample& s = tracks.at(i, frame);
    const std::string name = "pt" + std::to_string(i + 1);
    if (s.valid()) {
      const cv::Point c = fixed(s);
      cv::circle(*bgr, c, options.marker_radius_px << kShift, colour, options.thickness_px,
                 cv::LINE_AA, kShift);
      cv::circle(*bgr, c, 1 << kShift, colour, cv::FILLED, cv::LINE_AA, kShift);
      if (options.labels)
        cv::putText(*bgr, name,
                    cv::Point(cvRound(s.x_px) + options.marker_radius_px + 2,
                              cvRound(s.y_px) - options.marker_radius_px),
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
    } else if (options.labels) {
      // Listed at the bottom left, away from the title bars of legacy clips.
      cv::putText(*bgr, name + " lost", cv::Point(8, bgr->rows - 10 - 18 * i),
                  cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
    }
  }
}

}  // namespace fgc::vision
