// Camera calibration on synthetic views rendered with a known camera: an
// AprilTag grid and a chessboard; the recovered intrinsics must match.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "fgc/vision/calibration.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::vision {
namespace {
namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("fgc_calib_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

CameraModel TrueCamera() {
  CameraModel c;
  c.width = 640, c.height = 480;
  c.fx = 610, c.fy = 605, c.cx = 322.5, c.cy = 236.0;
  c.distortion = {-0.15, 0.06, 0.0, 0.0, 0.0};
  return c;
}

// Views of a board centred in front of the camera at ~0.4 m, tilted in turn
// about x and y (tilts are what make the focal length observable).
std::vector<Eigen::Isometry3d> BoardPoses(const Eigen::Vector3d& board_centre_m) {
  std::vector<Eigen::Isometry3d> poses;
  const double tilts[][2] = {{0.0, 0.0},   {0.45, 0.0},  {-0.45, 0.0}, {0.0, 0.45},  {0.0, -0.45},
                             {0.35, 0.35}, {-0.35, 0.3}, {0.3, -0.35}, {-0.3, -0.3}, {0.15, 0.5}};
  int i = 0;
  for (const auto& t : tilts) {
    Eigen::Isometry3d camera_T_centre =
        PoseFromRvecTvec({t[0], t[1], 0.1 * (i % 3 - 1)},
                         {0.01 * (i % 3 - 1), 0.01 * (i % 2), 0.40 + 0.02 * (i % 4)});
    Eigen::Isometry3d centre_T_board = Eigen::Isometry3d::Identity();
    centre_T_board.translation() = -board_centre_m;
    poses.push_back(camera_T_centre * centre_T_board);
    ++i;
  }
  return poses;
}

TEST(Calibration, BoardFileErrors) {
  std::string dir = TempDir("board");
  std::ofstream(dir + "/grid.yaml")
      << "target_type: aprilgrid\ntagCols: 6\ntagRows: 5\ntagSize: 0.03\ntagSpacing: 0.3\n";
  auto b = LoadBoard(dir + "/grid.yaml");
  ASSERT_TRUE(b.ok()) << b.status().message();
  std::array<Eigen::Vector3d, 4> c;
  ASSERT_TRUE(b->TagCorners(7, &c));  // row 1, col 1: centre at (0.039, 0.039)
  EXPECT_NEAR(c[1].x(), 0.039 + 0.015, 1e-12);
  EXPECT_NEAR(c[1].y(), 0.039 + 0.015, 1e-12);
  EXPECT_FALSE(b->TagCorners(30, &c));
  std::ofstream(dir + "/bad.yaml")
      << "target_type: aprilgrid\ntagCols: 6\ntagSize: 0.03\ntagSpacing: 0.3\n";
  auto bad = LoadBoard(dir + "/bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("tagRows"), std::string::npos) << bad.status().message();
  fs::remove_all(dir);
}

TEST(Calibration, AprilGridRecoversIntrinsics) {
  const CameraModel truth = TrueCamera();
  CalibrationBoard board;
  board.tag_cols = 6, board.tag_rows = 5, board.tag_size_m = 0.03, board.tag_spacing = 0.3;
  const double pitch = 0.039;
  SynthRenderOptions ro;
  ro.supersample = 3;
  TagRenderer renderer(truth, board.family, ro);
  std::string dir = TempDir("grid");
  int k = 0;
  for (const auto& T : BoardPoses({2.5 * pitch, 2.0 * pitch, 0})) {
    char name[64];
    std::snprintf(name, sizeof name, "/view_%02d.png", k);
    cv::imwrite(dir + name, renderer.Render(board.Tags(T), static_cast<uint64_t>(k)));
    ++k;
  }
  VideoSourceOptions so;
  so.grey = true;
  auto src = VideoSource::Open(dir, so);
  ASSERT_TRUE(src.ok());
  CameraCalibrationOptions co;
  co.progress = false;
  auto sum = CalibrateCamera(&*src, board, co);
  ASSERT_TRUE(sum.ok()) << sum.status().message();
  EXPECT_EQ(sum->views.size(), 10u);
  EXPECT_LT(sum->rms_px, 0.1);
  EXPECT_NEAR(sum->camera.fx, truth.fx, 0.005 * truth.fx);
  EXPECT_NEAR(sum->camera.fy, truth.fy, 0.005 * truth.fy);
  EXPECT_NEAR(sum->camera.cx, truth.cx, 1.5);
  EXPECT_NEAR(sum->camera.cy, truth.cy, 1.5);
  EXPECT_NEAR(sum->camera.distortion[0], truth.distortion[0], 0.02);
  // The written file is what LoadCamera (and plain cv::FileStorage) reads.
  ASSERT_TRUE(SaveCalibration(dir + "/camera.yaml", *sum).ok());
  auto cam = LoadCamera(dir + "/camera.yaml");
  ASSERT_TRUE(cam.ok()) << cam.status().message();
  EXPECT_DOUBLE_EQ(cam->fx, sum->camera.fx);
  EXPECT_NEAR(cam->rms_px, sum->rms_px, 1e-12);
  cv::FileStorage fs(dir + "/camera.yaml", cv::FileStorage::READ);
  cv::Mat per;
  fs["per_view_errors"] >> per;
  EXPECT_EQ(per.total(), 10u);
  fs::remove_all(dir);
}

TEST(Calibration, ChessboardRecoversIntrinsics) {
  const CameraModel truth = TrueCamera();
  CalibrationBoard board;
  board.type = CalibrationBoard::Type::kChessboard;
  board.inner_cols = 8, board.inner_rows = 6, board.square_m = 0.02;
  SynthRenderOptions ro;
  ro.supersample = 3;
  TagRenderer renderer(truth, "tag36h11", ro);
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  std::vector<int64_t> frames;
  int k = 0;
  for (const auto& T : BoardPoses({3.5 * 0.02, 2.5 * 0.02, 0})) {
    cv::Mat view = renderer.Render({}, static_cast<uint64_t>(k), {board.ChessboardPattern(T)});
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> p;
    ASSERT_EQ(DetectBoard(board, view, nullptr, &o, &p), 48) << "view " << k;
    obj.push_back(o);
    img.push_back(p);
    frames.push_back(k++);
  }
  CameraCalibrationOptions co;
  auto sum = CalibrateFromViews(obj, img, frames, cv::Size(640, 480), co);
  ASSERT_TRUE(sum.ok()) << sum.status().message();
  EXPECT_LT(sum->rms_px, 0.1);
  EXPECT_NEAR(sum->camera.fx, truth.fx, 0.005 * truth.fx);
  EXPECT_NEAR(sum->camera.fy, truth.fy, 0.005 * truth.fy);
  EXPECT_NEAR(sum->camera.cx, truth.cx, 1.5);
  EXPECT_NEAR(sum->camera.cy, truth.cy, 1.5);
}

// The bundled calibration film of the CLI examples (scene `board:` key): every
// view shows the whole board, and calibrate-camera recovers the intrinsics
// written in the scene file (fx 830, fy 828, cx 482, cy 268, k1 -0.12, k2 0.05).
TEST(Calibration, BundledBoardSceneRecoversItsCamera) {
  auto scene = LoadSynthScene(std::string(FGC_TEST_DATA_DIR) + "/scenes/board_views.yaml");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->frames.size(), 12u);
  for (const auto& f : scene->frames) EXPECT_EQ(f.size(), 36u);
  const std::string dir = TempDir("board_scene");
  SynthVideoOptions vo;
  vo.progress = false;
  vo.render.supersample = 3;
  auto synth = WriteSynthVideo(*scene, vo, dir + "/views", dir + "/truth.csv");
  ASSERT_TRUE(synth.ok()) << synth.status().message();
  EXPECT_EQ(synth->tags_out_of_view, 0);
  auto board = LoadBoard(std::string(FGC_TEST_DATA_DIR) + "/scenes/board_6x6_24mm.yaml");
  ASSERT_TRUE(board.ok()) << board.status().message();
  VideoSourceOptions so;
  so.grey = true;
  auto src = VideoSource::Open(dir + "/views", so);
  ASSERT_TRUE(src.ok()) << src.status().message();
  CameraCalibrationOptions co;
  co.progress = false;
  auto sum = CalibrateCamera(&*src, *board, co);
  ASSERT_TRUE(sum.ok()) << sum.status().message();
  EXPECT_EQ(sum->views.size(), 12u);
  EXPECT_LT(sum->rms_px, 0.1);
  EXPECT_NEAR(sum->camera.fx, 830.0, 0.003 * 830.0);
  EXPECT_NEAR(sum->camera.fy, 828.0, 0.003 * 828.0);
  EXPECT_NEAR(sum->camera.cx, 482.0, 1.0);
  EXPECT_NEAR(sum->camera.cy, 268.0, 1.0);
  EXPECT_NEAR(sum->camera.distortion[0], -0.12, 0.01);
  EXPECT_NEAR(sum->camera.distortion[1], 0.05, 0.02);
  fs::remove_all(dir);
}

// A scene's board must be an aprilgrid file, and frames must match its views.
TEST(Calibration, BoardSceneErrors) {
  const std::string dir = TempDir("board_scene_err");
  std::ofstream(dir + "/b.yaml")
      << "target_type: aprilgrid\ntagCols: 3\ntagRows: 3\ntagSize: 0.02\n"
         "tagSpacing: 0.3\n";
  std::ofstream(dir + "/s.yaml") << "camera: {width: 320, height: 240, hfov_deg: 60}\nframes: 5\n"
                                    "board: {file: b.yaml, views: 4}\n";
  auto s = LoadSynthScene(dir + "/s.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("frames must equal board.views"), std::string::npos)
      << s.status().message();
  std::ofstream(dir + "/s2.yaml") << "camera: {width: 320, height: 240, hfov_deg: 60}\n"
                                     "board: {file: missing.yaml}\n";
  auto s2 = LoadSynthScene(dir + "/s2.yaml");
  ASSERT_FALSE(s2.ok());
  EXPECT_NE(s2.status().message().find("missing.yaml"), std::string::npos) << s2.status().message();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fgc::vision
