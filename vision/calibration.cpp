#include "fgc/vision/calibration.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "fgc/util/atomic_file.h"
#include "fgc/util/input_file.h"
#include "fgc/util/options_check.h"
#include "fgc/util/progress.h"
#include "fgc/util/yaml_reader.h"
#include "fgc/vision/apriltag_detector.h"

namespace fgc::vision {

util::Status CalibrationBoard::Validate(const std::string& source) const {
  if (type == Type::kAprilGrid) {
    if (tag_cols < 1 || tag_rows < 1 || tag_cols * tag_rows < 4)
      return util::InvalidArgument(source + ": tagCols x tagRows must be >= 4 tags");
    if (!(tag_size_m > 0)) return util::InvalidArgument(source + ": tagSize must be > 0 (metres)");
    if (!(tag_spacing > 0))
      return util::InvalidArgument(source + ": tagSpacing must be > 0 (ratio of tagSize)");
    if (!IsSupportedTagFamily(family))
      return util::InvalidArgument(source + ": unknown family '" + family + "'");
    if (start_id < 0 || start_id + tag_cols * tag_rows > TagFamilySize(family))
      return util::InvalidArgument(
          source + ": ids startId..startId+tagCols*tagRows-1 exceed the family " + family);
  } else {
    if (inner_cols < 2 || inner_rows < 2)
      return util::InvalidArgument(source + ": targetCols/targetRows must be >= 2");
    if (!(square_m > 0))
      return util::InvalidArgument(source + ": square spacing must be > 0 (metres)");
  }
  return util::Status::Ok();
}

bool CalibrationBoard::TagCorners(int id, std::array<Eigen::Vector3d, 4>* corners) const {
  const int i = id - start_id;
  if (i < 0 || i >= tag_cols * tag_rows) return false;
  const double pitch = tag_size_m * (1 + tag_spacing);
  const Eigen::Vector3d c((i % tag_cols) * pitch, (i / tag_cols) * pitch, 0);
  for (int k = 0; k < 4; ++k) (*corners)[static_cast<size_t>(k)] = c + TagCorner(k, tag_size_m);
  return true;
}

std::vector<Eigen::Vector3d> CalibrationBoard::ChessboardCorners() const {
  std::vector<Eigen::Vector3d> v;
  for (int r = 0; r < inner_rows; ++r)
    for (int c = 0; c < inner_cols; ++c) v.emplace_back(c * square_m, r * square_m, 0);
  return v;
}

std::vector<TagPlacement> CalibrationBoard::Tags(const Eigen::Isometry3d& camera_T_board) const {
  std::vector<TagPlacement> tags;
  const double pitch = tag_size_m * (1 + tag_spacing);
  for (int i = 0; i < tag_cols * tag_rows; ++i) {
    Eigen::Isometry3d board_T_tag = Eigen::Isometry3d::Identity();
    board_T_tag.translation() = Eigen::Vector3d((i % tag_cols) * pitch, (i / tag_cols) * pitch, 0);
    tags.push_back({start_id + i, tag_size_m, camera_T_board * board_T_tag});
  }
  return tags;
}

PatternPlacement CalibrationBoard::ChessboardPattern(
    const Eigen::Isometry3d& camera_T_board) const {
  // (inner + 1) squares per side plus a one-square white margin; bitmap pixel = square.
  const int w = inner_cols + 3, h = inner_rows + 3;
  cv::Mat bm(h, w, CV_8UC1, cv::Scalar(255));
  for (int r = 1; r < h - 1; ++r)
    for (int c = 1; c < w - 1; ++c) bm.at<uint8_t>(r, c) = ((r + c) % 2 == 0) ? 0 : 255;
  PatternPlacement p;
  p.bitmap = bm;
  p.cell_m = square_m;
  // Inner corner (0, 0) is the bitmap's grid point (2, 2); the bitmap is centred
  // on the pattern origin, so shift it to put that corner at the board origin.
  Eigen::Isometry3d board_T_pattern = Eigen::Isometry3d::Identity();
  board_T_pattern.translation() =
      Eigen::Vector3d((0.5 * w - 2) * square_m, (0.5 * h - 2) * square_m, 0);
  p.camera_T_pattern = camera_T_board * board_T_pattern;
  return p;
}

util::Expected<CalibrationBoard> LoadBoard(const std::string& path) {
  using util::NumberSpec;
  FGC_ASSIGN_OR_RETURN(
      const util::YamlReader n,
      util::YamlReader::ReadFile(path, "a board file (YAML)", path + ": no such board file"));
  FGC_RETURN_IF_ERROR(n.RequireMap("a map with target_type"));
  FGC_ASSIGN_OR_RETURN(const std::string type, n.String("target_type"));
  CalibrationBoard b;
  const NumberSpec count = NumberSpec::AnyInteger();
  if (type == "aprilgrid") {
    // Kalibr's keys for the type, plus startId / family (AprilGrid extensions).
    FGC_RETURN_IF_ERROR(n.CheckKeys(
        {"target_type", "tagCols", "tagRows", "tagSize", "tagSpacing", "startId", "family"}));
    b.type = CalibrationBoard::Type::kAprilGrid;
    FGC_ASSIGN_OR_RETURN(b.tag_cols, n.Int("tagCols", count));
    FGC_ASSIGN_OR_RETURN(b.tag_rows, n.Int("tagRows", count));
    FGC_ASSIGN_OR_RETURN(b.tag_size_m, n.Double("tagSize"));
    FGC_ASSIGN_OR_RETURN(b.tag_spacing, n.Double("tagSpacing"));
    FGC_ASSIGN_OR_RETURN(b.start_id, n.IntOr("startId", b.start_id, count));
    FGC_ASSIGN_OR_RETURN(b.family, n.StringOr("family", b.family));
  } else if (type == "checkerboard" || type == "chessboard") {
    FGC_RETURN_IF_ERROR(n.CheckKeys(
        {"target_type", "targetCols", "targetRows", "rowSpacingMeters", "colSpacingMeters"}));
    b.type = CalibrationBoard::Type::kChessboard;
    FGC_ASSIGN_OR_RETURN(b.inner_cols, n.Int("targetCols", count));
    FGC_ASSIGN_OR_RETURN(b.inner_rows, n.Int("targetRows", count));
    FGC_ASSIGN_OR_RETURN(b.square_m, n.Double("rowSpacingMeters"));
    FGC_ASSIGN_OR_RETURN(const double col_m, n.DoubleOr("colSpacingMeters", b.square_m));
    if (std::abs(col_m - b.square_m) > 1e-12)
      return n["colSpacingMeters"].Error(
          "rowSpacingMeters and colSpacingMeters must be equal (square chessboard)");
  } else {
    return n["target_type"].ErrorExpected("aprilgrid or checkerboard");
  }
  FGC_RETURN_IF_ERROR(b.Validate(path));
  return b;
}

int DetectBoard(const CalibrationBoard& board, const cv::Mat& grey,
                const AprilTagDetector* detector, std::vector<cv::Point3f>* obj,
                std::vector<cv::Point2f>* img) {
  obj->clear();
  img->clear();
  if (board.type == CalibrationBoard::Type::kAprilGrid) {
    for (const TagDetection& d : detector->Detect(grey)) {
      std::array<Eigen::Vector3d, 4> c;
      if (!board.TagCorners(d.id, &c)) continue;
      for (int k = 0; k < 4; ++k) {
        obj->emplace_back(static_cast<float>(c[static_cast<size_t>(k)].x()),
                          static_cast<float>(c[static_cast<size_t>(k)].y()), 0.f);
        img->emplace_back(static_cast<float>(d.corners_px[static_cast<size_t>(k)].x),
                          static_cast<float>(d.corners_px[static_cast<size_t>(k)].y));
      }
    }
  } else {
    std::vector<cv::Point2f> corners;
    const cv::Size pattern(board.inner_cols, board.inner_rows);
    if (!cv::findChessboardCorners(grey, pattern, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
      return 0;
    cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 1e-4));
    std::vector<Eigen::Vector3d> o = board.ChessboardCorners();
    for (size_t i = 0; i < corners.size(); ++i) {
      obj->emplace_back(static_cast<float>(o[i].x()), static_cast<float>(o[i].y()), 0.f);
      img->push_back(corners[i]);
    }
  }
  return static_cast<int>(img->size());
}

util::Status CameraCalibrationOptions::Validate() const {
  return util::OptionsCheck()
      .AtLeast("frame_step", frame_step, 1)
      .AtLeast("max_views", max_views, 3)  // the fewest views a calibration accepts
      .AtLeast("min_points_per_view", min_points_per_view, 4)
      .That(lens == LensModel::kPinhole || (!zero_tangent && !fix_aspect_ratio), "lens",
            "pinhole with zero_tangent or fix_aspect_ratio (a fisheye has neither)", "fisheye")
      .Nested("detector", detector.Validate());
}

namespace {

// cv::fisheye::calibrate has no standard deviations and no per-view errors: the errors are
// measured here by reprojecting each view, and the overall RMS is over all points (as
// cv::calibrateCamera's).
util::Expected<CameraCalibrationSummary> CalibrateFisheye(
    const std::vector<std::vector<cv::Point3f>>& object_points,
    const std::vector<std::vector<cv::Point2f>>& image_points, const std::vector<int64_t>& frames,
    cv::Size image_size) {
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F), D = cv::Mat::zeros(1, 4, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::fisheye::calibrate(
        object_points, image_points, image_size, K, D, rvecs, tvecs,
        cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
  } catch (const cv::Exception& e) {
    return util::Status(util::StatusCode::kNoConvergence,
                        "cv::fisheye::calibrate failed: " + e.msg);
  }
  CameraCalibrationSummary sum;
  CameraModel& c = sum.camera;
  c.lens = LensModel::kFisheye;
  c.width = image_size.width;
  c.height = image_size.height;
  c.fx = K.at<double>(0, 0);
  c.fy = K.at<double>(1, 1);
  c.cx = K.at<double>(0, 2);
  c.cy = K.at<double>(1, 2);
  D = D.reshape(1, 1);
  for (int i = 0; i < D.cols; ++i) c.distortion.push_back(D.at<double>(0, i));
  double ss_all = 0;
  size_t n_all = 0;
  for (size_t i = 0; i < object_points.size(); ++i) {
    std::vector<cv::Point3d> obj(object_points[i].begin(), object_points[i].end());
    const std::vector<cv::Point2d> proj = c.ProjectPoints(obj, rvecs[i], tvecs[i]);
    double ss = 0;
    for (size_t k = 0; k < proj.size(); ++k) {
      const cv::Point2d d = proj[k] - cv::Point2d(image_points[i][k]);
      ss += d.dot(d);
    }
    ss_all += ss;
    n_all += proj.size();
    sum.views.push_back({frames[i], static_cast<int>(obj.size()),
                         std::sqrt(ss / static_cast<double>(std::max<size_t>(1, proj.size())))});
  }
  sum.rms_px = std::sqrt(ss_all / static_cast<double>(std::max<size_t>(1, n_all)));
  c.rms_px = sum.rms_px;
  return sum;
}

}  // namespace

util::Expected<CameraCalibrationSummary> CalibrateFromViews(
    const std::vector<std::vector<cv::Point3f>>& object_points,
    const std::vector<std::vector<cv::Point2f>>& image_points, const std::vector<int64_t>& frames,
    cv::Size image_size, const CameraCalibrationOptions& options) {
  FGC_RETURN_IF_ERROR(options.Validate());
  if (object_points.size() < 3)
    return util::InvalidArgument("calibration needs >= 3 views with the board, got " +
                                 std::to_string(object_points.size()));
  if (options.lens == LensModel::kFisheye)
    return CalibrateFisheye(object_points, image_points, frames, image_size);
  int flags = 0;
  if (options.fix_k3) flags |= cv::CALIB_FIX_K3;
  if (options.zero_tangent) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (options.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F), D, std_intr, std_extr, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  CameraCalibrationSummary sum;
  try {
    sum.rms_px = cv::calibrateCamera(
        object_points, image_points, image_size, K, D, rvecs, tvecs, std_intr, std_extr, per_view,
        flags, cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  } catch (const cv::Exception& e) {
    return util::Status(util::StatusCode::kNoConvergence, "cv::calibrateCamera failed: " + e.msg);
  }
  sum.camera.width = image_size.width;
  sum.camera.height = image_size.height;
  sum.camera.fx = K.at<double>(0, 0);
  sum.camera.fy = K.at<double>(1, 1);
  sum.camera.cx = K.at<double>(0, 2);
  sum.camera.cy = K.at<double>(1, 2);
  D = D.reshape(1, 1);
  for (int i = 0; i < D.cols; ++i) sum.camera.distortion.push_back(D.at<double>(0, i));
  sum.camera.rms_px = sum.rms_px;
  sum.std_fx = std_intr.at<double>(0);
  sum.std_fy = std_intr.at<double>(1);
  sum.std_cx = std_intr.at<double>(2);
  sum.std_cy = std_intr.at<double>(3);
  for (size_t i = 0; i < object_points.size(); ++i)
    sum.views.push_back({frames[i], static_cast<int>(object_points[i].size()),
                         per_view.at<double>(static_cast<int>(i))});
  return sum;
}

util::Expected<CameraCalibrationSummary> CalibrateCamera(VideoSource* source,
                                                         const CalibrationBoard& board,
                                                         const CameraCalibrationOptions& options) {
  FGC_RETURN_IF_ERROR(board.Validate());
  FGC_RETURN_IF_ERROR(options.Validate());
  util::Status s;
  AprilTagDetectorOptions dopt = options.detector;
  dopt.family = board.family;
  AprilTagDetector detector(dopt);
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  std::vector<int64_t> frames;
  Frame f;
  cv::Mat grey;
  util::Progress bar("calibrate-camera", static_cast<size_t>(source->range_frame_count()));
  if (!options.progress) bar.set_enabled(false);
  int64_t read = 0, without = 0;
  while (true) {
    s = source->Read(&f);
    if (s.code() == util::StatusCode::kNotFound) break;
    if (!s.ok()) return s;
    bar.Update(static_cast<size_t>(++read));
    if ((read - 1) % options.frame_step != 0) continue;
    ConvertToGrey(f.image, &grey);
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> p;
    if (DetectBoard(board, grey, &detector, &o, &p) < options.min_points_per_view) {
      ++without;
      continue;
    }
    obj.push_back(o);
    img.push_back(p);
    frames.push_back(f.index);
  }
  bar.Finish();
  // Evenly thin to max_views.
  if (options.max_views > 0 && static_cast<int>(obj.size()) > options.max_views) {
    std::vector<std::vector<cv::Point3f>> o2;
    std::vector<std::vector<cv::Point2f>> i2;
    std::vector<int64_t> f2;
    for (int k = 0; k < options.max_views; ++k) {
      const size_t j = static_cast<size_t>(
          std::llround(double(k) * double(obj.size() - 1) / (options.max_views - 1)));
      o2.push_back(obj[j]);
      i2.push_back(img[j]);
      f2.push_back(frames[j]);
    }
    obj.swap(o2);
    img.swap(i2);
    frames.swap(f2);
  }
  if (obj.size() < 3)
    return util::InvalidArgument(
        source->path() + ": the board was found in only " + std::to_string(obj.size()) + " of " +
        std::to_string(read) +
        " frames (need >= 3 with >= " + std::to_string(options.min_points_per_view) + " points)");
  auto sum =
      CalibrateFromViews(obj, img, frames, cv::Size(source->width(), source->height()), options);
  if (!sum.ok()) return sum;
  sum->frames_read = read;
  sum->frames_without_board = without;
  return sum;
}

std::string CameraCalibrationSummary::BriefReport() const {
  std::ostringstream os;
  os << "calibrate-camera: " << views.size() << " views, rms " << rms_px << " px, fx " << camera.fx
     << " +- " << std_fx << ", fy " << camera.fy << " +- " << std_fy << ", cx " << camera.cx
     << " +- " << std_cx << ", cy " << camera.cy << " +- " << std_cy << " px";
  return os.str();
}

util::Status SaveCalibration(const std::string& path, const CameraCalibrationSummary& summary,
                             CameraFileFormat format) {
  if (format != CameraFileFormat::kOpenCv) return SaveCamera(path, summary.camera, format);
  FGC_RETURN_IF_ERROR(summary.camera.Validate(path));
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << summary.camera.width << "image_height" << summary.camera.height;
  fs << "camera_matrix" << cv::Mat(summary.camera.K());
  fs << "distortion_coefficients" << summary.camera.D();
  if (summary.camera.lens == LensModel::kFisheye) fs << "fisheye_model" << 1;
  fs << "rms" << summary.rms_px;
  fs << "std_fx_px" << summary.std_fx << "std_fy_px" << summary.std_fy << "std_cx_px"
     << summary.std_cx << "std_cy_px" << summary.std_cy;
  cv::Mat per(1, static_cast<int>(summary.views.size()), CV_64F),
      fr(1, static_cast<int>(summary.views.size()), CV_32S);
  for (size_t i = 0; i < summary.views.size(); ++i) {
    per.at<double>(0, static_cast<int>(i)) = summary.views[i].rms_px;
    fr.at<int>(0, static_cast<int>(i)) = static_cast<int>(summary.views[i].frame);
  }
  fs << "per_view_errors" << per << "view_frames" << fr;
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(path, fs.releaseAndGetString()));
  return util::Status::Ok();
}

}  // namespace fgc::vision
