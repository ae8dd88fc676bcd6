#pragma once
// Camera with a lens model (pinhole with OpenCV's distortion, or fisheye), and its files.
//
// Lens models:
//   pinhole: OpenCV's model, distortion k1,k2,p1,p2[,k3[,k4,k5,k6[,s1..s4[,tx,ty]]]]
//            (cv::projectPoints / cv::undistortPoints; ROS plumb_bob / rational_polynomial,
//            Kalibr pinhole-radtan).
//   fisheye: equidistant (Kannala-Brandt) r = f * theta_d, theta_d = theta (1 + k1 theta^2 +
//            k2 theta^4 + k3 theta^6 + k4 theta^8), 4 coefficients (cv::fisheye; ROS
//            equidistant, Kalibr pinhole-equidistant).
//
// Files, told apart by their content (never by their name), format in docs/vision.md#camera-files:
//   opencv: cv::FileStorage YAML (starts with "%YAML:1.0") or XML, as written by
//           `fgc calibrate-camera`:
//     image_width: 1920
//     image_height: 1080
//     camera_matrix: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [fx,0,cx, 0,fy,cy, 0,0,1]}
//     distortion_coefficients: !!opencv-matrix {rows: 1, cols: 5, dt: d, data: [k1,k2,p1,p2,k3]}
//     fisheye_model: 1   # optional (OpenCV's calibration sample), 1 = fisheye
//     rms: 0.12          # optional, reprojection RMS of the calibration [px]
//   ros:    sensor_msgs/CameraInfo YAML (camera_calibration_parsers): image_width,
//           image_height, camera_name, camera_matrix {rows, cols, data}, distortion_model,
//           distortion_coefficients, rectification_matrix, projection_matrix.
//   kalibr: camchain YAML: cam0 {camera_model: pinhole, intrinsics [fu, fv, pu, pv],
//           distortion_model radtan | equidistant, distortion_coeffs, resolution [w, h]}.
// Pixel coordinates follow OpenCV: the centre of pixel (i, j) is at x = i, y = j (ROS and
// Kalibr use the same convention, so no half-pixel shift is applied between the formats).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "fgc/util/status.h"

namespace fgc::vision {

enum class LensModel { kPinhole, kFisheye };
const char* LensModelName(LensModel model);  // "pinhole", "fisheye"
util::Expected<LensModel> ParseLensModel(const std::string& name);

struct CameraModel {
  int width = 0, height = 0;              // image size [px]
  double fx = 0, fy = 0, cx = 0, cy = 0;  // [px]
  LensModel lens = LensModel::kPinhole;
  // pinhole: OpenCV order k1,k2,p1,p2[,k3[,k4,k5,k6[...]]]; fisheye: k1..k4; empty = none.
  std::vector<double> distortion;
  double rms_px = -1;  // calibration RMS if known, else -1 (opencv files only)
  std::string name;    // ROS camera_name / Kalibr rostopic when read from one; may be empty

  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  // Distortion as a 1xN CV_64F row (zeros, 1x5 pinhole or 1x4 fisheye, when none).
  cv::Mat D() const;
  // Whether pixels are not an affine map of normalised coordinates: a non-zero pinhole
  // coefficient, or any fisheye lens (its equidistant projection is non-linear even with
  // k1..k4 = 0).
  bool has_distortion() const;
  // Checks sizes and values; InvalidArgument naming `source` otherwise.
  util::Status Validate(const std::string& source = "camera") const;

  // Projects a point given in the camera frame [m] (z > 0) to pixels, with distortion.
  cv::Point2d Project(const Eigen::Vector3d& p_camera_m) const;
  std::vector<cv::Point2d> Project(const std::vector<Eigen::Vector3d>& p_camera_m) const;
  // Points of an object frame seen at (rvec, tvec) (cv::projectPoints' arguments) to pixels,
  // by the lens model.
  std::vector<cv::Point2d> ProjectPoints(const std::vector<cv::Point3d>& p_object_m,
                                         const cv::Mat& rvec, const cv::Mat& tvec) const;
  // Pixel -> normalised undistorted image coordinates (x/z, y/z); iterative,
  // converged to ~1e-10 for the distortions of real lenses.
  std::vector<cv::Point2d> Undistort(const std::vector<cv::Point2d>& px) const;

  // Image points and intrinsics for OpenCV's pinhole solvers (solvePnP, solvePnPRefineLM),
  // which know only the pinhole model: a pinhole camera passes its pixels, K() and D()
  // unchanged; a fisheye camera passes its points undistorted and mapped back through K()
  // (ideal pinhole pixels, so the solver's cost stays in pixel units near the centre) with
  // no distortion. Reprojection errors are then measured with ProjectPoints.
  struct PnpInput {
    std::vector<cv::Point2d> points_px;
    cv::Mat K, D;
  };
  PnpInput ForPnp(const std::vector<cv::Point2d>& px) const;

  // Convenience: a camera with horizontal field of view hfov_deg, principal
  // point at the image centre, square pixels, no distortion.
  static CameraModel FromFov(int width, int height, double hfov_deg);
};

enum class CameraFileFormat { kOpenCv, kRos, kKalibr };
const char* CameraFileFormatName(CameraFileFormat format);  // "opencv", "ros", "kalibr"
util::Expected<CameraFileFormat> ParseCameraFileFormat(const std::string& name);
// The format of a camera file's text: OpenCV when it starts (after blanks) with OpenCV's
// "%YAML:" header or '<' (XML); otherwise, when it parses as YAML, Kalibr for a top-level
// cam0, ROS for any of camera_name, distortion_model, rectification_matrix,
// projection_matrix; OpenCV for anything else (whose reader then names what is wrong).
CameraFileFormat DetectCameraFileFormat(const std::string& text);

// Reads any of the three formats (DetectCameraFileFormat). ROS and Kalibr errors are
// "file:line: key: expected ..., got ...".
util::Expected<CameraModel> LoadCamera(const std::string& path);
// Writes atomically (never a partial file). opencv: adds `rms` when rms_px >= 0 and
// fisheye_model: 1 for a fisheye. ros and kalibr cannot hold every pinhole distortion:
// ros takes 0, 4, 5 (plumb_bob) or 8 (rational_polynomial) coefficients, kalibr radtan
// k1, k2, p1, p2 only (k3 = 0); other cameras are an InvalidArgument naming the format.
util::Status SaveCamera(const std::string& path, const CameraModel& camera,
                        CameraFileFormat format = CameraFileFormat::kOpenCv);
// The file's text (SaveCamera without the file).
util::Expected<std::string> CameraFileText(const CameraModel& camera, CameraFileFormat format,
                                           const std::string& source = "camera");

}  // namespace fgc::vision
