#pragma once
// Measured foot displacements from tag tracks (`fgc track` CSV with poses):
// per frame, the foot tag's centre in the body tag group's frame; mean over
// the unloaded and the loaded segment; displacement = body_R_group (loaded -
// unloaded), with its covariance from the frame-to-frame scatter
// (cov_l / n_l + cov_u / n_u) plus a floor.

#include <string>

#include "calib/experiment.h"
#include "model/util/status.h"

namespace fgc::calib {

struct VideoMeasurementOptions {
  int min_frames = 3;          // frames with both body and foot seen, per segment
  double sigma_floor_mm = 0.005;  // added in quadrature per axis (pose bias, rounding)
  bool overwrite = false;      // also re-measure cases that already carry a measurement
};

// True when some case has a video: block and no measurement.
bool NeedsVideoMeasurement(const Experiment& experiment);

// Fills measured_displacement_m / measurement_cov_m2 of the video cases.
// Errors name the tracks file, the case and the frame range (e.g. foot tag
// not seen in enough frames).
util::Status MeasureFromTracks(const VideoMeasurementOptions& options, Experiment* experiment);

}  // namespace fgc::calib
