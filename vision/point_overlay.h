#pragma once
// Overlay of markerless point tracks on the video frames: a marker at each
// tracked point, its recent path, and a label (state shown when lost).

#include <cstdint>

#include <opencv2/core.hpp>

#include "fgc/util/status.h"
#include "fgc/vision/point_tracker.h"

namespace fgc::vision {

struct PointOverlayOptions {
  // Length of the drawn path behind each point [frames].
  int trail_frames = 24;
  // Radius of the circle drawn around each point [px].
  int marker_radius_px = 7;
  // Line thickness [px].
  int thickness_px = 1;
  // Write "ptN" beside each point (and "ptN lost" where it is lost).
  bool labels = true;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

// Draws the points of `frame` (0-based index in the video) and their path over
// the previous trail_frames frames onto *bgr (CV_8UC3; a grey image is
// converted). Frames outside the tracked range draw nothing.
void DrawPointOverlay(const PointTracks& tracks, int64_t frame, const PointOverlayOptions& options,
                      cv::Mat* bgr);

// Colour of point i (BGR), the same in every frame.
cv::Scalar PointColour(int i);

}  // namespace fgc::vision
