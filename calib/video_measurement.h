#pragma once
// Measured foot displacements from tag tracks (`fgc track` CSV with poses):
// per frame, the foot tag's centre in the body tag group's frame; mean over
// the unloaded and the loaded segment; displacement = body_R_group (loaded -
// unloaded), with its covariance from the frame-to-frame scatter
// (cov_l / n_l + cov_u / n_u) plus a floor.

#include <string>
#include <vector>

#include "fgc/calib/experiment.h"
#include "fgc/util/status.h"

namespace fgc::calib {

struct VideoMeasurementOptions {
  int min_frames = 3;             // frames with both body and foot seen, per segment
  double sigma_floor_mm = 0.005;  // added in quadrature per axis (pose bias, rounding)
  // Tag corner localisation has a bias that stays fixed while the tag is
  // static (it depends on the edges' sub-pixel phase), so averaging frames
  // does not remove it. The covariance of a segment mean is modelled as
  // C (1/n + static_bias_factor), C = frame-to-frame covariance: the static
  // bias is taken as large as one frame's scatter (factor 1).
  double static_bias_factor = 1.0;
  // Bench cases: each segment's frame-to-frame covariance is shrunk towards the
  // pooled covariance of all segments of its video, which counts as this many
  // extra frames (a 3x3 scatter of 6 frames is far too small in its weakest
  // direction, so those cases would get far too much weight). 0 = per segment only.
  double covariance_prior_dof = 20.0;
  double sigma_floor_deg = 0.0005;  // sag cases: rotation floor, added in quadrature per axis
  bool overwrite = false;           // also re-measure cases that already carry a measurement
  // Bench cases: also measure the foot tag's rotation (rotation vector of
  // R_loaded R_unloaded^T, body axes) when the experiment's tags say the foot tag
  // is rigid on the last link (tags.foot_rotation, default true). The rotation
  // floor is sigma_floor_deg.
  bool measure_rotation = true;
  // Bench cases: frames whose foot pose is further than this many robust
  // sigmas (MAD) from the segment median are left out (pose flips); 0 = keep all.
  double outlier_sigmas = 6.0;
  // Body reference: kPerFrame maps each frame's foot through that frame's body
  // pose (robust to a clamp that slips between segments; the body pose noise
  // times the foot's lever arm stays in the result). kPerCase maps every frame
  // of a case through the body pose averaged over both segments (the body must
  // not move within a case; its pose noise is then common to both segments and
  // cancels in the difference). The body's motion between the two segments is
  // reported either way.
  enum class BodyPose { kPerFrame, kPerCase };
  BodyPose body_pose = BodyPose::kPerCase;  // bench tests clamp the body; slip is reported
  util::Status Validate() const;            // names the field, the allowed range and the value
};

// Per case: the body tag's translation between the segments (m, body-tag
// frame), a diagnostic of clamp slip. Filled by MeasureFromTracks when given.
struct VideoMeasurementDiagnostics {
  std::vector<std::string> case_names;
  std::vector<double> body_motion_m;
  std::vector<int> frames_unloaded, frames_loaded;
  // Per-frame rotation scatter of the foot tag (rad, rms per axis over both
  // segments) of the cases with a measured rotation.
  std::vector<double> rotation_noise_rad;
};

// True when some case (bench or sag) has a video: block and no measurement.
bool NeedsVideoMeasurement(const Experiment& experiment);

// Fills measured_displacement_m / measurement_cov_m2 of the bench video cases,
// and measured_pose_change / sigma_translation_m / sigma_rotation_rad of the
// sag video cases: per frame surface_T_body = (camera_T_surface)^-1
// camera_T_body from the two tag groups (vision::ComputeGroupPoses, layouts
// by vision::EstimateGroupLayout, camera = the experiment's camera:), as
// [translation; ZYX roll, pitch, yaw]; loaded mean - reference mean; sigma^2
// per component = sum over segments of var (1/n + static_bias_factor) + floor^2.
// Errors name the tracks file, the case and the frame range (e.g. foot tag
// not seen in enough frames).
util::Status MeasureFromTracks(const VideoMeasurementOptions& options, Experiment* experiment,
                               VideoMeasurementDiagnostics* diagnostics = nullptr);

}  // namespace fgc::calib
