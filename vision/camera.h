#pragma once
// Pinhole camera with OpenCV's distortion model, and its YAML file.
//
// File format (cv::FileStorage YAML, as written by `fgc calibrate-camera`):
//   image_width: 1920
//   image_height: 1080
//   camera_matrix: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [fx,0,cx, 0,fy,cy, 0,0,1]}
//   distortion_coefficients: !!opencv-matrix {rows: 1, cols: 5, dt: d, data: [k1,k2,p1,p2,k3]}
//   rms: 0.12          # optional, reprojection RMS of the calibration [px]
// Pixel coordinates follow OpenCV: the centre of pixel (i, j) is at x = i, y = j.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "fgc/util/status.h"

namespace fgc::vision {

struct CameraModel {
  int width = 0, height = 0;              // image size [px]
  double fx = 0, fy = 0, cx = 0, cy = 0;  // [px]
  std::vector<double> distortion;         // OpenCV order k1,k2,p1,p2[,k3[,k4,k5,k6]]; empty = none
  double rms_px = -1;                     // calibration RMS if known, else -1

  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  // Distortion as a 1xN CV_64F row (1x5 zeros when none).
  cv::Mat D() const;
  bool has_distortion() const;
  // Checks sizes and values; InvalidArgument naming `source` otherwise.
  util::Status Validate(const std::string& source = "camera") const;

  // Projects a point given in the camera frame [m] (z > 0) to pixels, with distortion.
  cv::Point2d Project(const Eigen::Vector3d& p_camera_m) const;
  std::vector<cv::Point2d> Project(const std::vector<Eigen::Vector3d>& p_camera_m) const;
  // Pixel -> normalised undistorted image coordinates (x/z, y/z); iterative,
  // converged to ~1e-10 for the distortions of real lenses.
  std::vector<cv::Point2d> Undistort(const std::vector<cv::Point2d>& px) const;

  // Convenience: a camera with horizontal field of view hfov_deg, principal
  // point at the image centre, square pixels, no distortion.
  static CameraModel FromFov(int width, int height, double hfov_deg);
};

util::Expected<CameraModel> LoadCamera(const std::string& path);
// Writes atomically (never a partial file); adds `rms` when rms_px >= 0.
util::Status SaveCamera(const std::string& path, const CameraModel& camera);

}  // namespace fgc::vision
