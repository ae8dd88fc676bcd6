// VideoSource: videos and image folders, frame ranges, and the errors for
// missing, non-video, truncated and unreadable inputs.
#include "fgc/vision/frame_prefetch.h"
#include "fgc/vision/video_source.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace fgc::vision {
namespace {
namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("fgc_vs_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// Frame i shows its own index as a grey level, so a test can see which frame it got.
cv::Mat NumberedFrame(int i) {
  cv::Mat m(48, 64, CV_8UC3, cv::Scalar::all(10 + 8 * i));
  return m;
}

std::string WriteMjpg(const std::string& dir, int n, double fps) {
  std::string path = dir + "/v.avi";
  cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                    cv::Size(64, 48));
  EXPECT_TRUE(w.isOpened());
  for (int i = 0; i < n; ++i) w.write(NumberedFrame(i));
  w.release();
  return path;
}

TEST(VideoSource, ReadsVideoWithIndexTimeAndRange) {
  std::string dir = TempDir("video");
  std::string path = WriteMjpg(dir, 12, 25.0);
  VideoSourceOptions opt;
  opt.first_frame = 3;
  opt.last_frame = 7;
  opt.grey = true;
  auto src = VideoSource::Open(path, opt);
  ASSERT_TRUE(src.ok()) << src.status().message();
  EXPECT_DOUBLE_EQ(src->fps(), 25.0);
  EXPECT_EQ(src->width(), 64);
  EXPECT_EQ(src->height(), 48);
  EXPECT_EQ(src->announced_frame_count(), 12);
  EXPECT_EQ(src->range_frame_count(), 5);
  Frame f;
  std::vector<int64_t> got;
  util::Status s;
  while ((s = src->Read(&f)).ok()) {
    got.push_back(f.index);
    EXPECT_EQ(f.image.type(), CV_8UC1);
    EXPECT_NEAR(f.time_s, f.index / 25.0, 1e-12);
    // The grey level identifies the frame (JPEG keeps a flat grey to +-2).
    EXPECT_NEAR(cv::mean(f.image)[0], 10 + 8 * f.index, 3.0) << "frame " << f.index;
  }
  EXPECT_EQ(s.code(), util::StatusCode::kNotFound);
  EXPECT_EQ(got, (std::vector<int64_t>{3, 4, 5, 6, 7}));
  fs::remove_all(dir);
}

// Variable frame rate (issue 12 item 12): 30 frames at 30 fps then 15 frames
// at 15 fps (ffmpeg setpts). Frame 30 is at 1.0 s, frame 40 at 1 + 10/15 s; the
// old index / mean-fps time put frame 30 at 30 / 22.5 = 1.33 s. The stream's
// announced frame count (duration x mean rate) is an estimate: no
// "truncated" error at its clean end.
TEST(VideoSource, VariableFrameRateUsesContainerTimestamps) {
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  const std::string dir = TempDir("vfr");
  const std::string path = dir + "/vfr.mkv";
  const std::string cmd =
      "ffmpeg -loglevel error -nostdin -f lavfi -i testsrc=size=64x48:rate=30 -frames:v 45 -vf "
      "\"setpts='if(lt(N,30),N/30/TB,(30+(N-30)*2)/30/TB)'\" -fps_mode vfr -c:v ffv1 -y '" +
      path + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  util::Expected<VideoSource> src = VideoSource::Open(path);
  ASSERT_TRUE(src.ok()) << src.status().message();
  Frame f;
  std::vector<double> t;
  util::Status s;
  while ((s = src->Read(&f)).ok()) t.push_back(f.time_s);
  EXPECT_EQ(s.code(), util::StatusCode::kNotFound) << s.message();
  ASSERT_EQ(t.size(), 45u);
  EXPECT_TRUE(src->timestamps_from_container());
  EXPECT_NEAR(t[29], 29.0 / 30.0, 2e-3);
  EXPECT_NEAR(t[30], 1.0, 2e-3);
  EXPECT_NEAR(t[40], 1.0 + 20.0 / 30.0, 2e-3);
  EXPECT_NEAR(src->min_frame_interval_s(), 1.0 / 30.0, 2e-3);
  EXPECT_NEAR(src->max_frame_interval_s(), 2.0 / 30.0, 2e-3);
  fs::remove_all(dir);
}

TEST(VideoSource, GivenFpsOverridesFile) {
  std::string dir = TempDir("fps");
  std::string path = WriteMjpg(dir, 3, 25.0);
  VideoSourceOptions opt;
  opt.fps = 100;
  auto src = VideoSource::Open(path, opt);
  ASSERT_TRUE(src.ok());
  Frame f;
  ASSERT_TRUE(src->Read(&f).ok());
  ASSERT_TRUE(src->Read(&f).ok());
  EXPECT_DOUBLE_EQ(f.time_s, 0.01);
  fs::remove_all(dir);
}

TEST(VideoSource, MissingFileAndNotAVideo) {
  auto missing = VideoSource::Open("/nonexistent/clip.mp4");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), util::StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("/nonexistent/clip.mp4"), std::string::npos);

  std::string dir = TempDir("text");
  std::string path = dir + "/notes.mp4";
  std::ofstream(path) << "this is not a video\n";
  auto text = VideoSource::Open(path);
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.status().code(), util::StatusCode::kInvalidArgument);
  EXPECT_NE(text.status().message().find("notes.mp4"), std::string::npos);
  fs::remove_all(dir);
}

TEST(VideoSource, TruncatedVideoNamesFileAndFrame) {
  std::string dir = TempDir("trunc");
  std::string path = WriteMjpg(dir, 30, 25.0);
  // Cut the file in half: the AVI index (at the end) goes, the header still
  // announces 30 frames, only the first ~half can be decoded.
  auto size = fs::file_size(path);
  std::string cut = dir + "/cut.avi";
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes(size / 2, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(cut, std::ios::binary) << bytes;
  }
  auto src = VideoSource::Open(cut);
  ASSERT_TRUE(src.ok()) << src.status().message();
  Frame f;
  util::Status s;
  int n = 0;
  while ((s = src->Read(&f)).ok()) ++n;
  EXPECT_LT(n, 30);
  ASSERT_EQ(s.code(), util::StatusCode::kIoError) << s.message() << " after " << n << " frames";
  EXPECT_NE(s.message().find("cut.avi"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("frame " + std::to_string(n)), std::string::npos) << s.message();
  fs::remove_all(dir);
}

// The prefetcher hands out exactly what Read() gives in a loop: same frames, indices, times and
// pixels, then the same final status (end of range, or the truncation error naming the frame);
// for every queue size, and without hanging when the consumer stops early.
TEST(FramePrefetcher, SameFramesAndStatusAsRead) {
  std::string dir = TempDir("prefetch");
  const std::string path = WriteMjpg(dir, 30, 25.0);
  const std::string cut = dir + "/cut.avi";
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes(fs::file_size(path) / 2, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(cut, std::ios::binary) << bytes;
  }
  for (const std::string& file : {path, cut}) {
    VideoSourceOptions opt;
    opt.first_frame = 2;
    opt.grey = true;
    std::vector<Frame> direct;
    util::Status direct_end;
    {
      auto src = VideoSource::Open(file, opt);
      ASSERT_TRUE(src.ok()) << src.status().message();
      Frame f;
      while ((direct_end = src->Read(&f)).ok())
        direct.push_back(Frame{f.image.clone(), f.index, f.time_s});
    }
    ASSERT_GT(direct.size(), file == path ? 5u : 0u);
    for (std::size_t capacity : {1u, 3u, 64u}) {
      auto src = VideoSource::Open(file, opt);
      ASSERT_TRUE(src.ok());
      FramePrefetcher pre(&*src, capacity);
      Frame f;
      std::size_t n = 0;
      util::Status end;
      while ((end = pre.Next(&f)).ok()) {
        ASSERT_LT(n, direct.size());
        EXPECT_EQ(f.index, direct[n].index);
        EXPECT_EQ(f.time_s, direct[n].time_s);
        EXPECT_EQ(cv::norm(f.image, direct[n].image, cv::NORM_INF), 0.0) << "frame " << f.index;
        ++n;
      }
      EXPECT_EQ(n, direct.size()) << file << " capacity " << capacity;
      EXPECT_EQ(end.code(), direct_end.code());
      EXPECT_EQ(end.message(), direct_end.message());
      EXPECT_EQ(pre.Next(&f).code(), direct_end.code());  // stays at the end
    }
    {
      auto src = VideoSource::Open(file, opt);
      ASSERT_TRUE(src.ok());
      FramePrefetcher pre(&*src, 2);
      Frame f;
      ASSERT_TRUE(pre.Next(&f).ok());  // consumer stops here: the destructor must not hang
    }
  }
  fs::remove_all(dir);
}

// Grey frames, however they are made, are the colour frames through cv::COLOR_BGR2GRAY: from a
// grey VideoSource (which decodes into one reused colour buffer: every frame kept here must stay
// intact) and from the prefetcher's to_grey on a colour source.
TEST(FramePrefetcher, GreyFramesAreTheColourFramesConverted) {
  std::string dir = TempDir("prefetch_grey");
  const std::string path = dir + "/colour.avi";
  {
    cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25,
                      cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 12; ++i) {
      cv::Mat m(48, 64, CV_8UC3, cv::Scalar(200 - 10 * i, 30 + 12 * i, 90));
      cv::rectangle(m, cv::Rect(4 * i, 8, 12, 20), cv::Scalar(20, 220, 250 - 15 * i), -1);
      w.write(m);
    }
  }
  std::vector<cv::Mat> expected;
  {
    auto src = VideoSource::Open(path);  // colour
    ASSERT_TRUE(src.ok()) << src.status().message();
    Frame f;
    while (src->Read(&f).ok()) {
      ASSERT_EQ(f.image.channels(), 3);
      cv::Mat g;
      cv::cvtColor(f.image, g, cv::COLOR_BGR2GRAY);
      expected.push_back(g);
    }
  }
  ASSERT_EQ(expected.size(), 12u);
  // Distinct frames, so a buffer shared between frames would show.
  EXPECT_GT(cv::norm(expected[0], expected[11], cv::NORM_INF), 50.0);
  VideoSourceOptions grey;
  grey.grey = true;
  {
    auto src = VideoSource::Open(path, grey);
    ASSERT_TRUE(src.ok());
    std::vector<Frame> kept;  // shallow: the Mats as Read() handed them out
    Frame f;
    while (src->Read(&f).ok()) {
      kept.push_back(f);
      f = Frame();
    }
    ASSERT_EQ(kept.size(), expected.size());
    for (size_t i = 0; i < kept.size(); ++i)
      EXPECT_EQ(cv::norm(kept[i].image, expected[i], cv::NORM_INF), 0.0) << "frame " << i;
  }
  for (bool grey_source : {false, true}) {
    auto src = grey_source ? VideoSource::Open(path, grey) : VideoSource::Open(path);
    ASSERT_TRUE(src.ok());
    FramePrefetcher pre(&*src, 3, /*to_grey=*/true);
    Frame f;
    size_t n = 0;
    while (pre.Next(&f).ok()) {
      ASSERT_LT(n, expected.size());
      ASSERT_EQ(f.image.type(), CV_8UC1);
      EXPECT_EQ(cv::norm(f.image, expected[n], cv::NORM_INF), 0.0) << "frame " << n;
      ++n;
    }
    EXPECT_EQ(n, expected.size());
  }
  fs::remove_all(dir);
}

TEST(VideoSource, ImageFolderSortedAndUnreadableImage) {
  std::string dir = TempDir("folder");
  // Written out of order: the source must sort by name.
  for (int i : {2, 0, 1, 3}) {
    char name[64];
    std::snprintf(name, sizeof name, "%s/img_%04d.png", dir.c_str(), i);
    cv::imwrite(name, NumberedFrame(i));
  }
  std::ofstream(dir + "/readme.txt") << "ignored";
  {
    auto src = VideoSource::Open(dir);
    ASSERT_TRUE(src.ok()) << src.status().message();
    EXPECT_TRUE(src->is_image_folder());
    EXPECT_DOUBLE_EQ(src->fps(), 30.0);  // default for folders
    Frame f;
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(src->Read(&f).ok());
      EXPECT_EQ(f.index, i);
      EXPECT_NEAR(cv::mean(f.image)[0], 10 + 8 * i, 0.01);
    }
    EXPECT_EQ(src->Read(&f).code(), util::StatusCode::kNotFound);
  }
  // A corrupt image in the middle: error names it and its frame index.
  std::ofstream(dir + "/img_0002.png", std::ios::trunc) << "garbage";
  auto src = VideoSource::Open(dir);
  ASSERT_TRUE(src.ok());
  Frame f;
  ASSERT_TRUE(src->Read(&f).ok());
  ASSERT_TRUE(src->Read(&f).ok());
  util::Status s = src->Read(&f);
  EXPECT_EQ(s.code(), util::StatusCode::kIoError);
  EXPECT_NE(s.message().find("img_0002.png: frame 2"), std::string::npos) << s.message();

  std::string empty = TempDir("empty");
  auto none = VideoSource::Open(empty);
  EXPECT_EQ(none.status().code(), util::StatusCode::kInvalidArgument);
  fs::remove_all(dir);
  fs::remove_all(empty);
}

}  // namespace
}  // namespace fgc::vision

namespace fgc::vision {
namespace {

// Every 8-bit colour once: 4096 x 4096 pixels, B, G, R from the pixel's index.
cv::Mat AllColours() {
  cv::Mat bgr(4096, 4096, CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const int i = y * bgr.cols + x;
      bgr.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(i & 255), static_cast<uchar>((i >> 8) & 255),
                    static_cast<uchar>((i >> 16) & 255));
    }
  return bgr;
}

TEST(ConvertToGrey, EqualsCvtColorForEveryColour) {
  const cv::Mat bgr = AllColours();
  cv::Mat expected, got;
  cv::cvtColor(bgr, expected, cv::COLOR_BGR2GRAY);
  ConvertToGrey(bgr, &got);
  ASSERT_EQ(got.type(), CV_8UC1);
  ASSERT_EQ(got.size(), bgr.size());
  EXPECT_EQ(cv::countNonZero(got != expected), 0);
  // And both are OpenCV's documented Y = 0.299 R + 0.587 G + 0.114 B in 15-bit fixed point
  // (weights rounded to sum to 2^15), rounded to nearest, checked on a sample of colours.
  for (int i = 0; i < (1 << 24); i += 4099) {
    const int b = i & 255, g = (i >> 8) & 255, r = (i >> 16) & 255;
    const int y = (b * 3735 + g * 19235 + r * 9798 + (1 << 14)) >> 15;
    ASSERT_EQ(got.at<uchar>(i / 4096, i % 4096), y) << "b " << b << " g " << g << " r " << r;
  }
}

TEST(ConvertToGrey, OddSizesRegionsBgraAndInPlace) {
  cv::RNG rng(7);
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(1281, 721),
                              cv::Size(70000, 2), cv::Size(3, 40000)}) {
    cv::Mat bgr(size, CV_8UC3), bgra(size, CV_8UC4);
    rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
    rng.fill(bgra, cv::RNG::UNIFORM, 0, 256);
    cv::Mat expected, got;
    cv::cvtColor(bgr, expected, cv::COLOR_BGR2GRAY);
    ConvertToGrey(bgr, &got);
    EXPECT_EQ(cv::countNonZero(got != expected), 0) << size;
    cv::cvtColor(bgra, expected, cv::COLOR_BGRA2GRAY);
    ConvertToGrey(bgra, &got);
    EXPECT_EQ(cv::countNonZero(got != expected), 0) << size;
    cv::Mat same = bgr.clone();
    cv::cvtColor(bgr, expected, cv::COLOR_BGR2GRAY);
    ConvertToGrey(same, &same);
    EXPECT_EQ(cv::countNonZero(same != expected), 0) << size;
  }
  // A region (rows not contiguous) of a larger frame.
  cv::Mat frame(720, 1280, CV_8UC3);
  rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat roi = frame(cv::Rect(3, 5, 901, 333));
  cv::Mat expected, got;
  cv::cvtColor(roi, expected, cv::COLOR_BGR2GRAY);
  ConvertToGrey(roi, &got);
  EXPECT_EQ(cv::countNonZero(got != expected), 0);
  // Grey is shared, not copied.
  ConvertToGrey(expected, &got);
  EXPECT_EQ(got.data, expected.data);
}

}  // namespace
}  // namespace fgc::vision
