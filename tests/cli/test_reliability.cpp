// Bad inputs through the built CLI, one TEST per row of docs/reliability.md: each asserts the
// exit code (2 bad flag, 1 bad input), a one-line error on stderr naming the file and the
// line/frame/key/flag and what was expected, and that no output file (nor a temp file) is left.
// Every bad input is generated here in a scratch directory.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "../calib/calib_test_helpers.h"
#include "../cli_runner.h"
#include "../rfc4180.h"
#include "fgc/calib/experiment.h"
#include "fgc/vision/camera.h"

namespace fgc {
namespace {

namespace fs = std::filesystem;
using cli_test::CliResult;
using cli_test::ScratchDir;

const std::string kData = FGC_TEST_DATA_DIR;
const std::string kRobot = kData + "/robots/ef1.yaml";
constexpr int kTimeoutS = 60;  // a hang fails the test (exit 124) instead of blocking ctest

std::string Q(const std::string& s) { return "'" + s + "'"; }

CliResult Fgc(const std::string& args) { return cli_test::Run(args, kTimeoutS); }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (b < text.size()) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    if (e > b) out.push_back(text.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

// Exit `code`; stderr's first line contains every needle; stderr has one line (exit 1) or the
// error plus "Run with --help for usage." (exit 2), plus `extra_lines` (e.g. warnings).
void ExpectError(const CliResult& r, int code, std::initializer_list<std::string> needles,
                 std::size_t extra_lines = 0) {
  EXPECT_EQ(r.code, code) << "stderr: " << r.err << "\nstdout: " << r.out;
  const std::vector<std::string> lines = Lines(r.err);
  ASSERT_FALSE(lines.empty()) << "no error message; stdout: " << r.out;
  const std::string& first = lines.front();
  ::testing::Test::RecordProperty("stderr", first);  // --gtest_output=xml: the messages, for docs
  EXPECT_EQ(first.rfind("fgc", 0), 0u) << first;
  for (const std::string& n : needles)
    EXPECT_NE(first.find(n), std::string::npos) << "'" << n << "' not in: " << first;
  EXPECT_EQ(lines.size(), (code == 2 ? 2u : 1u) + extra_lines) << r.err;
  EXPECT_EQ(cli_test::ForeignLogLine(r.err), "") << r.err;
  if (code == 2 && lines.size() > 1) {
    EXPECT_EQ(lines[1], "Run with --help for usage.");
  }
}

// The stderr scan every reliability run goes through (ExpectError) knows the third-party formats
// seen on this machine, and not ours.
TEST(Reliability, ForeignLogFormatsAreRecognised) {
  for (const char* foreign :
       {"W1215 18:30:00.123456 12345 residual_block.cc:129] Error in evaluating the ResidualBlock",
        "E20261215 18:30:00.123456 12345 covariance.cc:10] x",
        "WARNING: Logging before InitGoogleLogging() is written to STDERR",
        "apriltag.c:457:homography_compute2(): WRN: Matrix is singular.",
        "[ WARN:0@0.012] global cap_gstreamer.cpp:2785 open OpenCV | GStreamer warning",
        "[ERROR:0@0.1] global cap.cpp:597 open VIDEOIO(FFMPEG)",
        "(fgc:1234): GStreamer-CRITICAL **: 18:30:00.1: gst_element_set_state",
        "[mjpeg @ 0x55d5c1c0a1c0] unable to decode APP fields"})
    EXPECT_EQ(cli_test::ForeignLogLine(std::string("fgc: error: x\n") + foreign + "\n"), foreign);
  for (const char* ours : {"fgc: error: e.yaml:3: cases[0].load: missing (required)",
                           "warning: clip.avi: tag 3 not detected in frames 5-7 (3 of 8 frames)",
                           "Run with --help for usage.", "demo: [2/7] compensation table (CSV)"})
    EXPECT_EQ(cli_test::ForeignLogLine(ours), "") << ours;
}

// Regular files under `dir` (recursively), relative names.
std::vector<std::string> FilesUnder(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

// Nothing was written to `out` (the directory the test reserved for the command's outputs).
void ExpectNoOutput(const fs::path& out) {
  const std::vector<std::string> files = FilesUnder(out);
  std::string list;
  for (const auto& f : files) list += f + " ";
  EXPECT_TRUE(files.empty()) << "left behind in " << out << ": " << list;
}

std::string ReadText(const std::string& p) { return cli_test::ReadFileText(p); }
void WriteText(const std::string& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}

// A test's scratch dir with in/ (inputs) and out/ (reserved for the command's outputs).
struct Scratch {
  explicit Scratch(const std::string& name) : dir(name) {
    fs::create_directories(dir.path() / "in");
    fs::create_directories(dir.path() / "out");
  }
  std::string in(const std::string& f) const { return (dir.path() / "in" / f).string(); }
  std::string out(const std::string& f = "") const {
    return f.empty() ? (dir.path() / "out").string() : (dir.path() / "out" / f).string();
  }
  ScratchDir dir;
};

// ef1.yaml with the first occurrence of `from` replaced by `to` (asserts it was there).
std::string RobotWith(const Scratch& s, const std::string& from, const std::string& to) {
  std::string y = ReadText(kRobot);
  const std::size_t at = y.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) y.replace(at, from.size(), to);
  const std::string p = s.in("robot.yaml");
  WriteText(p, y);
  return p;
}

// 1-based line of the first occurrence of `needle` in `text`.
int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  return at == std::string::npos
             ? -1
             : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// --- video inputs ----------------------------------------------------------------------------

// Renders `scene` (YAML text) with `fgc synth` into in/<name>.
std::string Synth(const Scratch& s, const std::string& scene, const std::string& name) {
  WriteText(s.in("scene.yaml"), scene);
  const CliResult r = Fgc("synth --scene " + Q(s.in("scene.yaml")) + " --out " + Q(s.in(name)) +
                          " --supersample 2");
  EXPECT_EQ(r.code, 0) << r.err;
  return s.in(name);
}

// 160x120 camera, one 30 mm tag 0 at 200 mm, `frames` frames.
std::string OneTagScene(int frames) {
  return "camera: {width: 160, height: 120, hfov_deg: 60}\nfps: 10\nframes: " +
         std::to_string(frames) + "\ntags:\n  - {id: 0, size_mm: 30, pose: {t_mm: [0, 0, 200]}}\n";
}

// An MJPG .avi of `frames` textured frames without any tag.
void WriteTaglessVideo(const std::string& path, int frames) {
  cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(96, 80), false);
  ASSERT_TRUE(w.isOpened());
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(0, 255);
  for (int f = 0; f < frames; ++f) {
    cv::Mat img(80, 96, CV_8UC1);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x)
        img.at<uint8_t>(y, x) = static_cast<uint8_t>((x * 2 + y + f * 5 + u(rng) / 8) % 256);
    w.write(img);
  }
}

TEST(Reliability, TrackMissingVideo) {
  Scratch s("rel_missing_video");
  const CliResult r = Fgc("track " + Q(s.in("nope.mp4")) + " --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"nope.mp4", "no such file"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackRandomBytesVideo) {
  Scratch s("rel_random_video");
  std::string bytes(4096, '\0');
  std::mt19937 rng(1);
  for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
  WriteText(s.in("x.mp4"), bytes);
  const CliResult r = Fgc("track " + Q(s.in("x.mp4")) + " --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"x.mp4", "not a video OpenCV can open", "expected a video file"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackEmptyVideoFile) {
  Scratch s("rel_empty_video");
  WriteText(s.in("empty.avi"), "");
  const CliResult r = Fgc("track " + Q(s.in("empty.avi")) + " --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"empty.avi", "empty file (0 bytes)", "expected a video file"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackTruncatedVideo) {
  Scratch s("rel_truncated_video");
  const std::string v = Synth(s, OneTagScene(12), "clip.avi");
  const std::string bytes = ReadText(v);
  WriteText(s.in("cut.avi"), bytes.substr(0, bytes.size() / 2));
  const CliResult r = Fgc("track " + Q(s.in("cut.avi")) + " --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"cut.avi: frame ", "truncated or corrupt video"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackVideoWithoutTags) {
  Scratch s("rel_no_tags");
  WriteTaglessVideo(s.in("blank.avi"), 6);
  const CliResult r = Fgc("track " + Q(s.in("blank.avi")) + " --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"blank.avi", "no tag36h11 tags detected in any of the 6 frames", "expected"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackTagsLostMidRunWarnsAndMarks) {
  Scratch s("rel_tags_lost");
  // Tag 0 in view in frames 0-4, far outside the image from frame 5 on.
  const std::string v = Synth(s,
                              "camera: {width: 160, height: 120, hfov_deg: 60}\nfps: 10\nframes: "
                              "8\ntags:\n  - id: 0\n    size_mm: 30\n    keyframes:\n"
                              "      - {frame: 0, t_mm: [0, 0, 200]}\n"
                              "      - {frame: 4, t_mm: [0, 0, 200]}\n"
                              "      - {frame: 5, t_mm: [3000, 0, 200]}\n"
                              "      - {frame: 7, t_mm: [3000, 0, 200]}\n",
                              "lost.avi");
  const CliResult r = Fgc("track " + Q(v) + " --out " + Q(s.out("t.csv")));
  ASSERT_EQ(r.code, 0) << r.err;
  // Warning on stderr naming the video, the tag and the frames; JSON and CSV mark the loss.
  EXPECT_NE(r.err.find("warning: " + v + ": tag 0 not detected in frames 5-7 (3 of 8 frames)"),
            std::string::npos)
      << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames_without_tags"], 3);
  EXPECT_EQ(j["frames_per_tag"]["0"], 5);
  EXPECT_EQ(j["lost_frames"]["0"], "5-7");
  const std::vector<std::string> rows = Lines(ReadText(s.out("t.csv")));
  ASSERT_EQ(rows.size(), 6u);  // header + frames 0-4
  EXPECT_EQ(rows.back().rfind("4,", 0), 0u) << rows.back();
}

TEST(Reliability, TrackFolderWithNonImageFileIgnoresIt) {
  Scratch s("rel_folder_txt");
  Synth(s, OneTagScene(3), "frames");
  WriteText(s.in("frames/notes.txt"), "camera notes, not an image\n");
  const CliResult r = Fgc("track " + Q(s.in("frames")) + " --out " + Q(s.out("t.csv")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 3);  // notes.txt is not a frame
}

TEST(Reliability, TrackFolderWithCorruptImage) {
  Scratch s("rel_folder_corrupt");
  const std::string dir = Synth(s, OneTagScene(4), "frames");
  std::vector<std::string> pngs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") pngs.push_back(e.path().filename().string());
  std::sort(pngs.begin(), pngs.end());
  ASSERT_EQ(pngs.size(), 4u);
  WriteText(dir + "/" + pngs[2], "not a png at all");
  const CliResult r = Fgc("track " + Q(dir) + " --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {pngs[2], "frame 2", "cannot read image"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackEmptyFolder) {
  Scratch s("rel_folder_empty");
  fs::create_directories(s.in("frames"));
  WriteText(s.in("frames/readme.md"), "no images here\n");
  const CliResult r = Fgc("track " + Q(s.in("frames")) + " --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"frames", "no image"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackFrameRangeBeyondVideo) {
  Scratch s("rel_range");
  const std::string v = Synth(s, OneTagScene(4), "clip.avi");
  const CliResult r = Fgc("track " + Q(v) + " --first-frame 10 --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"clip.avi", "frame 10", "4 frames"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackLastBeforeFirstFrame) {
  Scratch s("rel_range_flags");
  const CliResult r = Fgc("track " + Q(s.in("x.avi")) + " --first-frame 5 --last-frame 2 --out " +
                          Q(s.out("t.csv")));
  ExpectError(r, 2, {"--last-frame: expected -1 (to the end) or a frame >= first_frame 5, got 2"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackCameraMissingKey) {
  Scratch s("rel_camera_key");
  const std::string v = Synth(s, OneTagScene(2), "clip.avi");
  vision::CameraModel cam;
  cam.width = 160, cam.height = 120, cam.fx = cam.fy = 138.6, cam.cx = 79.5, cam.cy = 59.5;
  ASSERT_TRUE(vision::SaveCamera(s.in("cam_full.yaml"), cam).ok());
  // Drop the camera matrix from the file.
  const std::vector<std::string> lines = Lines(ReadText(s.in("cam_full.yaml")));
  std::string text;
  bool skip = false;
  for (const std::string& l : lines) {
    if (l.rfind("camera_matrix", 0) == 0)
      skip = true;
    else if (!l.empty() && l[0] != ' ')
      skip = false;
    if (!skip) text += l + "\n";
  }
  ASSERT_NE(text.size(), ReadText(s.in("cam_full.yaml")).size());
  WriteText(s.in("cam.yaml"), text);
  const CliResult r = Fgc("track " + Q(v) + " --camera " + Q(s.in("cam.yaml")) +
                          " --tag-size-mm 30 --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"cam.yaml", "camera_matrix"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackCameraSizeMismatch) {
  Scratch s("rel_camera_size");
  const std::string v = Synth(s, OneTagScene(2), "clip.avi");
  vision::CameraModel cam;
  cam.width = 640, cam.height = 480, cam.fx = cam.fy = 560, cam.cx = 319.5, cam.cy = 239.5;
  ASSERT_TRUE(vision::SaveCamera(s.in("cam.yaml"), cam).ok());
  const CliResult r = Fgc("track " + Q(v) + " --camera " + Q(s.in("cam.yaml")) +
                          " --tag-size-mm 30 --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"clip.avi", "frames are 160x120 but the camera was calibrated at 640x480"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackBadFlagValue) {
  Scratch s("rel_track_flag");
  const CliResult r = Fgc("track x.mp4 --family tag99 --out " + Q(s.out("t.csv")));
  ExpectError(r, 2, {"--family", "tag99"});
  ExpectNoOutput(s.out());
}

// Tag-id lists are parsed by one function for every command (cli::ParseIdsFlag).
TEST(Reliability, TagIdListsMustBeIntegers) {
  Scratch s("rel_ids");
  ExpectError(Fgc("track x.mp4 --ids 1.5 --out " + Q(s.out("t.csv"))), 2,
              {"--ids", "expected tag ids like 0,1,4-7, got '1.5'"});
  ExpectError(Fgc("tag-sheet --ids 3x-5 --out " + Q(s.out("t.svg"))), 2, {"--ids", "got '3x-5'"});
  ExpectError(Fgc("tag-sheet --ids 5-2 --out " + Q(s.out("t.svg"))), 2,
              {"--ids", "expected a range FIRST-LAST"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, SynthSceneMissingKey) {
  Scratch s("rel_synth_key");
  WriteText(s.in("scene.yaml"),
            "fps: 10\nframes: 2\ntags:\n  - {id: 0, size_mm: 30, pose: {t_mm: [0, 0, 200]}}\n");
  const CliResult r = Fgc("synth --scene " + Q(s.in("scene.yaml")) + " --out " + Q(s.out("v.avi")));
  ExpectError(r, 1, {"scene.yaml", "camera"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackCameraFileMissing) {
  Scratch s("rel_camera_missing");
  const CliResult r = Fgc("track x.avi --camera " + Q(s.in("cam.yaml")) +
                          " --tag-size-mm 30 --out " + Q(s.out("t.csv")));
  ExpectError(r, 1, {"cam.yaml", "no such camera file"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrackCameraWithoutTagSize) {
  Scratch s("rel_camera_no_size");
  vision::CameraModel cam;
  cam.width = 160, cam.height = 120, cam.fx = cam.fy = 138.6, cam.cx = 79.5, cam.cy = 59.5;
  ASSERT_TRUE(vision::SaveCamera(s.in("cam.yaml"), cam).ok());
  const CliResult r =
      Fgc("track x.avi --camera " + Q(s.in("cam.yaml")) + " --out " + Q(s.out("t.csv")));
  ExpectError(r, 2, {"--tag-size-mm", "needed with --camera"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateCameraVideoWithoutBoard) {
  Scratch s("rel_board");
  WriteTaglessVideo(s.in("blank.avi"), 4);
  WriteText(s.in("board.yaml"),
            "target_type: aprilgrid\ntagCols: 3\ntagRows: 3\ntagSize: 0.02\ntagSpacing: 0.3\n");
  const CliResult r = Fgc("calibrate-camera " + Q(s.in("blank.avi")) + " --board " +
                          Q(s.in("board.yaml")) + " --out " + Q(s.out("cam.yaml")));
  ExpectError(r, 1, {"blank.avi"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateCameraBoardMissingKey) {
  Scratch s("rel_board_key");
  WriteText(s.in("board.yaml"), "target_type: aprilgrid\ntagCols: 3\n");
  const CliResult r = Fgc("calibrate-camera x.avi --board " + Q(s.in("board.yaml")) + " --out " +
                          Q(s.out("cam.yaml")));
  ExpectError(r, 1, {"board.yaml:1", "tagRows", "missing required key"});
  ExpectNoOutput(s.out());
}

// Issue 12 item 3: misspelt keys in board, camera and scene files are errors naming the key and
// the nearest valid one (they were silently ignored).
TEST(Reliability, BoardCameraSceneUnknownKeys) {
  Scratch s("rel_unknown_vision");
  WriteText(s.in("board.yaml"),
            "target_type: aprilgrid\ntagCols: 3\ntagRows: 3\ntagSize: 0.02\ntagSpacing: 0.3\n"
            "tagSpacng: 0.5\n");
  ExpectError(Fgc("calibrate-camera x.avi --board " + Q(s.in("board.yaml")) + " --out " +
                  Q(s.out("cam.yaml"))),
              1, {"board.yaml:6", "tagSpacng", "did you mean tagSpacing?"});
  ExpectNoOutput(s.out());
  WriteTaglessVideo(s.in("blank.avi"), 3);
  WriteText(
      s.in("cam.yaml"),
      "%YAML:1.0\n---\nimage_width: 64\nimage_height: 48\ncamera_matrix: !!opencv-matrix\n"
      "   rows: 3\n   cols: 3\n   dt: d\n   data: [ 50., 0., 32., 0., 50., 24., 0., 0., 1. ]\n"
      "distortion_coeficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
      "   data: [ 0., 0., 0., 0., 0. ]\n");
  ExpectError(Fgc("track " + Q(s.in("blank.avi")) + " --camera " + Q(s.in("cam.yaml")) +
                  " --tag-size-mm 20 --out " + Q(s.out("t.csv"))),
              1, {"cam.yaml", "distortion_coeficients", "did you mean distortion_coefficients?"});
  ExpectNoOutput(s.out());
  WriteText(s.in("scene.yaml"),
            "camera: {width: 320, height: 240, hfov_deg: 60}\nfps: 10\nframes: 2\ntags:\n"
            "  - {id: 1, size_mm: 40, pose: {t_mm: [0, 0, 300], r_rd: [0, 0, 0]}}\n");
  ExpectError(Fgc("synth --scene " + Q(s.in("scene.yaml")) + " --out " + Q(s.out("v.avi"))), 1,
              {"scene.yaml:5", "tags[0].pose.r_rd", "did you mean r_rad?"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, ScaleCoincidentPoints) {
  ExpectError(Fgc("scale --points 1,1,1,1 --length-mm 490"), 2, {"--points"});
}

// --- CSV inputs (analyse track: DLTdv xypts / fgc track CSVs) ---------------------------------

CliResult AnalyseTrack(const Scratch& s, const std::string& csv) {
  return Fgc("analyse track --no-fgc " + Q(csv) + " --fps 30 --mm-per-px 0.3 --no-plot --out " +
             Q(s.out()));
}

TEST(Reliability, CsvEmpty) {
  Scratch s("rel_csv_empty");
  WriteText(s.in("empty.csv"), "");
  ExpectError(AnalyseTrack(s, s.in("empty.csv")), 1,
              {"empty.csv", "empty file; expected a CSV header line"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CsvHeaderOnly) {
  Scratch s("rel_csv_header");
  WriteText(s.in("head.csv"), "pt1_cam1_X,pt1_cam1_Y\n");
  ExpectError(AnalyseTrack(s, s.in("head.csv")), 1, {"head.csv", "no data rows"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CsvOneRow) {
  Scratch s("rel_csv_one");
  WriteText(s.in("one.csv"), "pt1_cam1_X,pt1_cam1_Y\n1255.04,633.41\n");
  ExpectError(AnalyseTrack(s, s.in("one.csv")), 1,
              {"one.csv", "no run of at least 2 valid frames (1 frames, 0 of them NaN)",
               "expected at least 2 consecutive tracked frames"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CsvNanOnly) {
  Scratch s("rel_csv_nan");
  WriteText(s.in("nan.csv"), "pt1_cam1_X,pt1_cam1_Y\nNaN,NaN\nNaN,NaN\nNaN,NaN\nNaN,NaN\n");
  ExpectError(AnalyseTrack(s, s.in("nan.csv")), 1,
              {"nan.csv", "(4 frames, 4 of them NaN)", "expected at least 2 consecutive"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CsvBadCellInFeet) {
  Scratch s("rel_csv_cell");
  WriteText(s.in("feet.csv"), "leg,x_m,y_m,z_m\nRF,0.1,-0.1,0\nLH,abc,0.1,0\nRH,-0.1,-0.1,0\n");
  const CliResult r = Fgc("distribute --stance RF,LH,RH --feet " + Q(s.in("feet.csv")));
  ExpectError(r, 1, {"feet.csv:3", "column 'x_m'", "expected a number, got 'abc'"});
}

TEST(Reliability, CsvMissingColumnQcmd) {
  Scratch s("rel_csv_column");
  WriteText(s.in("q.csv"), "leg,q1_rad,q2_rad\nLF,0,0\nRF,0,0\nLH,0,0\nRH,0,0\n");
  const CliResult r = Fgc("sag --q-cmd " + Q(s.in("q.csv")));
  ExpectError(r, 1, {"q.csv", "missing column 'q3_rad'", "found: leg, q1_rad, q2_rad"});
}

TEST(Reliability, CsvHeaderOnlyFeet) {
  Scratch s("rel_csv_feet_header");
  WriteText(s.in("feet.csv"), "leg,x_m,y_m,z_m\n");
  ExpectError(Fgc("distribute --stance RF,LH,RH --feet " + Q(s.in("feet.csv"))), 1,
              {"feet.csv", "no row for stance leg RF"});
}

TEST(Reliability, CsvDuplicateLegQcmd) {
  Scratch s("rel_csv_dup");
  WriteText(s.in("q.csv"), "leg,q1_rad,q2_rad,q3_rad\nLF,0,0,0\nRF,0,0,0\nLF,0,0,0\n");
  ExpectError(Fgc("sag --q-cmd " + Q(s.in("q.csv"))), 1,
              {"q.csv:4", "leg LF given twice (also line 2)"});
}

TEST(Reliability, CsvBinaryFile) {
  Scratch s("rel_csv_binary");
  WriteText(s.in("feet.csv"), std::string("leg,x_m\0\x01\x02", 10));
  ExpectError(Fgc("distribute --stance RF,LH,RH --feet " + Q(s.in("feet.csv"))), 1,
              {"feet.csv", "binary data (NUL byte); expected a text CSV file"});
}

// An `fgc track` CSV with tags 1 and 2 in frames 0 and 1.
std::string TwoTagTracks(const Scratch& s) {
  std::string csv =
      "frame,time_s,tag_id,cx_px,cy_px,c0x_px,c0y_px,c1x_px,c1y_px,c2x_px,c2y_px,c3x_px,c3y_px,"
      "margin\n";
  for (int f = 0; f < 2; ++f)
    for (int id = 1; id <= 2; ++id)
      csv += std::to_string(f) + "," + std::to_string(f / 10.0) + "," + std::to_string(id) +
             ",1,1,1,1,1,1,1,1,1,1,50\n";
  WriteText(s.in("tracks.csv"), csv);
  return s.in("tracks.csv");
}

TEST(Reliability, AnalyseTrackSeveralTagsWithoutTagId) {
  Scratch s("rel_track_tags");
  const std::string t = TwoTagTracks(s);
  ExpectError(Fgc("analyse track --fgc " + Q(t) + " --no-plot --out " + Q(s.out())), 1,
              {"tracks.csv", "several tags in the track (1, 2); choose one with --tag-id"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, AnalyseTrackTagNotInTrack) {
  Scratch s("rel_track_tag7");
  const std::string t = TwoTagTracks(s);
  ExpectError(Fgc("analyse track --fgc " + Q(t) + " --tag-id 7 --no-plot --out " + Q(s.out())), 1,
              {"tracks.csv", "tag 7 not in the track (tags found: 1, 2)"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CsvAnchorsUnknownLeg) {
  Scratch s("rel_csv_anchor");
  WriteText(s.in("anchors.csv"), "leg,x_m,y_m,z_m\nZZ,0,0,0\n");
  ExpectError(Fgc("sag --nominal --anchors " + Q(s.in("anchors.csv"))), 1,
              {"anchors.csv:2", "unknown leg 'ZZ'"});
}

TEST(Reliability, AnalyseTrackBadScale) {
  Scratch s("rel_scale_flag");
  WriteText(s.in("t.csv"), "pt1_cam1_X,pt1_cam1_Y\n1,2\n3,4\n");
  ExpectError(Fgc("analyse track --no-fgc " + Q(s.in("t.csv")) +
                  " --fps 30 --mm-per-px 490/0 --no-plot --out " + Q(s.out())),
              2, {"--mm-per-px"});
  ExpectNoOutput(s.out());
}

// --- IMU logs (analyse attitude) --------------------------------------------------------------

const std::string kImu = kData + "/samples/imu/XYZ_no_1.csv";

CliResult Attitude(const Scratch& s, const std::string& log) {
  return Fgc("analyse attitude --no-fgc " + Q(log) + " --no-plot --out " + Q(s.out()));
}

TEST(Reliability, ImuLogCutMidLine) {
  Scratch s("rel_imu_cut");
  std::string text = ReadText(kImu);
  // Keep the first 300 lines and half of line 301.
  std::size_t at = 0;
  for (int i = 0; i < 300; ++i) at = text.find('\n', at) + 1;
  const std::size_t end = text.find('\n', at);
  text = text.substr(0, at + (end - at) / 2);
  WriteText(s.in("cut.csv"), text);
  ExpectError(Attitude(s, s.in("cut.csv")), 1,
              {"cut.csv:301", "without a line end (file cut mid-line?)", "expected complete rows"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, ImuLogCutAfterTheUsedColumns) {
  Scratch s("rel_imu_cut_late");
  // Cut line 301 inside field 13 (a magnetometer value): the angle columns (9-11, the only
  // ones besides time and gyro that are read) are complete, the row is not.
  std::string text = ReadText(kImu);
  std::size_t at = 0;
  for (int i = 0; i < 300; ++i) at = text.find('\n', at) + 1;
  for (int i = 0; i < 13; ++i) at = text.find(',', at) + 1;
  text = text.substr(0, at + 3);
  WriteText(s.in("cut.csv"), text);
  ExpectError(Attitude(s, s.in("cut.csv")), 1,
              {"cut.csv:301", "without a line end (file cut mid-line?)", "expected complete rows"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, ImuLogUtf16) {
  Scratch s("rel_imu_utf16");
  // UTF-16LE with BOM (what some Windows tools save): ASCII-only content is enough to test.
  const std::string ascii = "time_s,roll_deg,pitch_deg,yaw_deg\n0,0,0,0\n0.01,0,0,0\n";
  std::string u16 = "\xFF\xFE";
  for (char c : ascii) u16 += std::string{c, '\0'};
  WriteText(s.in("u16.csv"), u16);
  ExpectError(Attitude(s, s.in("u16.csv")), 1, {"u16.csv", "UTF-16", "expected UTF-8"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, ImuLogInvalidUtf8) {
  Scratch s("rel_imu_latin1");
  // The Chinese header re-encoded in a legacy code page: bytes that are not UTF-8.
  std::string text = ReadText(kImu);
  text = "\xCA\xB1\xBC\xE4" + text.substr(text.find(','));  // GBK for 时间
  WriteText(s.in("gbk.csv"), text);
  ExpectError(Attitude(s, s.in("gbk.csv")), 1, {"gbk.csv:1", "not valid UTF-8", "expected"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, ImuLogUnknownLayout) {
  Scratch s("rel_imu_layout");
  WriteText(s.in("other.csv"), "a,b,c\n1,2,3\n4,5,6\n");
  ExpectError(Attitude(s, s.in("other.csv")), 1,
              {"other.csv", "unknown IMU log layout", "expected", "found: a, b, c"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, ImuLogMissingFile) {
  Scratch s("rel_imu_missing");
  const CliResult r = Attitude(s, s.in("gone.csv"));
  ExpectError(r, 2, {"--no-fgc", "no such file", "gone.csv"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, ImuLogTimeNotIncreasing) {
  Scratch s("rel_imu_time");
  WriteText(s.in("same.csv"), "time_s,roll_deg,pitch_deg,yaw_deg\n0,0,0,0\n0,0,0,0\n0,0,0,0\n");
  ExpectError(Attitude(s, s.in("same.csv")), 1,
              {"same.csv", "fewer than 2 samples with increasing time"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, AttitudeWithoutInputs) {
  Scratch s("rel_attitude_none");
  ExpectError(Fgc("analyse attitude --no-plot --out " + Q(s.out())), 2,
              {"give at least one file with --fgc or --no-fgc"});
  ExpectNoOutput(s.out());
}

// --- robot YAML ---------------------------------------------------------------------------------

CliResult LegSolve(const std::string& robot) {
  return Fgc("leg-solve --robot " + Q(robot) + " --leg RF --target 0.115,-0.090,-0.030");
}

// Issue 12 item 5: soft joints / links give "equilibria" far outside the model (14 rad commands,
// metres of deflection, the body beyond the legs' reach) that used to exit 0.
TEST(Reliability, SoftRobotOutsideModelValidity) {
  Scratch s("rel_validity");
  std::string y = ReadText(kRobot);
  for (std::size_t at; (at = y.find("stiffness_Nm_per_rad: 3.0e4")) != std::string::npos;)
    y.replace(at, 27, "stiffness_Nm_per_rad: 0.01");
  WriteText(s.in("soft.yaml"), y);
  ExpectError(Fgc("leg-solve --robot " + Q(s.in("soft.yaml")) +
                  " --leg RF --target 0.115,-0.090,-0.030 --force 0,0,-2.3608"),
              1, {"leg RF: joint q", "outside its limits", "not a physical equilibrium"});
  ExpectError(Fgc("compensate --robot " + Q(s.in("soft.yaml")) +
                  " --gait ambling --period 8 --format csv --out " + Q(s.out("c.csv"))),
              1, {"joint q", "outside its limits"});
  ExpectNoOutput(s.out());
  ExpectError(Fgc("sag --nominal --payload-kg 20"), 1,
              {"sag:", "no equilibrium within the model's validity", "tip deflection"});
}

// Issue 12 item 6: values that pass a loose check and fail deep inside (or not at all).
TEST(Reliability, OutOfRangeValuesNameTheFlagOrKey) {
  Scratch s("rel_ranges");
  // Degrees typed into a rad field: 100 rad is outside the joint limits (+-pi by default).
  WriteText(s.in("e.yaml"),
            "format_version: 1\ncases:\n  - name: p01\n    leg: LF\n    q_cmd_rad: [100, 0, 0]\n"
            "    load: {force_N: [0, 0, 1]}\n"
            "    measured: {displacement_mm: [0, 0, 1], sigma_mm: [0.05, 0.05, 0.05]}\n");
  ExpectError(
      Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml"))), 1,
      {"e.yaml:3", "case 'p01'", "joint q1 of leg LF", "100 rad is outside its limits",
       "q_cmd_deg"});
  ExpectNoOutput(s.out());
  WriteTaglessVideo(s.in("blank.avi"), 3);
  ExpectError(Fgc("track " + Q(s.in("blank.avi")) + " --fps 1e-320 --out " + Q(s.out("t.csv"))), 2,
              {"--fps", "0.001..1e6"});
  ExpectNoOutput(s.out());
  ExpectError(Fgc("distribute --stance LF,RF,LH --nominal --alpha 0"), 2, {"--alpha", "0 < alpha"});
}

// Issue 12 item 14: a CR-only robot file was "empty robot file"; 1e-300 N/m links gave
// "did not converge (0 iterations, position residual 0 m)".
TEST(Reliability, RobotCrLineEndsAndTinyStiffness) {
  Scratch s("rel_robot_cr");
  std::string y = ReadText(kRobot);
  std::replace(y.begin(), y.end(), '\n', '\r');
  WriteText(s.in("cr.yaml"), y);
  const CliResult ok = LegSolve(s.in("cr.yaml"));
  EXPECT_EQ(ok.code, 0) << ok.err;
  const std::string p = RobotWith(s, "k_x_N_per_m: 218.6", "k_x_N_per_m: 1e-300");
  ExpectError(LegSolve(p), 1,
              {"robot.yaml:" + std::to_string(LineOf(ReadText(p), "1e-300")) +
                   ": legs[0].links[0].k_x_N_per_m",
               "expected a stiffness >= 1e-9", "'1e-300'"});
}

// Issue 12 item 6: huge finite values failed as an internal "force QP: invalid_input" or crashed
// the message path ("Expected constructed from an ok Status without value").
TEST(Reliability, HugeFiniteValuesAreRangeErrors) {
  Scratch s("rel_huge");
  ExpectError(Fgc("sag --nominal --payload-kg 1e308"), 2, {"--payload-kg", "0..1000 kg"});
  ExpectError(Fgc("compensate --period 1e300 --format csv --out " + Q(s.out("c.csv"))), 2,
              {"--period", "expected a positive time (s), at most 10000 s"});
  ExpectError(Fgc("simulate --velocity-mm-s 1e300 --no-plot --out " + Q(s.out("sim"))), 2,
              {"--velocity-mm-s", "within +-10000 mm/s"});
  ExpectError(Fgc("compensate --robot " + Q(RobotWith(s, "mass_kg: 0.487", "mass_kg: 1e307")) +
                  " --format csv --out " + Q(s.out("c.csv"))),
              1, {"robot.yaml:14: mass_kg", "(0, 1000] kg", "'1e307'"});
  ExpectError(
      Fgc("compensate --robot " + Q(RobotWith(s, "gravity_mps2: 9.8", "gravity_mps2: 1e307")) +
          " --format csv --out " + Q(s.out("c.csv"))),
      1, {"robot.yaml:15: gravity_mps2", "(0, 1000] m/s^2"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, RobotMissingKey) {
  Scratch s("rel_robot_key");
  const std::string p = RobotWith(s, "mass_kg: 0.487\n", "");
  ExpectError(LegSolve(p), 1, {"robot.yaml", "mass_kg", "missing required key"});
}

TEST(Reliability, RobotStringForNumber) {
  Scratch s("rel_robot_type");
  const std::string p = RobotWith(s, "k_x_N_per_m: 302.7", "k_x_N_per_m: stiff");
  ExpectError(
      LegSolve(p), 1,
      {"robot.yaml", "legs[0].links[1].k_x_N_per_m", "expected a positive number", "got 'stiff'",
       "robot.yaml:" + std::to_string(LineOf(ReadText(p), "k_x_N_per_m: stiff")) + ":"});
}

TEST(Reliability, RobotNegativeStiffness) {
  Scratch s("rel_robot_negative");
  const std::string p = RobotWith(s, "k_z_N_per_m: 401.8", "k_z_N_per_m: -401.8");
  ExpectError(
      LegSolve(p), 1,
      {"robot.yaml", "legs[0].links[0].k_z_N_per_m", "expected a positive number", "-401.8"});
}

TEST(Reliability, RobotZeroLinkLength) {
  Scratch s("rel_robot_zero_length");
  const std::string p = RobotWith(s, "{name: link2, length_m: 0.060", "{name: link2, length_m: 0");
  ExpectError(LegSolve(p), 1,
              {"robot.yaml", "legs[0].links[1].length_m", "expected a positive number"});
}

TEST(Reliability, RobotYamlSyntaxError) {
  Scratch s("rel_robot_syntax");
  const std::string p = RobotWith(s, "body_p_com_m: [0.0, 0.0, 0.0]", "body_p_com_m: [0.0, 0.0");
  const CliResult r = LegSolve(p);
  ExpectError(r, 1, {"robot.yaml:", "YAML syntax error"});
  // yaml-cpp reports where it noticed: the broken line or the next one.
  const int line = LineOf(ReadText(p), "body_p_com_m: [0.0, 0.0");
  EXPECT_TRUE(r.err.find("robot.yaml:" + std::to_string(line) + ":") != std::string::npos ||
              r.err.find("robot.yaml:" + std::to_string(line + 1) + ":") != std::string::npos)
      << r.err;
}

TEST(Reliability, RobotUnknownKey) {
  Scratch s("rel_robot_typo");
  const std::string p = RobotWith(s, "mass_kg: 0.487", "mass_kgs: 0.487");
  ExpectError(LegSolve(p), 1, {"robot.yaml", "mass_kgs", "unknown key (allowed:"});
}

TEST(Reliability, RobotBendingModelTypo) {
  Scratch s("rel_robot_bending");
  const std::string p = RobotWith(s, "bending_model: paper_atan", "bending_model: paper");
  ExpectError(
      LegSolve(p), 1,
      {"robot.yaml", "bending_model", "expected paper_atan or euler_bernoulli, got 'paper'"});
}

TEST(Reliability, RobotMissingFile) {
  Scratch s("rel_robot_missing");
  ExpectError(LegSolve(s.in("none.yaml")), 1, {"none.yaml"});
}

TEST(Reliability, RobotBadFileThroughCompensateLeavesNoTable) {
  Scratch s("rel_robot_compensate");
  const std::string p = RobotWith(s, "gravity_mps2: 9.8", "gravity_mps2: [9.8]");
  const CliResult r = Fgc("compensate --robot " + Q(p) + " --out " + Q(s.out("table.csv")));
  ExpectError(r, 1, {"robot.yaml", "gravity_mps2", "expected"});
  ExpectNoOutput(s.out());
}

// --- model commands -----------------------------------------------------------------------------

TEST(Reliability, LegSolveUnreachableTarget) {
  const CliResult r = Fgc("leg-solve --leg RF --target 0.3,0.3,0.3 --json");
  ExpectError(r, 1, {"leg-solve", "unreachable"});
  // The JSON on stdout says so too (no result that looks converged).
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["converged"].get<bool>());
}

TEST(Reliability, LegSolveUnknownLeg) {
  ExpectError(Fgc("leg-solve --leg XX --target 0.1,0.1,0"), 2,
              {"--leg", "unknown leg 'XX'", "robot has LF, RF, LH, RH"});
}

TEST(Reliability, LegSolveMalformedTarget) {
  ExpectError(Fgc("leg-solve --leg RF --target 0.1,0.1"), 2, {"--target", "expected 3 numbers"});
}

TEST(Reliability, SagSingleStanceFoot) {
  ExpectError(Fgc("sag --nominal --stance LF"), 1,
              {"sag", "the stance legs LF do not hold the body in all 6 DoF", "expected"});
}

// --- fgc commands -------------------------------------------------------------------------------

TEST(Reliability, DistributeOneStanceFootCannotCarryWeight) {
  const CliResult r = Fgc("distribute --stance LF --nominal --json");
  ExpectError(r, 1, {"fgc distribute: the stance feet LF cannot balance the load in any way"});
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "infeasible");
}

TEST(Reliability, DistributeBoundsTooTight) {
  const CliResult r = Fgc("distribute --stance RF,LH,RH --nominal --bound 0.5");
  ExpectError(
      r, 1,
      {"fgc distribute: the force bounds [-0.5 -0.5 -0.5] .. [0.5 0.5 0.5] N cannot balance",
       "on stance legs RF,LH,RH"});
}

TEST(Reliability, DistributeNegativeBound) {
  ExpectError(Fgc("distribute --stance RF,LH,RH --nominal --bound -1"), 2,
              {"--bound", "expected a positive force"});
}

TEST(Reliability, CompensateNegativePeriod) {
  Scratch s("rel_period");
  ExpectError(Fgc("compensate --period -1 --out " + Q(s.out("t.csv"))), 2,
              {"--period", "expected a positive time"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CompensateUnknownGait) {
  Scratch s("rel_gait");
  ExpectError(Fgc("compensate --gait gallop --out " + Q(s.out("t.csv"))), 2,
              {"--gait", "expected ambling or trot", "gallop"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CompensateOutDirectoryMissing) {
  Scratch s("rel_out_missing");
  const std::string out = s.out("no/such/dir/t.csv");
  ExpectError(Fgc("compensate --period 8 --out " + Q(out)), 1,
              {"cannot open output file for writing", out});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CompensateOutDirectoryUnwritable) {
  // /proc refuses new files even for root (a chmod'ed directory would not stop root).
  const CliResult r = Fgc("compensate --period 8 --out /proc/fgc_table.csv");
  ExpectError(r, 1, {"cannot open output file for writing: /proc/fgc_table.csv"});
  EXPECT_FALSE(fs::exists("/proc/fgc_table.csv"));
}

TEST(Reliability, CompensateUnknownFormat) {
  Scratch s("rel_format");
  ExpectError(Fgc("compensate --format xml --out " + Q(s.out("t.xml"))), 2,
              {"--format", "expected csv, json or c-header, got 'xml'"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, DistributeUnknownStanceLeg) {
  ExpectError(Fgc("distribute --stance RF,XX --nominal"), 2,
              {"--stance", "unknown leg 'XX'", "robot has LF, RF, LH, RH"});
}

TEST(Reliability, CompensateNanDuty) {
  Scratch s("rel_duty");
  ExpectError(Fgc("compensate --duty nan --out " + Q(s.out("t.csv"))), 2,
              {"--duty", "expected a fraction"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CompensateNanVelocity) {
  Scratch s("rel_velocity");
  ExpectError(Fgc("compensate --velocity-mm-s nan --out " + Q(s.out("t.csv"))), 2,
              {"--velocity-mm-s", "expected a finite speed"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CompensateNegativeStepLength) {
  Scratch s("rel_step");
  ExpectError(Fgc("compensate --step-length-mm -5 --out " + Q(s.out("t.csv"))), 2,
              {"--step-length-mm", "expected a stroke >= 0 mm"});
  ExpectNoOutput(s.out());
}

// Flags that multiply the work are bounded, so a typo fails at once instead of running for
// hours (--period 8 / --tick 1e-7 = 8e7 ticks > 1e5).
TEST(Reliability, CompensateOnlineTinyTick) {
  Scratch s("rel_tick");
  ExpectError(Fgc("compensate --online --tick 1e-7 --out " + Q(s.out("t.csv"))), 2,
              {"--tick", "= 8e+07; expected at most 1e+05"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, SimulateTinyTick) {
  Scratch s("rel_sim_tick");
  ExpectError(Fgc("simulate --tick 1e-7 --out " + Q(s.out("sim"))), 2,
              {"--tick", "= 8e+07; expected at most 1e+05"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CompensateHugeSamplesPerPhase) {
  Scratch s("rel_spp");
  ExpectError(Fgc("compensate --samples-per-phase 100000000 --out " + Q(s.out("t.csv"))), 2,
              {"--samples-per-phase", "= 1e+08; expected at most 1e+04"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, SweepHugePoints) {
  Scratch s("rel_points");
  ExpectError(Fgc("sweep --points 100000000 --out " + Q(s.out())), 2,
              {"--points", "= 1e+08; expected at most 1e+05"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, SimulateOutIsAFile) {
  Scratch s("rel_out_file");
  WriteText(s.out("res"), "a file, not a directory\n");
  const CliResult r = Fgc("simulate --period 8 --tick 0.5 --out " + Q(s.out("res")));
  ExpectError(r, 1, {"cannot create directory", s.out("res")});
  EXPECT_EQ(FilesUnder(s.out()), std::vector<std::string>{"res"});
  EXPECT_EQ(ReadText(s.out("res")), "a file, not a directory\n");
}

TEST(Reliability, SweepUnknownSwingLeg) {
  Scratch s("rel_swing");
  ExpectError(Fgc("sweep --swing XX --out " + Q(s.out())), 2, {"--swing", "unknown leg 'XX'"});
  ExpectNoOutput(s.out());
}

// --- calibration --------------------------------------------------------------------------------

// Four cases on LF in one configuration, all loaded along +z: the loads are parallel.
std::string ParallelLoadExperiment(const Scratch& s) {
  const model::RobotModel truth = calib::testing::Ef1();
  calib::Experiment ex;
  ex.source_path = s.in("parallel.yaml");
  for (int k = 0; k < 4; ++k) {
    calib::BenchCase c;
    c.name = "c" + std::to_string(k);
    c.leg = "LF";
    c.leg_index = *truth.RequireLeg("LF");
    c.q_cmd_rad = Eigen::Vector3d(0.1, 0.2, -0.3);
    c.force_N = Eigen::Vector3d(0, 0, 0.5 * (k + 1));
    ex.cases.push_back(c);
  }
  calib::testing::Simulate(truth, 0.01, 7, &ex);
  EXPECT_TRUE(calib::SaveExperiment(ex, s.in("parallel.yaml")).ok());
  return s.in("parallel.yaml");
}

TEST(Reliability, CalibrateParallelLoadsUnidentifiable) {
  Scratch s("rel_parallel");
  const std::string ex = ParallelLoadExperiment(s);
  const CliResult r = Fgc("calibrate --robot " + Q(kRobot) + " --experiment " + Q(ex) + " --out " +
                          Q(s.out("fitted.yaml")) + " --report " + Q(s.out("report")));
  ExpectError(r, 1,
              {"parallel.yaml", "fitted parameters not identifiable from the 4 cases", "EI_",
               "expected loads in several directions"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateParallelLoadsAllowedWritesFlaggedFit) {
  Scratch s("rel_parallel_allowed");
  const std::string ex = ParallelLoadExperiment(s);
  const CliResult r = Fgc("calibrate --robot " + Q(kRobot) + " --experiment " + Q(ex) + " --out " +
                          Q(s.out("fitted.yaml")) + " --allow-unidentifiable");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(s.out("fitted.yaml")));
  EXPECT_NE(r.out.find("UNIDENTIFIABLE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fitted but NOT identifiable from the data"), std::string::npos) << r.out;
}

TEST(Reliability, CalibrateExperimentWrongType) {
  Scratch s("rel_exp_type");
  const std::string ex = ParallelLoadExperiment(s);
  std::string text = ReadText(ex);
  const std::size_t at = text.find("q_cmd_rad: [");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 12, "q_cmd_rad: [x, ");
  WriteText(ex, text);
  const CliResult r = Fgc("calibrate --experiment " + Q(ex) + " --out " + Q(s.out("fitted.yaml")));
  ExpectError(
      r, 1,
      {"parallel.yaml:" + std::to_string(LineOf(text, "[x, ")), "cases[0].q_cmd_rad", "expected"});
  ExpectNoOutput(s.out());
}

// Issue 12 item 3: a typo in an experiment key is an error naming file:line and the nearest
// valid key (before: silently ignored, e.g. gravity 9.81 instead of the intended value).
TEST(Reliability, CalibrateExperimentUnknownKeys) {
  Scratch s("rel_exp_unknown");
  const std::string head = "format_version: 1\n";
  const std::string c =
      "cases:\n  - name: p01\n    leg: LF\n    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, "
      "1]}\n"
      "    measured: {displacement_mm: [0, 0, 1], sigma_mm: [0.05, 0.05, 0.05]}\n";
  struct Typo {
    std::string text, line, key, suggestion;
  };
  const std::vector<Typo> typos = {
      {head + "gravty_mps2: 3\n" + c, "e.yaml:2", "gravty_mps2", "did you mean gravity_mps2?"},
      {head + c + "    refrence_load: {force_N: [0, 0, 0]}\n", "e.yaml:8", "cases[0].refrence_load",
       "did you mean reference_load?"},
      {head + c + "    lod_typo: 1\n", "e.yaml:8", "cases[0].lod_typo", "unknown key"},
      {head +
           "cases:\n  - name: p01\n    leg: LF\n    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, "
           "0, 1]}\n    measured: {displacement_mm: [0, 0, 1], sigmamm: [1, 1, 1]}\n",
       "e.yaml:7", "cases[0].measured.sigmamm", "did you mean sigma_mm?"},
  };
  for (const Typo& t : typos) {
    WriteText(s.in("e.yaml"), t.text);
    const CliResult r =
        Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml")));
    ExpectError(r, 1, {t.line, t.key, t.suggestion});
    ExpectNoOutput(s.out());
  }
}

// Issue 12 item 3: 200 YAML aliases of one case were 201 cases, silently weighted.
TEST(Reliability, CalibrateExperimentDuplicateCaseNames) {
  Scratch s("rel_exp_dup");
  std::string text =
      "format_version: 1\ncases:\n  - &c {name: p01, leg: LF, q_cmd_rad: [0, 0, 0], load: "
      "{force_N: "
      "[0, 0, 1]}, measured: {displacement_mm: [0, 0, 1], sigma_mm: [0.05, 0.05, 0.05]}}\n";
  for (int k = 0; k < 200; ++k) text += "  - *c\n";
  WriteText(s.in("e.yaml"), text);
  const CliResult r =
      Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml")));
  ExpectError(r, 1, {"e.yaml:3", "duplicate case name 'p01'", "expected unique names"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateExperimentMissingLoad) {
  Scratch s("rel_exp_key");
  WriteText(s.in("e.yaml"),
            "format_version: 1\ncases:\n  - name: p01\n    leg: LF\n    q_cmd_rad: [0, 0, 0]\n"
            "    measured: {displacement_mm: [0, 0, 1], sigma_mm: [0.05, 0.05, 0.05]}\n");
  const CliResult r =
      Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml")));
  ExpectError(r, 1, {"e.yaml:3", "cases[0].load", "missing"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateUnknownLegInCase) {
  Scratch s("rel_exp_leg");
  WriteText(s.in("e.yaml"),
            "format_version: 1\ncases:\n  - name: p01\n    leg: XX\n    q_cmd_rad: [0, 0, 0]\n"
            "    load: {force_N: [0, 0, 1]}\n"
            "    measured: {displacement_mm: [0, 0, 1], sigma_mm: [0.05, 0.05, 0.05]}\n");
  const CliResult r =
      Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml")));
  ExpectError(r, 1, {"e.yaml", "p01", "XX"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateFootTagMissingInCaseFrames) {
  Scratch s("rel_exp_video");
  // Tracks with poses: body tag 0 in frames 0-11, foot tag 10 only in frames 0-5 (lost when
  // the load went on).
  std::string csv =
      "frame,time_s,tag_id,cx_px,cy_px,c0x_px,c0y_px,c1x_px,c1y_px,c2x_px,c2y_px,c3x_px,c3y_px,"
      "margin,tx_mm,ty_mm,tz_mm,rx_rad,ry_rad,rz_rad,reproj_px\n";
  for (int f = 0; f < 12; ++f) {
    const std::string t = std::to_string(f / 10.0);
    csv +=
        std::to_string(f) + "," + t + ",0,50,50,45,55,55,55,55,45,45,45,80,-20,0,300,0,0,0,0.1\n";
    if (f < 6)
      csv +=
          std::to_string(f) + "," + t + ",10,90,50,85,55,95,55,95,45,85,45,80,20,0,300,0,0,0,0.1\n";
  }
  WriteText(s.in("tracks.csv"), csv);
  WriteText(s.in("e.yaml"),
            "format_version: 1\ntags: {family: tag36h11, foot_tag_size_mm: 12, foot_tag_id: 10, "
            "body_tag_ids: [0], body_R_group_rpy_deg: [0, 0, 0]}\ncases:\n  - name: p01\n"
            "    leg: LF\n    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n"
            "    video: {tracks: tracks.csv, unloaded_frames: [0, 5], loaded_frames: [6, 11]}\n");
  const CliResult r =
      Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml")));
  ExpectError(r, 1,
              {"tracks.csv", "case 'p01'", "frames 0-5 / 6-11", "foot tag 10",
               "not both seen in at least 3 frames"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateTracksFileMissing) {
  Scratch s("rel_exp_tracks");
  WriteText(s.in("e.yaml"),
            "format_version: 1\ntags: {family: tag36h11, foot_tag_size_mm: 12, foot_tag_id: 10, "
            "body_tag_ids: [0], body_R_group_rpy_deg: [0, 0, 0]}\ncases:\n  - name: p01\n"
            "    leg: LF\n    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n"
            "    video: {tracks: gone.csv, unloaded_frames: [0, 5], loaded_frames: [6, 11]}\n");
  const CliResult r =
      Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml")));
  ExpectError(r, 1, {"e.yaml: case 'p01': video.tracks: ", "gone.csv: cannot open file"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateExperimentRobotMissing) {
  Scratch s("rel_exp_robot");
  WriteText(s.in("e.yaml"),
            "format_version: 1\nrobot: nonexist.yaml\ncases:\n  - name: p01\n    leg: LF\n"
            "    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n"
            "    measured: {displacement_mm: [0, 0, 1], sigma_mm: [0.05, 0.05, 0.05]}\n");
  const CliResult r =
      Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml")));
  ExpectError(r, 1, {"nonexist.yaml", "cannot open robot file"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateMissingExperiment) {
  Scratch s("rel_exp_missing");
  ExpectError(
      Fgc("calibrate --experiment " + Q(s.in("none.yaml")) + " --out " + Q(s.out("fitted.yaml"))),
      1, {"none.yaml"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CalibrateBadLossFlag) {
  Scratch s("rel_loss");
  ExpectError(Fgc("calibrate --experiment x.yaml --out " + Q(s.out("o.yaml")) + " --loss foo"), 2,
              {"--loss", "expected huber, cauchy or none", "foo"});
  // Options::Validate() failures name the flag and the field (cli::ThrowIfInvalidOptions).
  ExpectError(
      Fgc("calibrate --experiment x.yaml --out " + Q(s.out("o.yaml")) + " --loss-scale-mm -0.5"), 2,
      {"--loss-scale-mm: expected a finite value > 0 mm, got -0.5 (option loss_scale_mm)"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, PlanExperimentZeroCases) {
  Scratch s("rel_plan");
  ExpectError(Fgc("plan-experiment --cases 0 --out " + Q(s.out("plan.yaml"))), 2,
              {"--cases: expected an integer >= 1, got 0 (option num_cases)"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, TrialsManifestMissingKey) {
  Scratch s("rel_trials");
  WriteText(s.in("trials.yaml"), "description: x\nconditions:\n  - name: fgc\n    label: FGC\n");
  const CliResult r =
      Fgc("analyse trials --manifest " + Q(s.in("trials.yaml")) + " --out " + Q(s.out()));
  ExpectError(r, 1, {"trials.yaml:3", "'trials'"});
  ExpectNoOutput(s.out());
}

// --- hostile names, outputs over inputs, terminal escapes (issue 12, hardening round 2) ---------

// Every record of the CSV at `path` has the header's number of fields; returns the records.
std::vector<std::vector<std::string>> ExpectRectangularCsv(const std::string& path) {
  const auto rows = test_csv::Rfc4180Records(ReadText(path));
  EXPECT_GE(rows.size(), 2u) << path;
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_EQ(rows[i].size(), rows[0].size()) << path << " record " << i;
  return rows;
}

TEST(Reliability, RobotNamesMustBeIdentifiers) {
  // Names end up in the C header, CSV columns and messages: the loader takes 1-32 of
  // [A-Za-z0-9_-] and names the key and its line for anything else.
  struct Case {
    std::string from, to, key;
  };
  const std::vector<Case> cases = {
      {"  - name: LF\n", "  - name: 'LF\", \"X\"}; int pwned = 1; static const char* q[] = {\"'\n",
       "legs[0].name"},
      {"name: EF-I\n", "name: '*/ #include \"/etc/passwd\" /*'\n", "name"},
      {"{name: link2,", "{name: 'link,2',", "legs[0].links[1].name"},
      {"{name: q3,", "{name: q 3,", "legs[0].joints[2].name"},
      {"  - name: RF\n", "  - name: " + std::string(33, 'R') + "\n", "legs[1].name"},
  };
  for (const Case& c : cases) {
    Scratch s("rel_names");
    const std::string robot = RobotWith(s, c.from, c.to);
    const int line = LineOf(ReadText(robot), c.to);
    const CliResult r =
        Fgc("compensate --robot " + Q(robot) + " --format c-header --out " + Q(s.out("table.h")));
    ExpectError(r, 1,
                {"robot.yaml:" + std::to_string(line) + ": " + c.key +
                 ": expected a name of 1-32 letters, digits, '_' or '-'"});
    ExpectNoOutput(s.out());
  }
}

TEST(Reliability, WeirdInputFileNameKeepsCsvColumns) {
  // The file name is a column of the analysis CSVs: quoted (RFC 4180), never a column shift.
  Scratch s("rel_weird_name");
  const std::string name = "we,ird\"name.csv";
  fs::copy_file(kData + "/samples/dltdv/data_10xypts.csv", s.in(name));
  CliResult r = Fgc("analyse track --fgc " + Q(s.in(name)) + " --fps 60 --no-plot --out " +
                    Q(s.out("track")));
  ASSERT_EQ(r.code, 0) << r.err;
  auto rows = ExpectRectangularCsv(s.out("track/track_series.csv"));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[0].size(), 9u);
  EXPECT_EQ(rows[1][0], name);
  EXPECT_EQ(nlohmann::json::parse(ReadText(s.out("track/track.json")))["files"].count(name), 1u);

  fs::copy_file(kData + "/samples/imu/XYZ_no_1.csv", s.in("imu " + name));
  r = Fgc("analyse attitude --no-fgc " + Q(s.in("imu " + name)) + " --no-plot --out " +
          Q(s.out("attitude")));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"attitude/attitude_series.csv", "attitude/attitude_cycles.csv"}) {
    rows = ExpectRectangularCsv(s.out(f));
    ASSERT_GE(rows.size(), 2u) << f;
    EXPECT_EQ(rows[1][0], "imu " + name) << f;
  }

  // A file name that is not UTF-8 (Latin-1 e): the JSON key gets U+FFFD instead of the dump
  // failing (was: exit 1, "[json.exception.type_error.316] invalid UTF-8 byte").
  fs::copy_file(kData + "/samples/dltdv/data_10xypts.csv", s.in("caf\xe9.csv"));
  r = Fgc("analyse track --fgc " + Q(s.in("caf\xe9.csv")) + " --fps 60 --no-plot --out " +
          Q(s.out("latin1")));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadText(s.out("latin1/track.json")));
  EXPECT_EQ(j["files"].count("caf\xef\xbf\xbd.csv"), 1u) << j["files"].dump();
}

// `command` (with {} for the output path) must refuse each of `outputs` (all naming `input`):
// exit 2 naming `flag`, the input byte-identical afterwards, no file added beside it.
void ExpectOutputOverInputRefused(const std::string& command, const std::string& flag,
                                  const std::string& input, const std::vector<std::string>& outputs,
                                  const std::string& cwd) {
  const std::string before = ReadText(input);
  ASSERT_FALSE(before.empty()) << input;
  const std::vector<std::string> files_before = FilesUnder(fs::path(input).parent_path());
  for (const std::string& out : outputs) {
    std::string args = command;
    args.replace(args.find("{}"), 2, Q(out));
    const CliResult r = cli_test::Run(args, kTimeoutS, cwd);
    ExpectError(r, 2, {flag + ": " + out, "writing it would destroy the input"});
    EXPECT_EQ(ReadText(input), before) << "input changed by --out " << out;
    EXPECT_EQ(FilesUnder(fs::path(input).parent_path()), files_before) << out;
  }
}

// The same file as `in/<name>` under four other names: itself, ./name (relative to in/), a
// symlink and a hard link (made here, in in/).
std::vector<std::string> SameFileNames(const Scratch& s, const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  fs::create_symlink(s.in(name), s.in("symlink" + ext));
  fs::create_hard_link(s.in(name), s.in("hardlink" + ext));
  return {s.in(name), "./" + name, s.in("symlink" + ext), s.in("hardlink" + ext)};
}

TEST(Reliability, TrackOutIsTheInputVideo) {
  Scratch s("rel_out_video");
  const std::string v = Synth(s, OneTagScene(4), "clip.avi");
  fs::remove(s.in("clip_truth.csv"));
  fs::remove(s.in("scene.yaml"));
  const std::vector<std::string> outs = SameFileNames(s, "clip.avi");
  ExpectOutputOverInputRefused("track clip.avi --out {}", "--out", v, outs, s.in(""));
  ExpectOutputOverInputRefused("track clip.avi --out t.csv --plot {}", "--plot", v, {outs[1]},
                               s.in(""));
}

TEST(Reliability, CompensateOutIsTheRobot) {
  Scratch s("rel_out_robot");
  fs::copy_file(kRobot, s.in("robot.yaml"));
  ExpectOutputOverInputRefused("compensate --robot robot.yaml --period 8 --out {}", "--out",
                               s.in("robot.yaml"), SameFileNames(s, "robot.yaml"), s.in(""));
}

TEST(Reliability, CalibrateOutIsTheExperiment) {
  Scratch s("rel_out_experiment");
  const std::string ex = ParallelLoadExperiment(s);  // in/parallel.yaml
  fs::copy_file(kRobot, s.in("robot.yaml"));
  // --allow-unidentifiable: without the check the fit is written, over the input.
  const std::vector<std::string> outs = SameFileNames(s, "parallel.yaml");
  ExpectOutputOverInputRefused(
      "calibrate --robot robot.yaml --experiment parallel.yaml --allow-unidentifiable --out {}",
      "--out", ex, outs, s.in(""));
  ExpectOutputOverInputRefused(
      "calibrate --robot robot.yaml --experiment parallel.yaml --allow-unidentifiable --out {}",
      "--out", s.in("robot.yaml"), {"./robot.yaml"}, s.in(""));
}

TEST(Reliability, TerminalEscapesInDataAreQuoted) {
  // A CSV cell with an OSC title sequence and "clear screen": the error shows \x1b, the terminal
  // never gets the raw bytes. Printable UTF-8 (the file name) stays as is.
  Scratch s("rel_escapes");
  const std::string feet = s.in(
      "f\xc3\xbc\xc3\x9f"
      "e.csv");  // füße.csv
  WriteText(feet,
            "leg,x_m,y_m,z_m\nRF,0.1,-0.1,0\nLH,\x1b]0;pwn\x07\x1b[2J,0.1,0\nRH,-0.1,-0.1,0\n");
  const CliResult r = Fgc("distribute --stance RF,LH,RH --feet " + Q(feet));
  ExpectError(r, 1, {feet + ":3", "column 'x_m'", "got '\\x1b]0;pwn\\x07\\x1b[2J'"});
  // A UTF-8-encoded C1 control (U+009B, CSI) and a byte that is not UTF-8 (Latin-1 e in a
  // file name) are quoted too.
  WriteText(feet,
            "leg,x_m,y_m,z_m\nRF,\xc2\x9b"
            "2J,-0.1,0\n");
  const CliResult c1 = Fgc("distribute --stance RF --feet " + Q(feet));
  ExpectError(c1, 1, {"got '\\xc2\\x9b2J'"});
  const CliResult latin1 = Fgc("distribute --stance RF --feet " + Q(s.in("caf\xe9.csv")));
  ExpectError(latin1, 1, {s.in("caf\\xe9.csv")});
  for (const CliResult* x : {&r, &c1, &latin1})
    for (std::size_t i = 0; i < x->err.size(); ++i) {
      const auto c = static_cast<unsigned char>(x->err[i]);
      EXPECT_FALSE(
          (c < 0x20 && c != '\n') || c == 0x7f || c == 0xe9 ||
          (c == 0xc2 && i + 1 < x->err.size() && static_cast<unsigned char>(x->err[i + 1]) < 0xa0))
          << "raw control byte " << static_cast<int>(c) << " on stderr: " << x->err;
    }
}

TEST(Reliability, OutIsAnExistingFolder) {
  // The rename's own reason, not the errno of the temp file's cleanup ("Success").
  Scratch s("rel_out_folder");
  const CliResult r = Fgc("compensate --period 8 --out " + Q(s.out()));
  ExpectError(r, 1, {"cannot move output into place: " + s.out() + ": Is a directory"});
  EXPECT_EQ(r.err.find("Success"), std::string::npos) << r.err;
  ExpectNoOutput(s.out());
  EXPECT_EQ(FilesUnder(s.dir.path()), std::vector<std::string>{}) << "temporary left behind";
}

TEST(Reliability, EmptyFlagValue) {
  Scratch s("rel_out_empty");
  for (const char* args : {"compensate --period 8 --out ''", "track '' --out t.csv",
                           "compensate --robot '' --out t.csv"}) {
    const CliResult r = cli_test::Run(args, kTimeoutS, s.out());
    ExpectError(r, 2, {"got an empty value", "expected a file name or value"});
    ExpectNoOutput(s.out());
    EXPECT_EQ(FilesUnder(s.dir.path()), std::vector<std::string>{}) << args;
  }
  EXPECT_NE(Fgc("compensate --period 8 --out ''").err.find("--out: got an empty value"),
            std::string::npos);
}

// --- all-or-nothing outputs, interrupts, failed figures --------------------------------------

// Every entry under `dir` (files and folders, hidden ones too), relative names.
std::vector<std::string> EntriesUnder(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + " ";
  return s;
}

// Sets an environment variable for the fgc runs of one scope (restores the old value).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// An executable /bin/sh script standing in for python3 (FGC_PYTHON): it gets the plot script and
// its arguments.
std::string FakePython(const Scratch& s, const std::string& name, const std::string& body) {
  const std::string p = s.in(name);
  WriteText(p, "#!/bin/sh\n" + body);
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

// A 25-line Python traceback on stderr, exit 1 (what a missing matplotlib prints).
std::string FailingPython(const Scratch& s) {
  std::string body = "echo 'Traceback (most recent call last):' >&2\n";
  for (int i = 0; i < 23; ++i)
    body += "echo '  File \"plot.py\", line " + std::to_string(i) + "' >&2\n";
  body += "echo \"ModuleNotFoundError: No module named 'matplotlib'\" >&2\nexit 1\n";
  return FakePython(s, "failing_python.sh", body);
}

// Writes its pid to $FGC_TEST_MARKER, then sleeps (a figure step that takes a while).
std::string SleepingPython(const Scratch& s) {
  return FakePython(s, "sleeping_python.sh",
                    "echo $$ > \"$FGC_TEST_MARKER.tmp\"\n"
                    "mv \"$FGC_TEST_MARKER.tmp\" \"$FGC_TEST_MARKER\"\n"
                    "exec sleep 30\n");
}

// A 320x240 clip of tags 0 and 1 side by side, and the camera that sees them (for poses).
std::string TwoTagClip(const Scratch& s) {
  vision::CameraModel cam;
  cam.width = 320, cam.height = 240, cam.fx = cam.fy = 280, cam.cx = 159.5, cam.cy = 119.5;
  EXPECT_TRUE(vision::SaveCamera(s.in("cam.yaml"), cam).ok());
  return Synth(s,
               "camera: {width: 320, height: 240, fx: 280, fy: 280, cx: 159.5, cy: 119.5}\n"
               "fps: 10\nframes: 3\ntags:\n"
               "  - {id: 0, size_mm: 30, pose: {t_mm: [-25, 0, 150]}}\n"
               "  - {id: 1, size_mm: 30, pose: {t_mm: [25, 0, 150]}}\n",
               "clip.avi");
}

// Issue 12 item 7: commands with several outputs commit them together (util::OutputSet); each
// destination is checked before the work, so a bad one fails at once with nothing written.
TEST(Reliability, CalibrateReportIsAFileLeavesNoFit) {
  Scratch s("rel_report_file");
  const std::string ex = ParallelLoadExperiment(s);
  WriteText(s.out("rep"), "a file, not a folder\n");
  const CliResult r =
      Fgc("calibrate --robot " + Q(kRobot) + " --experiment " + Q(ex) + " --out " +
          Q(s.out("fitted.yaml")) + " --report " + Q(s.out("rep")) + " --allow-unidentifiable");
  ExpectError(r, 1, {"cannot create directory: " + s.out("rep"), "Not a directory"});
  EXPECT_EQ(EntriesUnder(s.out()), std::vector<std::string>{"rep"});  // no fitted.yaml, no temp
  EXPECT_EQ(ReadText(s.out("rep")), "a file, not a folder\n");
}

TEST(Reliability, TrackGroupsOutUnwritableLeavesNoTracks) {
  Scratch s("rel_groups_out");
  const std::string v = TwoTagClip(s);
  const CliResult r = Fgc("track " + Q(v) + " --camera " + Q(s.in("cam.yaml")) +
                          " --tag-size-mm 30 --group body=0,1 --out " + Q(s.out("t.csv")) +
                          " --groups-out /proc/fgc_groups.csv");
  ExpectError(r, 1, {"cannot open output file for writing: /proc/fgc_groups.csv"});
  EXPECT_EQ(Join(EntriesUnder(s.out())), "");
  EXPECT_FALSE(fs::exists("/proc/fgc_groups.csv"));
}

TEST(Reliability, TrackPointsOverlayUnwritableLeavesNoCsv) {
  Scratch s("rel_overlay_out");
  const std::string v = TwoTagClip(s);
  const CliResult r = Fgc("track-points " + Q(v) + " --seed 0:159:119 --out " + Q(s.out("xy.csv")) +
                          " --overlay /proc/fgc_overlay.avi");
  ExpectError(r, 1, {"cannot open output file for writing: /proc/fgc_overlay.avi"});
  EXPECT_EQ(Join(EntriesUnder(s.out())), "");
}

TEST(Reliability, TagSheetPngUnwritableLeavesNoSvg) {
  Scratch s("rel_png_out");
  const CliResult r =
      Fgc("tag-sheet --ids 0,1 --out " + Q(s.out("t.svg")) + " --png /proc/fgc_tags.png");
  ExpectError(r, 1, {"cannot open output file for writing: /proc/fgc_tags.png"});
  EXPECT_EQ(Join(EntriesUnder(s.out())), "");
}

// A file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) stands in for a full disk: the 17 kB CSV
// and the JSON fit under 40 kB, the ~100 kB figure does not (matplotlib's savefig fails; without
// matplotlib the figure fails anyway); under 8 kB the CSV itself cannot be written.
TEST(Reliability, SimulateDiskFullLeavesNothing) {
  Scratch s("rel_disk_full");
  for (const long long limit : {40000LL, 8000LL}) {
    SCOPED_TRACE("file size limit " + std::to_string(limit));
    cli_test::Background::Options o;
    o.file_size_limit = limit;
    cli_test::Background bg({"simulate", "--period", "8", "--out", s.out("sim")}, o);
    const CliResult r = bg.Wait(kTimeoutS);
    ExpectError(r, 1, {s.out("sim") + "/fgc_simulate."});
    EXPECT_EQ(r.err.find(".tmp."), std::string::npos) << "names a temporary: " << r.err;
    EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
    EXPECT_EQ(Join(EntriesUnder(s.out())), "");
  }
}

// Issue 12 item 8: an overlay cut short by a full disk (a file-size limit stands in) was an
// unplayable mp4 ("moov atom not found") published with exit 0; the written video is now read
// back, and the run fails with nothing left.
TEST(Reliability, TrackPointsOverlayOnAFullDiskFails) {
  Scratch s("rel_overlay_full");
  WriteText(s.in("sc.yaml"),
            "camera: {width: 320, height: 240, hfov_deg: 60}\nfps: 10\nframes: 60\ntags:\n"
            "  - {id: 0, size_mm: 40, pose: {t_mm: [0, 0, 300]}}\n");
  ASSERT_EQ(Fgc("synth --scene " + Q(s.in("sc.yaml")) + " --out " + Q(s.in("clip.avi"))).code, 0);
  cli_test::Background::Options o;
  o.file_size_limit = 30000;  // the xypts CSV (~1.3 kB) fits, the overlay does not
  cli_test::Background bg({"track-points", s.in("clip.avi"), "--seed", "0:159:119", "--out",
                           s.out("xy.csv"), "--overlay", s.out("ov.mp4")},
                          o);
  const CliResult r = bg.Wait(kTimeoutS);
  ExpectError(r, 1, {s.out("ov.mp4"), "does not read back"});
  EXPECT_EQ(Join(EntriesUnder(s.out())), "");
}

// Issue 12 item 9: SIGINT / SIGTERM stop the run (and a running child), remove unfinished
// outputs and exit 130 / 143.
TEST(Reliability, SynthInterruptedLeavesNoTemporaries) {
  Scratch s("rel_synth_int");
  WriteText(s.in("long.yaml"),
            "camera: {width: 1280, height: 720, hfov_deg: 60}\nfps: 10\nframes: 2000\ntags:\n"
            "  - {id: 0, size_mm: 30, pose: {t_mm: [0, 0, 200]}}\n");
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig == SIGINT ? "SIGINT" : "SIGTERM");
    cli_test::Background bg(
        {"synth", "--scene", s.in("long.yaml"), "--out", s.out("s_INT.avi"), "--supersample", "4"});
    // Wait until the hidden temporary video exists, then interrupt.
    ASSERT_TRUE(bg.WaitFor([&] { return !EntriesUnder(s.out()).empty(); }, 30));
    bg.Signal(sig, /*group=*/false);
    const CliResult r = bg.Wait(kTimeoutS);
    EXPECT_EQ(r.code, 128 + sig) << r.err;
    EXPECT_NE(
        r.err.find(std::string("fgc: interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM")),
        std::string::npos)
        << r.err;
    EXPECT_EQ(Join(EntriesUnder(s.out())), "");
  }
}

// `fgc demo` writes into a staging folder beside --out and swaps it in at the end: interrupted
// in the chain (synth/track) or in a figure step (FGC_PYTHON sleeps), an earlier demo's folder
// is left exactly as it was, with no staging folder beside it.
TEST(Reliability, DemoInterruptedKeepsTheOldFolder) {
  Scratch s("rel_demo_int");
  const std::string old_summary = "{\"acceptance\": {\"passed\": true}}\n";
  fs::create_directories(s.out("demo"));
  WriteText(s.out("demo/summary.json"), old_summary);
  WriteText(s.out("demo/plan.yaml"), "# the old plan\n");
  const std::string marker = s.in("figure_started");
  const std::vector<std::string> demo = {"demo",
                                         "--skip-samples",
                                         "--skip-soft-servo",
                                         "--cases",
                                         "6",
                                         "--frames",
                                         "3",
                                         "--width",
                                         "960",
                                         "--height",
                                         "540",
                                         "--supersample",
                                         "1",
                                         "--out",
                                         s.out("demo")};
  for (const bool in_figure : {false, true}) {
    SCOPED_TRACE(in_figure ? "interrupted in a figure step" : "interrupted in the chain");
    cli_test::Background::Options o;
    o.env = {{"FGC_PYTHON", SleepingPython(s)}, {"FGC_TEST_MARKER", marker}};
    cli_test::Background bg(demo, o);
    ASSERT_TRUE(bg.WaitFor(
        [&] {
          return in_figure ? fs::exists(marker)
                           : bg.err().find("demo: track:") != std::string::npos;
        },
        kTimeoutS))
        << bg.err();
    bg.Signal(SIGINT, /*group=*/true);  // Ctrl-C: fgc and the figure script get it
    const CliResult r = bg.Wait(kTimeoutS);
    EXPECT_EQ(r.code, 130) << r.err;
    EXPECT_EQ(Join(EntriesUnder(s.out())), "demo demo/plan.yaml demo/summary.json ");
    EXPECT_EQ(ReadText(s.out("demo/summary.json")), old_summary);
    EXPECT_EQ(ReadText(s.out("demo/plan.yaml")), "# the old plan\n");
    fs::remove(marker);
  }
}

// A figure script interrupted: Ctrl-C (fgc and the script get SIGINT), SIGTERM to fgc alone
// (fgc stops the script), and the script alone killed by SIGINT. Each: exit 130 / 143, nothing
// written, the script no longer runs.
TEST(Reliability, FigureScriptInterrupted) {
  Scratch s("rel_figure_int");
  const std::string v = TwoTagClip(s);
  const std::string marker = s.in("figure_started");
  struct Case {
    const char* name;
    int sig;
    bool group;
  };
  for (const Case& c : {Case{"Ctrl-C", SIGINT, true}, Case{"SIGTERM to fgc", SIGTERM, false},
                        Case{"SIGINT to the script", SIGINT, false}}) {
    SCOPED_TRACE(c.name);
    const bool script_only = std::string(c.name) == "SIGINT to the script";
    cli_test::Background::Options o;
    o.env = {{"FGC_PYTHON", SleepingPython(s)}, {"FGC_TEST_MARKER", marker}};
    cli_test::Background bg({"track", v, "--out", s.out("t.csv"), "--plot", s.out("t.png")}, o);
    ASSERT_TRUE(bg.WaitFor([&] { return fs::exists(marker); }, kTimeoutS)) << bg.err();
    const pid_t script = std::stoi(ReadText(marker));
    if (script_only)
      ::kill(script, SIGINT);
    else
      bg.Signal(c.sig, c.group);
    const CliResult r = bg.Wait(kTimeoutS);
    EXPECT_EQ(r.code, 128 + c.sig) << r.err;
    EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.out, "");  // (no JSON: the run did not finish)
    EXPECT_EQ(Join(EntriesUnder(s.out())), "");
    // The script is gone (not even a zombie once fgc, its parent, has exited).
    // Up to 10 s: on a loaded 2-core machine (ctest -j2 beside other builds) the kill and the
    // exit of the script can take seconds to show in /proc.
    bool gone = false;
    for (int i = 0; i < 500 && !gone; ++i) {
      const std::string stat = ReadText("/proc/" + std::to_string(script) + "/stat");
      gone = stat.empty() || stat.find(") Z") != std::string::npos;
      if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_TRUE(gone) << "figure script " << script << " still runs";
    fs::remove(marker);
  }
}

// Issue 12 item 10: a figure that fails is one line naming the figure and the reason (the last
// line of the script's output), exit 1, nothing written; FGC_VERBOSE=1 shows the whole output;
// simulate/sweep --no-plot need no python.
TEST(Reliability, FigureScriptFailsWithOneLine) {
  Scratch s("rel_figure_fail");
  const std::string v = TwoTagClip(s);
  ScopedEnv python("FGC_PYTHON", FailingPython(s));
  const std::string reason = "ModuleNotFoundError: No module named 'matplotlib'";
  {
    const CliResult r = Fgc("simulate --period 8 --out " + Q(s.out("sim")));
    ExpectError(r, 1, {"figure " + s.out("sim") + "/fgc_simulate.png", reason, "--no-plot"});
    EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
    EXPECT_EQ(Join(EntriesUnder(s.out())), "");
  }
  {
    const CliResult r = Fgc("sweep --points 3 --out " + Q(s.out("sweep")));
    ExpectError(r, 1, {"figure " + s.out("sweep") + "/fgc_sweep.png", reason});
    EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
    EXPECT_EQ(Join(EntriesUnder(s.out())), "");
  }
  {
    const CliResult r =
        Fgc("track " + Q(v) + " --out " + Q(s.out("t.csv")) + " --plot " + Q(s.out("t.png")));
    ExpectError(r, 1, {"figure " + s.out("t.png"), "vision_tracks.py failed", reason});
    EXPECT_EQ(Join(EntriesUnder(s.out())), "");
  }
  {
    ScopedEnv verbose("FGC_VERBOSE", "1");
    const CliResult r = Fgc("simulate --period 8 --out " + Q(s.out("sim")));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("Traceback (most recent call last):"), std::string::npos) << r.err;
    EXPECT_EQ(Join(EntriesUnder(s.out())), "");
  }
  {
    const CliResult r = Fgc("simulate --period 8 --no-plot --out " + Q(s.out("sim")));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find("wrote " + s.out("sim") + "/fgc_simulate.{csv,json}\n"), std::string::npos)
        << r.out;
    EXPECT_EQ(Join(EntriesUnder(s.out())), "sim sim/fgc_simulate.csv sim/fgc_simulate.json ");
  }
}

// --- input files that are not files, too big, or garbage (issue 12 item 11) --------------------
// Every CSV and YAML input is checked before it is read (util::CheckInputFile): /dev/zero as a
// robot or CSV used to run out of memory (std::bad_alloc after 10-19 s, without the file's
// name), and CSVs are read as a stream, so the first bad line fails at once.

// Runs `args`; the wall time in seconds goes to *seconds.
CliResult FgcTimed(const std::string& args, double* seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  CliResult r = Fgc(args);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

TEST(Reliability, DevZeroAndUrandomAsInputsAreRejectedAtOnce) {
  Scratch s("rel_dev_inputs");
  for (const std::string dev : {"/dev/zero", "/dev/urandom"}) {
    const std::string chr = dev + ": not a regular file (a character device); expected ";
    struct Case {
      std::string args, flag, what;
    };
    const std::vector<Case> cases = {
        {"analyse track --no-fgc " + dev + " --fps 30 --no-plot --out " + Q(s.out("t")), "--no-fgc",
         "a track CSV"},
        {"analyse attitude --fgc " + dev + " --no-plot --out " + Q(s.out("a")), "--fgc",
         "an IMU log (CSV)"},
        {"leg-solve --robot " + dev + " --leg RF --target 0.115,-0.090,-0.030", "--robot",
         "a robot file (YAML)"},
        {"distribute --stance RF,LH,RH --feet " + dev, "--feet", "a CSV file"},
        {"calibrate --experiment " + dev + " --out " + Q(s.out("fit.yaml")), "--experiment",
         "an experiment file (YAML)"},
        {"analyse trials --manifest " + dev + " --no-plot --out " + Q(s.out("tr")), "--manifest",
         "a trial manifest (YAML)"},
        {"synth --scene " + dev + " --out " + Q(s.out("v.avi")), "--scene", "a scene file"},
    };
    for (const Case& c : cases) {
      SCOPED_TRACE(c.args);
      double seconds = 0;
      const CliResult r = FgcTimed(c.args, &seconds);
      ExpectError(r, 2, {c.flag + ": " + chr + c.what});
      EXPECT_LT(seconds, 5.0);  // was 10-19 s, then std::bad_alloc
    }
  }
  ExpectNoOutput(s.out());
}

TEST(Reliability, DirectoryAndFifoAsInputs) {
  Scratch s("rel_dir_fifo");
  const std::string dir = s.in("logs");
  fs::create_directories(dir);
  ExpectError(Fgc("analyse attitude --no-fgc " + Q(dir) + " --no-plot --out " + Q(s.out())), 2,
              {"--no-fgc: " + dir + ": not a regular file (a directory); expected an IMU log"});
  ExpectError(LegSolve(dir), 2, {dir + ": not a regular file (a directory)"});
  // A FIFO nobody writes to: opening it for reading would block for ever.
  const std::string fifo = s.in("robot.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  double seconds = 0;
  const CliResult r =
      FgcTimed("leg-solve --robot " + Q(fifo) + " --leg RF --target 0.115,-0.090,-0.030", &seconds);
  ExpectError(r, 2, {"--robot: " + fifo + ": not a regular file (a FIFO (named pipe))"});
  EXPECT_LT(seconds, 5.0);
  ExpectNoOutput(s.out());
}

// A file named inside another input (the experiment's robot:, a case's video.tracks) is checked
// by its loader: exit 1, naming the file.
TEST(Reliability, NonRegularFileNamedByAnExperiment) {
  Scratch s("rel_exp_dev");
  WriteText(s.in("e.yaml"),
            "format_version: 1\nrobot: /dev/zero\ncases:\n  - name: p01\n    leg: LF\n"
            "    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n"
            "    measured: {displacement_mm: [0, 0, 1], sigma_mm: [0.05, 0.05, 0.05]}\n");
  ExpectError(
      Fgc("calibrate --experiment " + Q(s.in("e.yaml")) + " --out " + Q(s.out("fitted.yaml"))), 1,
      {"/dev/zero: not a regular file (a character device); expected a robot file"});
  WriteText(s.in("t.yaml"),
            "format_version: 1\ntags: {family: tag36h11, foot_tag_size_mm: 12, foot_tag_id: 10, "
            "body_tag_ids: [0], body_R_group_rpy_deg: [0, 0, 0]}\ncases:\n  - name: p01\n"
            "    leg: LF\n    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n"
            "    video: {tracks: /dev/urandom, unloaded_frames: [0, 5], loaded_frames: [6, 11]}\n");
  ExpectError(
      Fgc("calibrate --experiment " + Q(s.in("t.yaml")) + " --out " + Q(s.out("fitted.yaml"))), 1,
      {"/dev/urandom: not a regular file (a character device); expected an `fgc track` CSV"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, CsvLineLongerThanTheLimit) {
  Scratch s("rel_csv_long_line");
  // 2 MiB without a line end on line 2 (binary junk, or a file with another line end).
  WriteText(s.in("long.csv"), "pt1_cam1_X,pt1_cam1_Y\n" + std::string(2 << 20, '1'));
  ExpectError(AnalyseTrack(s, s.in("long.csv")), 1,
              {"long.csv:2: line longer than 1 MiB (1048576 bytes) without a line end",
               "expected a text CSV file with lines up to 1 MiB"});
  ExpectNoOutput(s.out());
}

TEST(Reliability, LargeGarbageCsvFailsAtTheFirstBadLine) {
  Scratch s("rel_csv_garbage");
  // 50 MB: a valid header, a bad cell on line 2, then text garbage (base64-like lines). The whole
  // file used to be read and split into string cells first (100 MB: 15 s, 1.5 GB).
  std::mt19937 rng(11);
  const char* const kChars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/,";
  std::string text = "pt1_cam1_X,pt1_cam1_Y\n1255.04,garbage!\n";
  text.reserve(50u << 20);
  while (text.size() < (50u << 20)) {
    for (int i = 0; i < 99; ++i) text += kChars[rng() % 65];
    text += '\n';
  }
  WriteText(s.in("garbage.csv"), text);
  double seconds = 0;
  CliResult r = FgcTimed("analyse track --no-fgc " + Q(s.in("garbage.csv")) +
                             " --fps 30 --no-plot --out " + Q(s.out()),
                         &seconds);
  ExpectError(r, 1, {"garbage.csv:2: column 'pt1_cam1_Y': expected a number, got 'garbage!'"});
  EXPECT_LT(seconds, 3.0);
  // Binary garbage after a valid line 2: the error names line 3 (the first line read that is not
  // UTF-8 text), not a byte of the whole file.
  std::string bin = "pt1_cam1_X,pt1_cam1_Y\n1255.04,633.41\n";
  for (int i = 0; i < (4 << 20); ++i) bin += static_cast<char>(rng() & 0xff);
  WriteText(s.in("binary.csv"), bin);
  r = FgcTimed(
      "analyse track --no-fgc " + Q(s.in("binary.csv")) + " --fps 30 --no-plot --out " + Q(s.out()),
      &seconds);
  ExpectError(r, 1, {"binary.csv:3: "});
  EXPECT_TRUE(r.err.find("NUL byte") != std::string::npos ||
              r.err.find("not valid UTF-8") != std::string::npos)
      << r.err;
  ExpectNoOutput(s.out());
}

TEST(Reliability, InputSizeLimits) {
  Scratch s("rel_size_limit");
  std::string csv = "pt1_cam1_X,pt1_cam1_Y\n";
  for (int i = 0; i < 400; ++i)
    csv += std::to_string(1000 + i) + ".25," + std::to_string(600 + i % 7) + ".5\n";  // 6 kB
  WriteText(s.in("t.csv"), csv);
  const std::string size = std::to_string(csv.size());
  {
    // FGC_MAX_INPUT_BYTES replaces the limits (2 GiB for CSV streams, 16 MiB for YAML), so the
    // check can be tested without a 2 GiB file.
    ScopedEnv limit("FGC_MAX_INPUT_BYTES", "4096");
    ExpectError(AnalyseTrack(s, s.in("t.csv")), 2,
                {"--no-fgc: " + s.in("t.csv") + ": ",
                 " (" + size +
                     " bytes) is over the 4 KiB "
                     "limit for a track CSV",
                 "FGC_MAX_INPUT_BYTES=<bytes> raises the limit"});
    // The bundled robot (7 kB) is not a flag: its loader says it (exit 1).
    ExpectError(Fgc("leg-solve --leg RF --target 0.115,-0.090,-0.030"), 1,
                {"ef1.yaml: ", "is over the 4 KiB limit for a robot file (YAML)"});
    ExpectError(LegSolve(kRobot), 2, {"--robot: " + kRobot + ": ", "over the 4 KiB limit"});
  }
  {
    ScopedEnv limit("FGC_MAX_INPUT_BYTES", "8192");
    const CliResult ok = AnalyseTrack(s, s.in("t.csv"));
    EXPECT_EQ(ok.code, 0) << ok.err;
  }
  {
    ScopedEnv limit("FGC_MAX_INPUT_BYTES", "2GB");
    ExpectError(AnalyseTrack(s, s.in("t.csv")), 2,
                {"FGC_MAX_INPUT_BYTES: expected a whole number of bytes > 0, got '2GB'"});
  }
}

}  // namespace
}  // namespace fgc
