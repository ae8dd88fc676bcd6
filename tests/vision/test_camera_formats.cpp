// Camera files (OpenCV FileStorage, ROS camera_info, Kalibr camchain) and the fisheye lens:
// round trips of each format, detection by content, file:line errors, the same synthetic scene
// tracked with each format of one camera, and a fisheye scene against cv::fisheye and truth.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/calibration.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::vision {
namespace {
namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  fs::path p =
      fs::temp_directory_path() / ("fgc_camfmt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CameraModel Pinhole5() {
  CameraModel c;
  c.width = 320, c.height = 240;
  c.fx = 301.123456789012345, c.fy = 299.87654321, c.cx = 161.25, c.cy = 118.0625;
  c.distortion = {-0.123456789, 0.0456, 1.5e-4, -2.25e-4, 0.0};
  return c;
}

CameraModel Fisheye() {
  CameraModel c;
  c.width = 320, c.height = 240;
  c.fx = 220.5, c.fy = 220.25, c.cx = 159.75, c.cy = 120.125;
  c.lens = LensModel::kFisheye;
  c.distortion = {0.05, -0.012, 0.0031, -0.0007};
  return c;
}

void ExpectSameCamera(const CameraModel& a, const CameraModel& b, const std::string& what) {
  EXPECT_EQ(a.width, b.width) << what;
  EXPECT_EQ(a.height, b.height) << what;
  EXPECT_EQ(a.lens, b.lens) << what;
  EXPECT_NEAR(a.fx, b.fx, 1e-12) << what;
  EXPECT_NEAR(a.fy, b.fy, 1e-12) << what;
  EXPECT_NEAR(a.cx, b.cx, 1e-12) << what;
  EXPECT_NEAR(a.cy, b.cy, 1e-12) << what;
  ASSERT_EQ(a.distortion.size(), b.distortion.size()) << what;
  for (size_t i = 0; i < a.distortion.size(); ++i)
    EXPECT_NEAR(a.distortion[i], b.distortion[i], 1e-12) << what << " coefficient " << i;
}

const CameraFileFormat kFormats[] = {CameraFileFormat::kOpenCv, CameraFileFormat::kRos,
                                     CameraFileFormat::kKalibr};

TEST(CameraFormats, RoundTripEachFormat) {
  const std::string dir = TempDir("roundtrip");
  CameraModel rational = Pinhole5();
  rational.distortion = {-0.2, 0.05, 1e-4, -1e-4, 0.01, 0.002, -0.003, 0.0004};
  struct Case {
    CameraModel camera;
    std::vector<CameraFileFormat> formats;
  };
  const std::vector<Case> cases = {{Pinhole5(), {kFormats[0], kFormats[1], kFormats[2]}},
                                   {Fisheye(), {kFormats[0], kFormats[1], kFormats[2]}},
                                   {rational, {CameraFileFormat::kOpenCv, CameraFileFormat::kRos}}};
  for (const Case& c : cases)
    for (CameraFileFormat f : c.formats) {
      const std::string what = std::string(CameraFileFormatName(f)) + " " +
                               LensModelName(c.camera.lens) + " " +
                               std::to_string(c.camera.distortion.size());
      const std::string path = dir + "/cam.yaml";
      ASSERT_TRUE(SaveCamera(path, c.camera, f).ok()) << what;
      EXPECT_EQ(DetectCameraFileFormat(ReadText(path)), f) << what;
      auto back = LoadCamera(path);
      ASSERT_TRUE(back.ok()) << what << ": " << back.status().message();
      CameraModel expected = c.camera;
      // Kalibr's radtan has no k3: the zero k3 is not written.
      if (f == CameraFileFormat::kKalibr && expected.lens == LensModel::kPinhole)
        expected.distortion.resize(4);
      ExpectSameCamera(*back, expected, what);
      // Written again from what was read: the same text.
      ASSERT_TRUE(SaveCamera(dir + "/again.yaml", *back, f).ok());
      EXPECT_EQ(ReadText(dir + "/again.yaml"), ReadText(path)) << what;
    }
  fs::remove_all(dir);
}

TEST(CameraFormats, FormatIsChosenByContentNotName) {
  const std::string dir = TempDir("detect");
  // A ROS file named .xml, a Kalibr file named .txt, an OpenCV file named .ros.
  ASSERT_TRUE(SaveCamera(dir + "/ros.xml", Fisheye(), CameraFileFormat::kRos).ok());
  ASSERT_TRUE(SaveCamera(dir + "/kalibr.txt", Pinhole5(), CameraFileFormat::kKalibr).ok());
  ASSERT_TRUE(SaveCamera(dir + "/opencv.ros", Fisheye(), CameraFileFormat::kOpenCv).ok());
  auto ros = LoadCamera(dir + "/ros.xml");
  ASSERT_TRUE(ros.ok()) << ros.status().message();
  ExpectSameCamera(*ros, Fisheye(), "ros.xml");
  EXPECT_EQ(ros->name, "camera");
  auto kalibr = LoadCamera(dir + "/kalibr.txt");
  ASSERT_TRUE(kalibr.ok()) << kalibr.status().message();
  EXPECT_EQ(kalibr->name, "/cam0/image_raw");
  auto ocv = LoadCamera(dir + "/opencv.ros");
  ASSERT_TRUE(ocv.ok()) << ocv.status().message();
  ExpectSameCamera(*ocv, Fisheye(), "opencv.ros");
  // A hand-written ROS file as camera_calibration writes it (no quotes, a stereo camera's
  // projection matrix), and a Kalibr camchain with two cameras and its extra keys.
  WriteText(dir + "/left.yaml",
            "image_width: 640\nimage_height: 480\ncamera_name: narrow_stereo/left\n"
            "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [430.2, 0, 311.7, 0, 430.9, 240.1, "
            "0, 0, 1]\ndistortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n"
            "  cols: 5\n  data: [-0.36, 0.11, 0.001, -0.002, 0]\nrectification_matrix:\n"
            "  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\nprojection_matrix:\n"
            "  rows: 3\n  cols: 4\n  data: [400, 0, 300, -32, 0, 400, 240, 0, 0, 0, 1, 0]\n");
  auto left = LoadCamera(dir + "/left.yaml");
  ASSERT_TRUE(left.ok()) << left.status().message();
  EXPECT_EQ(left->name, "narrow_stereo/left");
  EXPECT_DOUBLE_EQ(left->fy, 430.9);
  EXPECT_EQ(left->distortion.size(), 5u);
  WriteText(dir + "/camchain.yaml",
            "cam0:\n  T_cam_imu:\n  - [1, 0, 0, 0]\n  - [0, 1, 0, 0]\n  - [0, 0, 1, 0]\n"
            "  - [0, 0, 0, 1]\n  cam_overlaps: [1]\n  camera_model: pinhole\n"
            "  distortion_coeffs: [-0.28, 0.07, 0.0002, 1.7e-05]\n  distortion_model: radtan\n"
            "  intrinsics: [461.6, 460.3, 366.3, 248.1]\n  resolution: [752, 480]\n"
            "  rostopic: /cam0/image_raw\n  timeshift_cam_imu: 0.0\n"
            "cam1:\n  camera_model: pinhole\n  intrinsics: [1, 1, 1, 1]\n");
  auto chain = LoadCamera(dir + "/camchain.yaml");
  ASSERT_TRUE(chain.ok()) << chain.status().message();
  EXPECT_EQ(chain->width, 752);
  EXPECT_DOUBLE_EQ(chain->cx, 366.3);
  EXPECT_DOUBLE_EQ(chain->distortion[3], 1.7e-05);
  fs::remove_all(dir);
}

TEST(CameraFormats, BadFilesNameFileLineAndKey) {
  const std::string dir = TempDir("bad");
  const std::string ros_head = "image_width: 640\nimage_height: 480\ncamera_name: c\n";
  struct Case {
    std::string text;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {ros_head + "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 2, 0, 1, 2, 0, 0]\n",
       {"bad.yaml:7: camera_matrix.data: expected 9 numbers, got 8"}},
      {ros_head + "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 2, 0, 1, 2, 0, 0, 1]\n"
                  "distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n"
                  "  cols: 3\n  data: [0, 0, 0]\n",
       {"bad.yaml:12: distortion_coefficients.data: expected 5 coefficients"}},
      {ros_head + "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 2, 0, 1, 2, 0, 0, 1]\n"
                  "distortion_model: fov\n",
       {"bad.yaml:8: distortion_model: expected plumb_bob, rational_polynomial or equidistant, "
        "got 'fov'"}},
      {ros_head + "camera_matrx:\n  rows: 3\n",
       {"bad.yaml:4", "camera_matrx", "did you mean camera_matrix?"}},
      {"cam0:\n  camera_model: omni\n", {"bad.yaml:2: cam0.camera_model: expected pinhole"}},
      {"cam0:\n  camera_model: pinhole\n  intrinsics: [400, 400, 320]\n",
       {"bad.yaml:3: cam0.intrinsics: expected"}},
      {"cam0:\n  camera_model: pinhole\n  intrinsics: [400, 400, 320, 240]\n"
       "  resolution: [640, 480]\n  distortion_model: radtan\n"
       "  distortion_coeffs: [0.1, 0.01, 0, 0, 0.001]\n",
       {"bad.yaml:6: cam0.distortion_coeffs: expected"}},
      {"cam0:\n  camera_model: pinhole\n  intrinsics: [400, 400, 320, 240]\n"
       "  resolution: [640, 480]\n  distortion_model: fov\n",
       {"bad.yaml:5: cam0.distortion_model: expected radtan, equidistant or none"}},
      {"camera_name: x\ncamera_matrix: [1, 2\n", {"bad.yaml:", "YAML syntax error"}},
  };
  for (const Case& c : cases) {
    WriteText(dir + "/bad.yaml", c.text);
    auto r = LoadCamera(dir + "/bad.yaml");
    ASSERT_FALSE(r.ok()) << c.text;
    for (const std::string& e : c.expect)
      EXPECT_NE(r.status().message().find(e), std::string::npos)
          << "want '" << e << "' in: " << r.status().message();
  }
  // Formats that cannot hold a camera say so instead of dropping coefficients.
  CameraModel k3 = Pinhole5();
  k3.distortion[4] = 0.01;
  const util::Status kalibr = SaveCamera(dir + "/k.yaml", k3, CameraFileFormat::kKalibr);
  ASSERT_FALSE(kalibr.ok());
  EXPECT_NE(kalibr.message().find("radtan model has k1, k2, p1, p2 only"), std::string::npos)
      << kalibr.message();
  CameraModel thin = Pinhole5();
  thin.distortion.resize(12, 0.001);
  EXPECT_FALSE(SaveCamera(dir + "/r.yaml", thin, CameraFileFormat::kRos).ok());
  CameraModel fisheye5 = Fisheye();
  fisheye5.distortion.push_back(0.1);
  EXPECT_FALSE(fisheye5.Validate().ok());
  fs::remove_all(dir);
}

TEST(CameraFormats, FisheyeMatchesCvFisheye) {
  const CameraModel c = Fisheye();
  std::vector<Eigen::Vector3d> p;
  std::vector<cv::Point3d> obj;
  for (double x : {-0.9, -0.3, 0.0, 0.4, 1.1})
    for (double y : {-0.7, 0.0, 0.2, 0.8}) {
      p.emplace_back(x, y, 1.0);
      obj.emplace_back(x, y, 1.0);
    }
  const std::vector<cv::Point2d> px = c.Project(p);
  std::vector<cv::Point2d> ref;
  cv::fisheye::projectPoints(obj, ref, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K(), c.D());
  const std::vector<cv::Point2d> n = c.Undistort(px);
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(px[i].x, ref[i].x, 1e-12);
    EXPECT_NEAR(px[i].y, ref[i].y, 1e-12);
    EXPECT_NEAR(n[i].x, p[i].x(), 1e-9) << i;
    EXPECT_NEAR(n[i].y, p[i].y(), 1e-9) << i;
  }
  EXPECT_TRUE(c.has_distortion());  // equidistant is not an affine map even with k = 0
  // Pose from exactly projected corners: the true pose, zero reprojection error.
  const Eigen::Isometry3d truth = PoseFromRvecTvec({0.3, -0.4, 0.2}, {0.05, -0.03, 0.25});
  std::array<cv::Point2d, 4> corners;
  for (int k = 0; k < 4; ++k)
    corners[static_cast<size_t>(k)] = c.Project(truth * TagCorner(k, 0.04));
  Eigen::Isometry3d est;
  EXPECT_LT(EstimateTagPose(c, corners, 0.04, &est), 1e-6);
  EXPECT_LT((est.translation() - truth.translation()).norm(), 1e-9);
  EXPECT_LT(Eigen::AngleAxisd(est.rotation().transpose() * truth.rotation()).angle(), 1e-8);
}

// Renders `frames` of two tags with `camera` to a PNG folder; returns the ground truth.
std::vector<TagTruth> RenderScene(const CameraModel& camera, const std::string& video,
                                  const std::string& truth_csv, int frames) {
  SynthScene scene;
  scene.camera = camera;
  for (int f = 0; f < frames; ++f) {
    const double s = 0.01 * f;
    scene.frames.push_back(
        {{0, 0.04, PoseFromRvecTvec({0.2 + s, -0.3, 0.1}, {-0.045, 0.01 + s, 0.30})},
         {1, 0.04, PoseFromRvecTvec({-0.25, 0.35 - s, -0.1}, {0.05, -0.015, 0.32 - s})}});
  }
  SynthVideoOptions o;
  o.progress = false;
  o.render.noise_sigma = 0.5;
  auto sum = WriteSynthVideo(scene, o, video, truth_csv);
  EXPECT_TRUE(sum.ok()) << sum.status().message();
  auto truth = ReadGroundTruthCsv(truth_csv);
  EXPECT_TRUE(truth.ok());
  return truth.ok() ? *truth : std::vector<TagTruth>{};
}

std::vector<TagObservation> Track(const std::string& video, const CameraModel& camera) {
  VideoSourceOptions so;
  so.grey = true;
  auto src = VideoSource::Open(video, so);
  EXPECT_TRUE(src.ok()) << src.status().message();
  TagTrackerOptions opt;
  opt.tag_size_m = 0.04;
  opt.camera = camera;
  opt.prefetch_frames = 0;
  std::vector<TagObservation> rows;
  auto sum = TrackVideo(&*src, opt, &rows);
  EXPECT_TRUE(sum.ok()) << sum.status().message();
  return rows;
}

const TagTruth* FindTruth(const std::vector<TagTruth>& truth, int64_t frame, int id) {
  for (const TagTruth& t : truth)
    if (t.frame == frame && t.id == id) return &t;
  return nullptr;
}

TEST(CameraFormats, EachFormatOfOneCameraTracksTheSamePoses) {
  const std::string dir = TempDir("track");
  CameraModel camera = Pinhole5();
  camera.fx = camera.fy = 300;
  const std::vector<TagTruth> truth = RenderScene(camera, dir + "/frames", dir + "/truth.csv", 2);
  std::vector<std::vector<TagObservation>> runs;
  for (CameraFileFormat f : kFormats) {
    const std::string path = dir + "/cam_" + CameraFileFormatName(f) + ".yaml";
    ASSERT_TRUE(SaveCamera(path, camera, f).ok());
    auto loaded = LoadCamera(path);
    ASSERT_TRUE(loaded.ok()) << loaded.status().message();
    runs.push_back(Track(dir + "/frames", *loaded));
  }
  ASSERT_EQ(runs[0].size(), 4u);
  for (size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (size_t i = 0; i < runs[0].size(); ++i) {
      ASSERT_TRUE(runs[r][i].has_pose);
      EXPECT_LT((runs[r][i].camera_T_tag.matrix() - runs[0][i].camera_T_tag.matrix())
                    .cwiseAbs()
                    .maxCoeff(),
                1e-12)
          << CameraFileFormatName(kFormats[r]) << " row " << i;
    }
  }
  for (const TagObservation& o : runs[0]) {
    const TagTruth* t = FindTruth(truth, o.frame, o.detection.id);
    ASSERT_NE(t, nullptr);
    EXPECT_LT((o.camera_T_tag.translation() - t->camera_T_tag.translation()).norm(), 2e-3);
  }
  fs::remove_all(dir);
}

TEST(CameraFormats, FisheyeSceneTracksTruePoses) {
  const std::string dir = TempDir("fisheye");
  const CameraModel camera = Fisheye();
  const std::vector<TagTruth> truth = RenderScene(camera, dir + "/frames", dir + "/truth.csv", 2);
  ASSERT_TRUE(SaveCamera(dir + "/cam.yaml", camera, CameraFileFormat::kKalibr).ok());
  auto loaded = LoadCamera(dir + "/cam.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  const std::vector<TagObservation> rows = Track(dir + "/frames", *loaded);
  ASSERT_EQ(rows.size(), 4u);
  for (const TagObservation& o : rows) {
    const TagTruth* t = FindTruth(truth, o.frame, o.detection.id);
    ASSERT_NE(t, nullptr);
    ASSERT_TRUE(o.has_pose);
    for (size_t k = 0; k < 4; ++k)
      EXPECT_LT(cv::norm(o.detection.corners_px[k] - t->corners_px[k]), 0.3) << "corner " << k;
    EXPECT_LT(cv::norm(o.detection.centre_px - t->centre_px), 0.3);
    EXPECT_LT(o.reproj_px, 0.3);
    EXPECT_LT((o.camera_T_tag.translation() - t->camera_T_tag.translation()).norm(), 3e-3);
    EXPECT_LT(Eigen::AngleAxisd(o.camera_T_tag.rotation().transpose() * t->camera_T_tag.rotation())
                  .angle(),
              0.05);
  }
  // The same frames seen as a pinhole camera: the corners are the same, the poses are not.
  CameraModel pinhole = camera;
  pinhole.lens = LensModel::kPinhole;
  pinhole.distortion.clear();
  const std::vector<TagObservation> wrong = Track(dir + "/frames", pinhole);
  ASSERT_EQ(wrong.size(), rows.size());
  EXPECT_GT(
      wrong[0].reproj_px +
          (wrong[0].camera_T_tag.translation() - rows[0].camera_T_tag.translation()).norm() * 1e3,
      1.0);
  fs::remove_all(dir);
}

TEST(CameraFormats, FisheyeCalibrationRecoversIntrinsics) {
  CameraModel truth;
  truth.width = 640, truth.height = 480;
  truth.fx = 300, truth.fy = 298, truth.cx = 321.5, truth.cy = 238.5;
  truth.lens = LensModel::kFisheye;
  truth.distortion = {0.04, -0.01, 0.002, 0.0};
  CalibrationBoard board;
  board.tag_cols = 6, board.tag_rows = 5, board.tag_size_m = 0.03, board.tag_spacing = 0.3;
  const double pitch = 0.039;
  SynthRenderOptions ro;
  ro.supersample = 2;
  TagRenderer renderer(truth, board.family, ro);
  AprilTagDetector detector(AprilTagDetectorOptions{});
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  std::vector<int64_t> frames;
  const double tilts[][2] = {{0.0, 0.0}, {0.5, 0.0},  {-0.5, 0.0}, {0.0, 0.5},   {0.0, -0.5},
                             {0.4, 0.4}, {-0.4, 0.3}, {0.3, -0.4}, {-0.3, -0.3}, {0.15, 0.55}};
  int k = 0;
  for (const auto& t : tilts) {
    // Off-centre views too: the edge of a fisheye image is where k1..k4 show.
    const Eigen::Isometry3d camera_T_centre = PoseFromRvecTvec(
        {t[0], t[1], 0.1 * (k % 3 - 1)}, {0.06 * (k % 3 - 1), 0.05 * (k % 2) - 0.025, 0.22});
    Eigen::Isometry3d centre_T_board = Eigen::Isometry3d::Identity();
    centre_T_board.translation() = -Eigen::Vector3d(2.5 * pitch, 2.0 * pitch, 0);
    const cv::Mat view =
        renderer.Render(board.Tags(camera_T_centre * centre_T_board), static_cast<uint64_t>(k));
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> p;
    if (DetectBoard(board, view, &detector, &o, &p) >= 40) {
      obj.push_back(o);
      img.push_back(p);
      frames.push_back(k);
    }
    ++k;
  }
  ASSERT_GE(obj.size(), 8u);
  CameraCalibrationOptions co;
  co.lens = LensModel::kFisheye;
  auto sum = CalibrateFromViews(obj, img, frames, cv::Size(640, 480), co);
  ASSERT_TRUE(sum.ok()) << sum.status().message();
  EXPECT_EQ(sum->camera.lens, LensModel::kFisheye);
  // AprilTag fits straight edges to each quad, and a fisheye bows them: the corners are
  // biased by ~0.1 px, which k2..k4 partly absorb (0.16 px RMS here; a pinhole grid gets 0.05).
  EXPECT_LT(sum->rms_px, 0.3) << sum->BriefReport();
  EXPECT_NEAR(sum->camera.fx, truth.fx, 0.01 * truth.fx);
  EXPECT_NEAR(sum->camera.fy, truth.fy, 0.01 * truth.fy);
  EXPECT_NEAR(sum->camera.cx, truth.cx, 1.5);
  EXPECT_NEAR(sum->camera.cy, truth.cy, 1.5);
  EXPECT_NEAR(sum->camera.distortion[0], truth.distortion[0], 0.01);
  // Saved in each format, it reads back as the same fisheye.
  const std::string dir = TempDir("fisheye_calib");
  for (CameraFileFormat f : kFormats) {
    ASSERT_TRUE(SaveCalibration(dir + "/cam.yaml", *sum, f).ok());
    auto back = LoadCamera(dir + "/cam.yaml");
    ASSERT_TRUE(back.ok()) << back.status().message();
    ExpectSameCamera(*back, sum->camera, CameraFileFormatName(f));
  }
  co.zero_tangent = true;
  EXPECT_FALSE(co.Validate().ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fgc::vision
