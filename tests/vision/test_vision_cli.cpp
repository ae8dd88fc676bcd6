// The vision CLI end to end: fgc synth -> fgc track (with camera and a group)
// -> CSV columns as the issue specifies; fgc scale; usage and runtime errors
// (exit codes 2 and 1, no output file left behind).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../cli_runner.h"
#include "fgc/util/csv.h"
#include "fgc/vision/camera.h"

namespace fgc::vision {
namespace {
namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("fgc_vcli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// Runs the CLI; returns the exit code, stdout+stderr in *out.
int RunFgc(const std::string& args, std::string* out) {
  const cli_test::CliResult c = cli_test::Run(args);
  *out = c.all();
  return c.code;
}

std::string FirstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(VisionCli, SynthThenTrackWithCameraAndGroup) {
  std::string dir = TempDir("track");
  std::ofstream(dir + "/scene.yaml")
      << R"(camera: {width: 640, height: 480, fx: 560, fy: 560, cx: 319.5, cy: 239.5}
fps: 30
frames: 8
tags:
  - {id: 0, size_mm: 30, pose: {t_mm: [-50, 0, 300], r_rad: [0.2, 0, 0]}}
  - {id: 1, size_mm: 30, pose: {t_mm: [0, 0, 300], r_rad: [0.2, 0, 0]}}
  - id: 5
    size_mm: 30
    keyframes:
      - {frame: 0, t_mm: [60, 30, 300]}
      - {frame: 7, t_mm: [60, 37, 300]}
)";
  std::string out;
  ASSERT_EQ(RunFgc("synth --scene " + dir + "/scene.yaml --out " + dir + "/clip.avi", &out), 0)
      << out;
  ASSERT_TRUE(fs::exists(dir + "/clip.avi"));
  ASSERT_TRUE(fs::exists(dir + "/clip_truth.csv"));

  CameraModel cam;
  cam.width = 640, cam.height = 480, cam.fx = cam.fy = 560, cam.cx = 319.5, cam.cy = 239.5;
  ASSERT_TRUE(SaveCamera(dir + "/camera.yaml", cam).ok());
  ASSERT_EQ(RunFgc("track " + dir + "/clip.avi --family tag36h11 --tag-size-mm 30 --camera " + dir +
                       "/camera.yaml --out " + dir + "/tracks.csv --group body=0,1",
                   &out),
            0)
      << out;
  EXPECT_EQ(FirstLine(dir + "/tracks.csv"),
            "frame,time_s,tag_id,cx_px,cy_px,c0x_px,c0y_px,c1x_px,c1y_px,c2x_px,c2y_px,c3x_px,c3y_"
            "px,margin,"
            "tx_mm,ty_mm,tz_mm,rx_rad,ry_rad,rz_rad,reproj_px");
  auto tracks = util::ReadCsv(dir + "/tracks.csv");
  ASSERT_TRUE(tracks.ok());
  EXPECT_EQ(tracks->rows.size(), 24u);
  auto groups = util::ReadCsv(dir + "/tracks_groups.csv");
  ASSERT_TRUE(groups.ok()) << groups.status().message();
  // 8 group poses + 8 relative poses of tag 5; tag 5 moves +7 mm in y
  // (camera y = body y here: the body is tilted only about x by 0.2 rad, so
  // body y = cos(0.2) * 7 mm = 6.86 mm and body z = -sin(0.2) * 7 = -1.39 mm).
  EXPECT_EQ(groups->rows.size(), 16u);
  const int kind = *groups->Require("kind"), ty = *groups->Require("ty_mm");
  std::vector<double> y;
  for (size_t i = 0; i < groups->rows.size(); ++i)
    if (groups->rows[i][static_cast<size_t>(kind)] == "group_T_tag")
      y.push_back(*groups->Number(i, ty));
  ASSERT_EQ(y.size(), 8u);
  EXPECT_NEAR(y.back() - y.front(), 6.86, 0.3);

  // Pixel-only tracking without a camera: the 14 columns.
  ASSERT_EQ(RunFgc("track " + dir + "/clip.avi --out " + dir + "/px.csv --last-frame 3", &out), 0)
      << out;
  EXPECT_EQ(FirstLine(dir + "/px.csv"),
            "frame,time_s,tag_id,cx_px,cy_px,c0x_px,c0y_px,c1x_px,c1y_px,c2x_px,c2y_px,c3x_px,c3y_"
            "px,margin");
  fs::remove_all(dir);
}

TEST(VisionCli, ErrorsAndExitCodes) {
  std::string dir = TempDir("errors");
  std::string out;
  // Bad flag value -> 2, names the flag.
  EXPECT_EQ(RunFgc("track x.mp4 --out " + dir + "/t.csv --decimate 0", &out), 2);
  EXPECT_NE(out.find("--decimate"), std::string::npos) << out;
  EXPECT_EQ(RunFgc("track x.mp4 --out " + dir + "/t.csv --family tag99", &out), 2);
  EXPECT_NE(out.find("--family"), std::string::npos) << out;
  // Missing video -> 1, names the file, no output.
  EXPECT_EQ(RunFgc("track " + dir + "/missing.mp4 --out " + dir + "/t.csv", &out), 1);
  EXPECT_NE(out.find("missing.mp4"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/t.csv"));
  // Truncated video -> 1, names file and frame, no output.
  std::ofstream(dir + "/scene.yaml")
      << "camera: {width: 320, height: 240, hfov_deg: 60}\nframes: 20\ntags:\n  - {id: 2, size_mm: "
         "30, pose: {t_mm: [0, 0, 250]}}\n";
  ASSERT_EQ(RunFgc("synth --scene " + dir + "/scene.yaml --out " + dir + "/v.avi", &out), 0) << out;
  {
    std::ifstream in(dir + "/v.avi", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "/cut.avi", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_EQ(RunFgc("track " + dir + "/cut.avi --out " + dir + "/t.csv", &out), 1);
  EXPECT_NE(out.find("cut.avi: frame "), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/t.csv"));
  // Bad scene -> 1 naming the key; no video left.
  std::ofstream(dir + "/bad.yaml")
      << "camera: {width: 320, height: 240, hfov_deg: 60}\nframes: 2\ntags: []\n";
  EXPECT_EQ(RunFgc("synth --scene " + dir + "/bad.yaml --out " + dir + "/b.avi", &out), 1);
  EXPECT_NE(out.find("tags"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/b.avi"));
  // Missing board file -> 1.
  EXPECT_EQ(RunFgc("calibrate-camera " + dir + "/v.avi --board " + dir + "/none.yaml --out " + dir +
                       "/c.yaml",
                   &out),
            1);
  EXPECT_NE(out.find("none.yaml"), std::string::npos) << out;
  fs::remove_all(dir);
}

// calibrate-camera --export ros | kalibr writes that format (read back by content), and
// --model / --export take only their documented values.
TEST(VisionCli, CalibrateCameraExportsRosAndKalibr) {
  std::string dir = TempDir("calib_export");
  std::ofstream(dir + "/board.yaml")
      << "target_type: aprilgrid\ntagCols: 4\ntagRows: 3\ntagSize: 0.03\ntagSpacing: 0.3\n";
  std::ofstream(dir + "/scene.yaml")
      << "camera: {width: 480, height: 360, fx: 450, fy: 448, cx: 241, cy: 178, "
         "distortion: [-0.1, 0.03, 0, 0, 0]}\nfps: 2\n"
         "board: {file: board.yaml, views: 6, distance_mm: 330, tilt_deg: 30}\n";
  std::string out;
  ASSERT_EQ(
      RunFgc("synth --scene " + dir + "/scene.yaml --out " + dir + "/views --supersample 2", &out),
      0)
      << out;
  for (const std::string format : {"ros", "kalibr"}) {
    const std::string cam = dir + "/cam_" + format + ".yaml";
    ASSERT_EQ(RunFgc("calibrate-camera " + dir + "/views --board " + dir + "/board.yaml --out " +
                         cam + " --export " + format,
                     &out),
              0)
        << out;
    std::ifstream in(cam);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(CameraFileFormatName(DetectCameraFileFormat(text.str())), format);
    auto c = LoadCamera(cam);
    ASSERT_TRUE(c.ok()) << c.status().message();
    EXPECT_NEAR(c->fx, 450, 0.01 * 450) << format;
  }
  EXPECT_EQ(RunFgc("calibrate-camera " + dir + "/views --board " + dir + "/board.yaml --out " +
                       dir + "/c.yaml --model wide",
                   &out),
            2);
  EXPECT_NE(out.find("--model: expected pinhole or fisheye, got 'wide'"), std::string::npos) << out;
  EXPECT_EQ(RunFgc("calibrate-camera " + dir + "/views --board " + dir + "/board.yaml --out " +
                       dir + "/c.yaml --export json",
                   &out),
            2);
  EXPECT_NE(out.find("--export: expected ros, kalibr or opencv, got 'json'"), std::string::npos)
      << out;
  EXPECT_EQ(RunFgc("calibrate-camera " + dir + "/views --board " + dir + "/board.yaml --out " +
                       dir + "/c.yaml --model fisheye --k3",
                   &out),
            2);
  EXPECT_FALSE(fs::exists(dir + "/c.yaml"));
  fs::remove_all(dir);
}

TEST(VisionCli, ScaleFromTwoPoints) {
  std::string out;
  // The paper's calibration: 490 mm = 1733 px -> 490 / 1733 = 0.28274668 mm/px (by hand).
  ASSERT_EQ(RunFgc("scale --points 100,200,1833,200 --length-mm 490", &out), 0) << out;
  EXPECT_NE(out.find("\"mm_per_px\": 0.28274668"), std::string::npos) << out;
  EXPECT_EQ(RunFgc("scale --points 1,1,1,1 --length-mm 490", &out), 2);
  EXPECT_EQ(RunFgc("scale --points 1,2,3 --length-mm 490", &out), 2);
}

}  // namespace
}  // namespace fgc::vision
