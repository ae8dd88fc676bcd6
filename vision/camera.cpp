#include "fgc/vision/camera.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>

#include <opencv2/calib3d.hpp>

#include "fgc/util/atomic_file.h"
#include "fgc/util/input_file.h"
#include "fgc/util/units.h"
#include "fgc/util/yaml_keys.h"
#include "fgc/util/yaml_reader.h"

namespace fgc::vision {

const char* LensModelName(LensModel model) {
  return model == LensModel::kFisheye ? "fisheye" : "pinhole";
}

util::Expected<LensModel> ParseLensModel(const std::string& name) {
  if (name == "pinhole") return LensModel::kPinhole;
  if (name == "fisheye") return LensModel::kFisheye;
  return util::InvalidArgument("lens model: expected pinhole or fisheye, got '" + name + "'");
}

const char* CameraFileFormatName(CameraFileFormat format) {
  switch (format) {
    case CameraFileFormat::kRos:
      return "ros";
    case CameraFileFormat::kKalibr:
      return "kalibr";
    case CameraFileFormat::kOpenCv:
      break;
  }
  return "opencv";
}

util::Expected<CameraFileFormat> ParseCameraFileFormat(const std::string& name) {
  if (name == "opencv") return CameraFileFormat::kOpenCv;
  if (name == "ros") return CameraFileFormat::kRos;
  if (name == "kalibr") return CameraFileFormat::kKalibr;
  return util::InvalidArgument("camera file format: expected ros, kalibr or opencv, got '" + name +
                               "'");
}

cv::Mat CameraModel::D() const {
  if (distortion.empty()) return cv::Mat::zeros(1, lens == LensModel::kFisheye ? 4 : 5, CV_64F);
  cv::Mat d(1, static_cast<int>(distortion.size()), CV_64F);
  for (size_t i = 0; i < distortion.size(); ++i)
    d.at<double>(0, static_cast<int>(i)) = distortion[i];
  return d;
}

bool CameraModel::has_distortion() const {
  if (lens == LensModel::kFisheye) return true;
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
  if (lens == LensModel::kFisheye && !(n == 0 || n == 4))
    return util::InvalidArgument(
        source + ": a fisheye (equidistant) lens has 4 distortion coefficients k1..k4, got " +
        std::to_string(n));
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
  if (lens == LensModel::kFisheye)
    cv::fisheye::projectPoints(obj, px, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K(), D());
  else
    cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K(), D(), px);
  return px;
}

std::vector<cv::Point2d> CameraModel::ProjectPoints(const std::vector<cv::Point3d>& obj,
                                                    const cv::Mat& rvec,
                                                    const cv::Mat& tvec) const {
  std::vector<cv::Point2d> px;
  if (obj.empty()) return px;
  if (lens == LensModel::kFisheye)
    cv::fisheye::projectPoints(obj, px, rvec, tvec, K(), D());
  else
    cv::projectPoints(obj, rvec, tvec, K(), D(), px);
  return px;
}

CameraModel::PnpInput CameraModel::ForPnp(const std::vector<cv::Point2d>& px) const {
  PnpInput in;
  in.K = cv::Mat(K());
  if (lens == LensModel::kPinhole) {
    in.points_px = px;
    in.D = D();
    return in;
  }
  in.points_px = Undistort(px);
  for (cv::Point2d& p : in.points_px) p = {fx * p.x + cx, fy * p.y + cy};
  in.D = cv::Mat::zeros(1, 5, CV_64F);
  return in;
}

std::vector<cv::Point2d> CameraModel::Undistort(const std::vector<cv::Point2d>& px) const {
  std::vector<cv::Point2d> out;
  if (px.empty()) return out;
  if (!has_distortion()) {
    out.reserve(px.size());
    for (const auto& p : px) out.emplace_back((p.x - cx) / fx, (p.y - cy) / fy);
    return out;
  }
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14);
  if (lens == LensModel::kFisheye)
    cv::fisheye::undistortPoints(px, out, K(), D(), cv::noArray(), cv::noArray(), criteria);
  else
    cv::undistortPoints(px, out, K(), D(), cv::noArray(), cv::noArray(), criteria);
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

namespace {

util::Expected<CameraModel> LoadOpenCvCamera(const std::string& path) {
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
    // OpenCV's calibration sample writes fisheye_model: 0 | 1.
    if (!fs["fisheye_model"].empty() && static_cast<int>(fs["fisheye_model"]) != 0)
      c.lens = LensModel::kFisheye;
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

using util::NumberSpec;
using util::YamlReader;

// A ROS matrix {rows, cols, data}: `rows` x `cols` (cols 0: any, for the distortion row).
util::Expected<std::vector<double>> RosMatrix(const YamlReader& m, int rows, int cols) {
  FGC_RETURN_IF_ERROR(m.RequireKeys({"rows", "cols", "data"}, "a matrix {rows, cols, data}"));
  FGC_ASSIGN_OR_RETURN(const int r, m.Int("rows", NumberSpec::Integer(rows, rows)));
  FGC_ASSIGN_OR_RETURN(const int c, cols > 0 ? m.Int("cols", NumberSpec::Integer(cols, cols))
                                             : m.Int("cols", NumberSpec::Integer(0, 14)));
  FGC_ASSIGN_OR_RETURN(const YamlReader data, m.Required("data"));
  if (!data.IsSequence())
    return data.ErrorExpected("a list of " + std::to_string(r * c) + " numbers");
  return data.AsDoubles(static_cast<std::size_t>(r * c));
}

util::Expected<CameraModel> ParseRosCamera(const YamlReader& root) {
  FGC_RETURN_IF_ERROR(root.RequireKeys(
      {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
       "distortion_coefficients", "rectification_matrix", "projection_matrix"},
      "a ROS camera_info map"));
  CameraModel c;
  const NumberSpec size = NumberSpec::Integer(1, 1 << 20);
  FGC_ASSIGN_OR_RETURN(c.width, root.Int("image_width", size));
  FGC_ASSIGN_OR_RETURN(c.height, root.Int("image_height", size));
  FGC_ASSIGN_OR_RETURN(c.name, root.StringOr("camera_name", ""));
  FGC_ASSIGN_OR_RETURN(const YamlReader km, root.Required("camera_matrix"));
  FGC_ASSIGN_OR_RETURN(const std::vector<double> k, RosMatrix(km, 3, 3));
  if (k[1] != 0 || k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1)
    return km["data"].ErrorExpected("[fx, 0, cx, 0, fy, cy, 0, 0, 1] (no skew)");
  if (!(k[0] > 0) || !(k[4] > 0)) return km["data"].ErrorExpected("fx > 0 and fy > 0");
  c.fx = k[0], c.cx = k[2], c.fy = k[4], c.cy = k[5];
  FGC_ASSIGN_OR_RETURN(const std::string model, root.StringOr("distortion_model", "plumb_bob"));
  if (model == "equidistant") c.lens = LensModel::kFisheye;
  if (const YamlReader d = root["distortion_coefficients"]; d.IsDefined()) {
    FGC_ASSIGN_OR_RETURN(c.distortion, RosMatrix(d, 1, 0));
    const size_t n = c.distortion.size();
    const bool ok = model == "plumb_bob"             ? (n == 0 || n == 4 || n == 5)
                    : model == "rational_polynomial" ? n == 8
                    : model == "equidistant"         ? (n == 0 || n == 4)
                                                     : true;
    if (!ok)
      return d["data"].ErrorExpected(model == "plumb_bob" ? "5 coefficients k1, k2, p1, p2, k3"
                                     : model == "rational_polynomial"
                                         ? "8 coefficients k1, k2, p1, p2, k3, k4, k5, k6"
                                         : "4 coefficients k1, k2, k3, k4");
  }
  if (model != "plumb_bob" && model != "rational_polynomial" && model != "equidistant")
    return root["distortion_model"].ErrorExpected("plumb_bob, rational_polynomial or equidistant");
  // A monocular camera's R is the identity and P its (rectified) K: shape-checked only.
  for (const auto& [key, cols] : {std::pair<const char*, int>{"rectification_matrix", 3},
                                  std::pair<const char*, int>{"projection_matrix", 4}}) {
    if (const YamlReader m = root[key]; m.IsDefined()) {
      const util::Expected<std::vector<double>> shaped = RosMatrix(m, 3, cols);
      if (!shaped.ok()) return shaped.status();
    }
  }
  return c;
}

util::Expected<CameraModel> ParseKalibrCamera(const YamlReader& root) {
  // A camchain has cam0, cam1, ...: the first camera is read.
  std::vector<std::string> cams;
  for (int i = 0; i < 16; ++i) cams.push_back("cam" + std::to_string(i));
  FGC_RETURN_IF_ERROR(root.RequireKeys(cams, "a Kalibr camchain map {cam0: ...}"));
  FGC_ASSIGN_OR_RETURN(const YamlReader cam, root.Required("cam0"));
  FGC_RETURN_IF_ERROR(cam.RequireKeys(
      {"camera_model", "intrinsics", "distortion_model", "distortion_coeffs", "resolution",
       "rostopic", "cam_overlaps", "T_cam_imu", "T_cn_cnm1", "timeshift_cam_imu"},
      "a Kalibr camera map"));
  CameraModel c;
  FGC_ASSIGN_OR_RETURN(const std::string model, cam.String("camera_model"));
  if (model != "pinhole")
    return cam["camera_model"].ErrorExpected("pinhole (omni, ds and eucm are not supported)");
  FGC_ASSIGN_OR_RETURN(const std::vector<double> in, cam.Doubles("intrinsics", 4));
  if (!(in[0] > 0) || !(in[1] > 0))
    return cam["intrinsics"].ErrorExpected("[fu, fv, pu, pv] with fu > 0 and fv > 0");
  c.fx = in[0], c.fy = in[1], c.cx = in[2], c.cy = in[3];
  FGC_ASSIGN_OR_RETURN(const std::vector<double> res,
                       cam.Doubles("resolution", 2, NumberSpec::Integer(1, 1 << 20)));
  c.width = static_cast<int>(res[0]), c.height = static_cast<int>(res[1]);
  FGC_ASSIGN_OR_RETURN(const std::string dist, cam.String("distortion_model"));
  std::size_t n = 4;
  if (dist == "equidistant")
    c.lens = LensModel::kFisheye;
  else if (dist == "none")
    n = 0;
  else if (dist != "radtan")
    return cam["distortion_model"].ErrorExpected(
        "radtan, equidistant or none (fov is not supported)");
  if (n > 0 || cam.Has("distortion_coeffs")) {
    FGC_ASSIGN_OR_RETURN(c.distortion, cam.Doubles("distortion_coeffs", n));
  }
  FGC_ASSIGN_OR_RETURN(c.name, cam.StringOr("rostopic", ""));
  return c;
}

// The shortest text that reads back as the same double; an exponent gets a '.' in its mantissa
// ("1.0e-05"), which YAML 1.1 readers (PyYAML, used by ROS tools) need to see a float.
std::string Num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  const size_t e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

std::string List(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v[i]);
  return s + "]";
}

std::string RosMatrixText(const std::string& key, int rows, int cols,
                          const std::vector<double>& data) {
  return key + ":\n  rows: " + std::to_string(rows) + "\n  cols: " + std::to_string(cols) +
         "\n  data: " + List(data) + "\n";
}

// ROS and Kalibr names are YAML scalars: quoted, so any text reads back as itself.
std::string Quoted(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') q += '\\';
    q += ch;
  }
  return q + "\"";
}

util::Expected<std::string> RosText(const CameraModel& c, const std::string& source) {
  std::vector<double> d = c.distortion;
  std::string model = "plumb_bob";
  if (c.lens == LensModel::kFisheye) {
    model = "equidistant";
    if (d.empty()) d.assign(4, 0.0);
  } else if (d.size() == 8) {
    model = "rational_polynomial";
  } else if (d.size() <= 5) {
    d.resize(5, 0.0);  // plumb_bob always has k3
  } else {
    return util::InvalidArgument(source + ": a ROS camera_info holds 5 (plumb_bob) or 8 " +
                                 "(rational_polynomial) pinhole coefficients, not " +
                                 std::to_string(c.distortion.size()));
  }
  std::string t = "image_width: " + std::to_string(c.width) +
                  "\nimage_height: " + std::to_string(c.height) +
                  "\ncamera_name: " + Quoted(c.name.empty() ? "camera" : c.name) + "\n";
  t += RosMatrixText("camera_matrix", 3, 3, {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1});
  t += "distortion_model: " + model + "\n";
  t += RosMatrixText("distortion_coefficients", 1, static_cast<int>(d.size()), d);
  t += RosMatrixText("rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  t += RosMatrixText("projection_matrix", 3, 4, {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0});
  return t;
}

util::Expected<std::string> KalibrText(const CameraModel& c, const std::string& source) {
  std::vector<double> d = c.distortion;
  if (d.empty()) d.assign(4, 0.0);
  if (c.lens == LensModel::kPinhole) {
    for (size_t i = 4; i < d.size(); ++i)
      if (d[i] != 0)
        return util::InvalidArgument(source +
                                     ": Kalibr's radtan model has k1, k2, p1, p2 only; "
                                     "distortion coefficient " +
                                     std::to_string(i + 1) + " is " + Num(d[i]) + ", not 0");
    d.resize(4);
  }
  std::string t = "cam0:\n  camera_model: pinhole\n";
  t += "  intrinsics: " + List({c.fx, c.fy, c.cx, c.cy}) + "\n";
  t += std::string("  distortion_model: ") +
       (c.lens == LensModel::kFisheye ? "equidistant" : "radtan") + "\n";
  t += "  distortion_coeffs: " + List(d) + "\n";
  t += "  resolution: [" + std::to_string(c.width) + ", " + std::to_string(c.height) + "]\n";
  t += "  rostopic: " + Quoted(c.name.empty() ? "/cam0/image_raw" : c.name) + "\n";
  t += "  cam_overlaps: []\n";
  return t;
}

std::string OpenCvText(const CameraModel& camera) {
  // FileStorage picks the format from the name, so write YAML to memory.
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << camera.width << "image_height" << camera.height;
  fs << "camera_matrix" << cv::Mat(camera.K());
  fs << "distortion_coefficients" << camera.D();
  if (camera.lens == LensModel::kFisheye) fs << "fisheye_model" << 1;
  if (camera.rms_px >= 0) fs << "rms" << camera.rms_px;
  return fs.releaseAndGetString();
}

}  // namespace

namespace {

// OpenCV's own signatures: its YAML 1.0 header (not valid YAML 1.2) and XML.
bool HasOpenCvSignature(const std::string& text) {
  size_t i = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;  // UTF-8 byte order mark
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  return text.compare(i, 6, "%YAML:") == 0 || text.compare(i, 1, "<") == 0;
}

CameraFileFormat FormatOfYaml(const YamlReader& root) {
  if (!root.IsMap()) return CameraFileFormat::kOpenCv;
  if (root.Has("cam0")) return CameraFileFormat::kKalibr;
  for (const char* key :
       {"camera_name", "distortion_model", "rectification_matrix", "projection_matrix"})
    if (root.Has(key)) return CameraFileFormat::kRos;
  return CameraFileFormat::kOpenCv;
}

}  // namespace

CameraFileFormat DetectCameraFileFormat(const std::string& text) {
  if (HasOpenCvSignature(text)) return CameraFileFormat::kOpenCv;
  util::Expected<YamlReader> root = YamlReader::Parse(text, "camera");
  return root.ok() ? FormatOfYaml(*root) : CameraFileFormat::kOpenCv;
}

util::Expected<CameraModel> LoadCamera(const std::string& path) {
  FGC_ASSIGN_OR_RETURN(const std::string text, util::ReadYamlFile(path, "a camera file (YAML)",
                                                                  path + ": no such camera file"));
  if (HasOpenCvSignature(text)) return LoadOpenCvCamera(path);
  // Without OpenCV's signature cv::FileStorage cannot read the file either: a YAML syntax
  // error is reported by the YAML reader, with its line.
  FGC_ASSIGN_OR_RETURN(const YamlReader root, YamlReader::Parse(text, path));
  const CameraFileFormat format = FormatOfYaml(root);
  if (format == CameraFileFormat::kOpenCv) return LoadOpenCvCamera(path);
  util::Expected<CameraModel> c =
      format == CameraFileFormat::kRos ? ParseRosCamera(root) : ParseKalibrCamera(root);
  if (!c.ok()) return c;
  FGC_RETURN_IF_ERROR(c->Validate(path));
  return c;
}

util::Expected<std::string> CameraFileText(const CameraModel& camera, CameraFileFormat format,
                                           const std::string& source) {
  FGC_RETURN_IF_ERROR(camera.Validate(source));
  switch (format) {
    case CameraFileFormat::kRos:
      return RosText(camera, source);
    case CameraFileFormat::kKalibr:
      return KalibrText(camera, source);
    case CameraFileFormat::kOpenCv:
      break;
  }
  return OpenCvText(camera);
}

util::Status SaveCamera(const std::string& path, const CameraModel& camera,
                        CameraFileFormat format) {
  FGC_ASSIGN_OR_RETURN(const std::string text, CameraFileText(camera, format, path));
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(path, text));
  return util::Status::Ok();
}

}  // namespace fgc::vision
