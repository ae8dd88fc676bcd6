#pragma once
// Planar measurement without intrinsics (as the paper did): a scale factor in
// mm per pixel, from two picked points a known length apart (the paper: 490 mm
// = 1733 px) or from the known size of a tag seen roughly head-on. Valid only
// for motion in a plane parallel to the image at the calibrated distance.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fgc/util/status.h"
#include "fgc/vision/apriltag_tracker.h"

namespace fgc::vision {

struct PlanarScale {
  double mm_per_px = 0;
  double length_px = 0;  // the measured pixel length the scale comes from
  double length_mm = 0;  // the known length
  int samples = 0;       // tag edges averaged (tag method) or 1 (two points)
  double spread_px = 0;  // std dev of the tag's edge lengths (tag method; perspective shows here)
  std::string method;    // "points" or "tag"
};

// InvalidArgument when the points coincide or the length is not > 0.
util::Expected<PlanarScale> ScaleFromPoints(const cv::Point2d& a_px, const cv::Point2d& b_px,
                                            double length_mm);
// Mean black-square edge length of tag `tag_id` over all its observations.
util::Expected<PlanarScale> ScaleFromTag(const std::vector<TagObservation>& rows, int tag_id,
                                         double tag_size_mm);

// Planar displacements: per row x_mm, y_mm = centre * scale and dx_mm, dy_mm
// relative to the tag's first observation. CSV columns: frame, time_s, tag_id,
// x_mm, y_mm, dx_mm, dy_mm. Atomic.
util::Status WritePlanarTracksCsv(const std::string& path, const std::vector<TagObservation>& rows,
                                  const PlanarScale& scale);

}  // namespace fgc::vision
