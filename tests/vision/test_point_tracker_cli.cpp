// `fgc track-points` end to end on a small synthetic AVI written at test time:
// xypts layout and accuracy, overlay video that reads back, exit code 2 for a
// malformed --seed, exit code 1 with a clear message for seeds beyond the video
// or outside the image, and no output file left behind on failure.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <opencv2/videoio.hpp>

#include "fgc/util/csv.h"
#include "fgc/vision/point_synth.h"

namespace fgc::vision {
namespace {

namespace fs = std::filesystem;

struct CliResult {
  int code;
  std::string err;
};

CliResult Fgc(const std::string& args, const fs::path& dir) {
  const std::string err = (dir / "stderr.txt").string();
  const std::string cmd =
      std::string(FGC_CLI_PATH) + " " + args + " > " + (dir / "stdout.txt").string() + " 2> " + err;
  const int rc = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

class TrackPointsCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("fgc_points_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    TexturedTargetOptions o;
    o.image_size = {320, 240};
    o.centre_px = {160, 120};
    o.target_side_px = 81;
    o.amp_x_px = 30;
    o.amp_y_px = 20;
    o.period_x_frames = 80;
    o.period_y_frames = 60;
    clip_ = new TexturedTargetClip(o);
    video_ = (dir_ / "clip.avi").string();
    cv::VideoWriter w(video_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, o.image_size,
                      false);
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < kFrames; ++k) w.write(clip_->Render(k));
  }
  static void TearDownTestSuite() {
    delete clip_;
    fs::remove_all(dir_);
  }
  static constexpr int kFrames = 40;
  static fs::path dir_;
  static std::string video_;
  static TexturedTargetClip* clip_;
};
fs::path TrackPointsCli::dir_;
std::string TrackPointsCli::video_;
TexturedTargetClip* TrackPointsCli::clip_ = nullptr;

// --dltdv-origin 1 --y-up: x + 1, y = (240 - 1 - y_opencv) + 1 against the default file of the
// same run; the printed JSON records the convention.
TEST_F(TrackPointsCli, DltdvOriginAndYUp) {
  const std::string plain = (dir_ / "plain.csv").string(), dlt = (dir_ / "dlt.csv").string();
  CliResult r = Fgc("track-points " + video_ + " --seed 5:150:110 --out " + plain, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Fgc("track-points " + video_ + " --seed 5:150:110 --dltdv-origin 1 --y-up --out " + dlt,
          dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream js(dir_ / "stdout.txt");
  const std::string json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"dltdv_origin\": 1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"y_axis\": \"up\""), std::string::npos) << json;
  auto a = util::ReadCsv(plain), b = util::ReadCsv(dlt);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->rows.size(), b->rows.size());
  int compared = 0;
  for (std::size_t k = 0; k < a->rows.size(); ++k) {
    const double x = *a->Number(k, 0, true), y = *a->Number(k, 1, true);
    if (!std::isfinite(x)) continue;
    EXPECT_NEAR(*b->Number(k, 0, true), x + 1, 1e-6) << "frame " << k;
    EXPECT_NEAR(*b->Number(k, 1, true), 240 - y, 1e-6) << "frame " << k;
    ++compared;
  }
  EXPECT_GT(compared, 30);
  r = Fgc("track-points " + video_ + " --seed 5:150:110 --dltdv-origin 2 --out " + plain, dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--dltdv-origin: expected an integer in [0, 1], got 2"), std::string::npos)
      << r.err;
  r = Fgc("track-points " + video_ + " --seed 5:150:110 --y-up --y-down --out " + plain, dir_);
  EXPECT_EQ(r.code, 2) << r.err;
}

TEST_F(TrackPointsCli, WritesXyptsAndOverlay) {
  const cv::Point2d p5 = clip_->TruePoint(5);
  const std::string out = (dir_ / "xy.csv").string(), ov = (dir_ / "ov.avi").string();
  char seed[64];
  std::snprintf(seed, sizeof seed, "5:%.4f:%.4f", p5.x, p5.y);
  CliResult r = Fgc("track-points " + video_ + " --seed " + seed +
                        " --seed 10:20:20 --first 2 --out " + out + " --overlay " + ov,
                    dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  auto t = util::ReadCsv(out);
  ASSERT_TRUE(t.ok()) << t.status().message();
  ASSERT_EQ(t->header.size(), 4u);
  EXPECT_EQ(t->header[0], "pt1_cam1_X");
  EXPECT_EQ(t->header[3], "pt2_cam1_Y");
  ASSERT_EQ(t->rows.size(), static_cast<std::size_t>(kFrames));  // rows from frame 0
  EXPECT_TRUE(std::isnan(*t->Number(0, 0, true)));               // before --first
  EXPECT_TRUE(std::isnan(*t->Number(1, 0, true)));
  // pt1 (target centre) against the truth, tracked backwards from frame 5 to 2
  // and forwards; pt2 sits on the static background texture.
  double se = 0;
  for (int k = 2; k < kFrames; ++k) {
    const cv::Point2d g = clip_->TruePoint(k);
    const double x = *t->Number(k, 0, true), y = *t->Number(k, 1, true);
    ASSERT_TRUE(std::isfinite(x)) << "frame " << k;
    se += (x - g.x) * (x - g.x) + (y - g.y) * (y - g.y);
    EXPECT_NEAR(*t->Number(k, 2, true), 20.0, 0.3) << "frame " << k;
    EXPECT_NEAR(*t->Number(k, 3, true), 20.0, 0.3) << "frame " << k;
  }
  EXPECT_LT(std::sqrt(se / (kFrames - 2)), 0.5);  // MJPG-compressed input
  cv::VideoCapture cap(ov);
  ASSERT_TRUE(cap.isOpened());
  int n = 0;
  cv::Mat f;
  while (cap.read(f)) ++n;
  EXPECT_EQ(n, kFrames - 2);
  for (const auto& e : fs::directory_iterator(dir_))  // no temporary left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(TrackPointsCli, MalformedSeedIsUsageError) {
  const std::string out = (dir_ / "bad.csv").string();
  for (const char* bad : {"5:10", "a:1:2", "-1:2:3", "1:nan:3"}) {
    CliResult r = Fgc("track-points " + video_ + " --seed " + bad + " --out " + out, dir_);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(TrackPointsCli, SeedsBeyondTheVideoOrImageAreClearErrors) {
  const std::string out = (dir_ / "bad.csv").string();
  CliResult r = Fgc("track-points " + video_ + " --seed 40:100:100 --out " + out, dir_);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("frame 40 is beyond the video, which has 40 frames"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("clip.avi"), std::string::npos) << r.err;
  r = Fgc("track-points " + video_ + " --seed 3:400:100 --out " + out, dir_);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("seed 1 (frame 3): (400, 100) px is outside the 320x240 image"),
            std::string::npos)
      << r.err;
  // A seed before --first contradicts the flags: usage error.
  r = Fgc("track-points " + video_ + " --seed 1:100:100 --first 5 --out " + out, dir_);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = Fgc("track-points " + (dir_ / "missing.mp4").string() + " --seed 0:1:1 --out " + out, dir_);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.mp4"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fgc::vision
