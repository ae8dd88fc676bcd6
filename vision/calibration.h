#pragma once
// Camera calibration (intrinsics + distortion) from views of a planar board:
// a Kalibr-style AprilTag grid or a chessboard, solved with cv::calibrateCamera (pinhole)
// or cv::fisheye::calibrate (fisheye). The AprilGrid is our own layout, not Kalibr's printed
// target (no black corner squares between the tags; docs/vision.md#kalibr-boards).
//
// Board file (YAML, Kalibr's keys; lengths in metres as in Kalibr):
//   target_type: aprilgrid      # or checkerboard
//   tagCols: 6                  # aprilgrid: tags per row
//   tagRows: 6                  #            tag rows
//   tagSize: 0.030              #            black-square edge [m]
//   tagSpacing: 0.3             #            gap between tags / tagSize
//   startId: 0                  #            optional, id of the first tag (default 0)
//   family: tag36h11            #            optional (default tag36h11)
//   targetCols: 9               # checkerboard: inner corners per row
//   targetRows: 6               #               inner corner rows
//   rowSpacingMeters: 0.025     #               square edge [m]
//   colSpacingMeters: 0.025
// AprilGrid board frame: origin at the centre of the first tag, x along a row
// (increasing column), y along a column (increasing row), tags upright in the
// board's frame (their own x, y parallel to the board's); tag id = startId +
// row * tagCols + col; centre of tag (row, col) at ((1 + tagSpacing) tagSize
// * (col, row)). Chessboard: origin at the first inner corner OpenCV reports.

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "fgc/util/status.h"
#include "fgc/vision/apriltag_detector.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/synth.h"
#include "fgc/vision/video_source.h"

namespace fgc::vision {

struct CalibrationBoard {
  enum class Type { kAprilGrid, kChessboard };
  Type type = Type::kAprilGrid;
  // AprilGrid
  int tag_cols = 6, tag_rows = 6;
  double tag_size_m = 0.03;
  double tag_spacing = 0.3;  // ratio
  int start_id = 0;
  std::string family = "tag36h11";
  // Chessboard
  int inner_cols = 9, inner_rows = 6;
  double square_m = 0.025;

  util::Status Validate(const std::string& source = "board") const;
  // AprilGrid: board-frame corners (AprilTag order) of tag `id`; false if not on the board.
  bool TagCorners(int id, std::array<Eigen::Vector3d, 4>* corners) const;
  // Chessboard: board-frame inner corners in OpenCV's order (row by row).
  std::vector<Eigen::Vector3d> ChessboardCorners() const;
  // For the renderer: the board as tags (camera_T_board composed with each
  // tag's board pose) or as a chessboard pattern with a one-square white margin.
  std::vector<TagPlacement> Tags(const Eigen::Isometry3d& camera_T_board) const;
  PatternPlacement ChessboardPattern(const Eigen::Isometry3d& camera_T_board) const;
};

util::Expected<CalibrationBoard> LoadBoard(const std::string& path);

struct CameraCalibrationOptions {
  int frame_step = 1;            // use every n-th frame of the input
  int max_views = 60;            // keep at most this many views (evenly spread)
  int min_points_per_view = 16;  // views with fewer board points are skipped
  // pinhole: cv::calibrateCamera (OpenCV's distortion); fisheye: cv::fisheye::calibrate
  // (equidistant k1..k4, no skew; no standard deviations: std_* are 0).
  LensModel lens = LensModel::kPinhole;
  bool fix_k3 = true;                // pinhole: k1, k2, p1, p2 only (k3 = 0): stabler on few views
  bool zero_tangent = false;         // pinhole: fix p1 = p2 = 0
  bool fix_aspect_ratio = false;     // pinhole: fix fx/fy
  AprilTagDetectorOptions detector;  // family is taken from the board
  bool progress = true;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct CalibrationView {
  int64_t frame = 0;
  int points = 0;
  double rms_px = 0;  // reprojection RMS of this view after calibration
};

struct CameraCalibrationSummary {
  CameraModel camera;
  double rms_px = 0;  // overall reprojection RMS (cv::calibrateCamera)
  std::vector<CalibrationView> views;
  int64_t frames_read = 0, frames_without_board = 0;
  // Standard deviations of fx, fy, cx, cy [px] from cv::calibrateCamera.
  double std_fx = 0, std_fy = 0, std_cx = 0, std_cy = 0;
  std::string BriefReport() const;
};

// Board points found in one grey image (object points in the board frame [m]).
int DetectBoard(const CalibrationBoard& board, const cv::Mat& grey,
                const AprilTagDetector* detector, std::vector<cv::Point3f>* object_points,
                std::vector<cv::Point2f>* image_points);

// Calibrates from the frames of a video / image folder.
util::Expected<CameraCalibrationSummary> CalibrateCamera(VideoSource* source,
                                                         const CalibrationBoard& board,
                                                         const CameraCalibrationOptions& options);
// Calibrates from already collected views.
util::Expected<CameraCalibrationSummary> CalibrateFromViews(
    const std::vector<std::vector<cv::Point3f>>& object_points,
    const std::vector<std::vector<cv::Point2f>>& image_points, const std::vector<int64_t>& frames,
    cv::Size image_size, const CameraCalibrationOptions& options);

// Writes the camera YAML (LoadCamera reads it). opencv: cv::FileStorage keys
// camera_matrix, distortion_coefficients, image_width, image_height, rms (fisheye_model: 1 for a
// fisheye) plus per-view errors (per_view_errors, view_frames) and the intrinsics' std devs.
// ros / kalibr: the camera alone in that format (SaveCamera; they have no key for the rest).
util::Status SaveCalibration(const std::string& path, const CameraCalibrationSummary& summary,
                             CameraFileFormat format = CameraFileFormat::kOpenCv);

}  // namespace fgc::vision
