#include "fgc/vision/camera.h"

#include <cmath>
#include <filesystem>

#include <opencv2/calib3d.hpp>

#include "fgc/util/atomic_file.h"
#include "fgc/util/input_file.h"
#include "fgc/util/units.h"
#include "fgc/util/yaml_keys.h"

namespace fgc::vision {

cv::Mat CameraModel::D() const {
  if (distortion.empty()) return cv::Mat::zeros(1, 5, CV_64F);
  cv::Mat d(1, static_cast<int>(distortion.size()), CV_64F);
  for (size_t i = 0; i < distortion.size(); ++i)
    d.at<double>(0, static_cast<int>(i)) = distortion[i];
  return d;
}

bool CameraModel::has_distortion() const {
  for (double d : distortion)
    if (d != 0) return true;
  return false;
}

util::Status CameraModel::Validate(const std::string& source) const {
  if (width <= 0 || height <= 0)
    return util::InvalidArgument(source + ": image_width/image_height must be > 0");
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(cx) || !std::isfinite(cy))
    return util::InvalidArgument(source + ": camera_matrix needs fx > 0, fy > 0 and finite cx, cy");
  const size_t n = distortion.size();
  if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
    return util::InvalidArgument(
        source + ": distortion_coefficients must have 4, 5, 8, 12 or 14 values, got " +
        std::to_string(n));
  for (double d : distortion)
    if (!std::isfinite(d))
      return util::InvalidArgument(source + ": distortion coefficient is not finite");
  return util::Status::Ok();
}

cv::Point2d CameraModel::Project(const Eigen::Vector3d& p) const {
  return Project(std::vector<Eigen::Vector3d>{p})[0];
}

std::vector<cv::Point2d> CameraModel::Project(const std::vector<Eigen::Vector3d>& p) const {
  std::vector<cv::Point3d> obj;
  obj.reserve(p.size());
  for (const auto& q : p) obj.emplace_back(q.x(), q.y(), q.z());
  std::vector<cv::Point2d> px;
  if (obj.empty()) return px;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K(), D(), px);
  return px;
}

std::vector<cv::Point2d> CameraModel::Undistort(const std::vector<cv::Point2d>& px) const {
  std::vector<cv::Point2d> out;
  if (px.empty()) return out;
  if (!has_distortion()) {
    out.reserve(px.size());
    for (const auto& p : px) out.emplace_back((p.x - cx) / fx, (p.y - cy) / fy);
    return out;
  }
  cv::undistortPoints(
      px, out, K(), D(), cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  return out;
}

CameraModel CameraModel::FromFov(int width, int height, double hfov_deg) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * hfov_deg * util::kRadPerDeg);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

util::Expected<CameraModel> LoadCamera(const std::string& path) {
  // OpenCV reads the file itself: check it first (not a regular file, over 16 MiB).
  FGC_RETURN_IF_ERROR(
      util::CheckYamlFile(path, "a camera file (YAML)", path + ": no such camera file"));
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ))
      return util::InvalidArgument(path + ": not a YAML/XML file OpenCV FileStorage can read");
  } catch (const cv::Exception& e) {
    return util::InvalidArgument(path + ": cannot parse camera file: " + e.msg);
  }
  CameraModel c;
  cv::Mat K, D;
  try {
    // The keys this file format has, plus those OpenCV's calibration sample and fgc
    // calibrate-camera (SaveCalibration) write beside them (read past, not used).
    static const std::vector<std::string> kKeys = {"image_width",
                                                   "image_height",
                                                   "camera_matrix",
                                                   "distortion_coefficients",
                                                   "rms",
                                                   "calibration_time",
                                                   "nr_of_frames",
                                                   "nframes",
                                                   "flags",
                                                   "fisheye_model",
                                                   "avg_reprojection_error",
                                                   "per_view_reprojection_errors",
                                                   "extrinsic_parameters",
                                                   "image_points",
                                                   "grid_points",
                                                   "board_width",
                                                   "board_height",
                                                   "square_size"};
    static const std::vector<std::string> kAllKeys = [] {
      std::vector<std::string> k = kKeys;
      for (const char* fgc_key :
           {"std_fx_px", "std_fy_px", "std_cx_px", "std_cy_px", "per_view_errors", "view_frames"})
        k.push_back(fgc_key);
      return k;
    }();
    const cv::FileNode root = fs.root();
    for (cv::FileNodeIterator it = root.begin(); it != root.end(); ++it) {
      const std::string k = (*it).name();
      const std::string m = util::UnknownKeyMessage(k, kAllKeys);
      if (!m.empty()) return util::InvalidArgument(path + ": " + k + ": " + m);
    }
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> D;
    if (fs["image_width"].empty() || fs["image_height"].empty())
      return util::InvalidArgument(path + ": missing key 'image_width' or 'image_height'");
    c.width = static_cast<int>(fs["image_width"]);
    c.height = static_cast<int>(fs["image_height"]);
    if (!fs["rms"].empty()) c.rms_px = static_cast<double>(fs["rms"]);
  } catch (const cv::Exception& e) {
    return util::InvalidArgument(path + ": bad camera file: " + e.msg);
  }
  if (K.empty() || K.rows != 3 || K.cols != 3)
    return util::InvalidArgument(path + ": key 'camera_matrix': expected a 3x3 matrix");
  K.convertTo(K, CV_64F);
  c.fx = K.at<double>(0, 0);
  c.fy = K.at<double>(1, 1);
  c.cx = K.at<double>(0, 2);
  c.cy = K.at<double>(1, 2);
  if (!D.empty()) {
    D.convertTo(D, CV_64F);
    D = D.reshape(1, 1);
    for (int i = 0; i < D.cols; ++i) c.distortion.push_back(D.at<double>(0, i));
  }
  util::Status s = c.Validate(path);
  FGC_RETURN_IF_ERROR(s);
  return c;
}

util::Status SaveCamera(const std::string& path, const CameraModel& camera) {
  util::Status s = camera.Validate(path);
  FGC_RETURN_IF_ERROR(s);
  // FileStorage picks the format from the name, so write YAML to memory and
  // store it atomically.
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << camera.width << "image_height" << camera.height;
  fs << "camera_matrix" << cv::Mat(camera.K());
  fs << "distortion_coefficients" << camera.D();
  if (camera.rms_px >= 0) fs << "rms" << camera.rms_px;
  std::string text = fs.releaseAndGetString();
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(path, text));
  return util::Status::Ok();
}

}  // namespace fgc::vision
