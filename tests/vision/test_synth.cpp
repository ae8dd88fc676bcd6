// fgc synth's library: scene files, video + ground truth on disk, codecs
// that read back, and tracking the written video against the ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/synth.h"
#include "fgc/vision/video_source.h"

namespace fgc::vision {
namespace {
namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("fgc_synth_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

const char* kScene = R"(# two tags, one static, one moving 6 mm in x over the clip
camera: {width: 640, height: 480, fx: 550, fy: 550, cx: 320, cy: 240, distortion: [-0.1, 0.02, 0, 0, 0]}
fps: 25
frames: 16
family: tag36h11
tags:
  - id: 3
    size_mm: 40
    pose: {t_mm: [-60, 0, 320], r_rad: [0.2, 0, 0]}
  - id: 8
    size_mm: 30
    keyframes:
      - {frame: 0, t_mm: [50, 20, 300], r_rad: [0, 0.3, 0]}
      - {frame: 15, t_mm: [56, 20, 300], r_rad: [0, 0.3, 0]}
)";

TEST(Synth, SceneFileKeyframesInterpolate) {
  std::string dir = TempDir("scene");
  std::ofstream(dir + "/scene.yaml") << kScene;
  auto scene = LoadSynthScene(dir + "/scene.yaml");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->frames.size(), 16u);
  EXPECT_DOUBLE_EQ(scene->fps, 25);
  ASSERT_EQ(scene->frames[5].size(), 2u);
  for (const auto& t : scene->frames[5])
    if (t.id == 8) {
      EXPECT_NEAR(t.camera_T_tag.translation().x(), 0.050 + 0.006 * 5 / 15.0, 1e-12);
    }
  // Errors name the file and key.
  std::ofstream(dir + "/bad.yaml")
      << "camera: {width: 640, height: 480, hfov_deg: 60}\nframes: 3\ntags:\n  - id: 1\n";
  auto bad = LoadSynthScene(dir + "/bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.yaml"), std::string::npos);
  EXPECT_NE(bad.status().message().find("tags[0].size_mm"), std::string::npos)
      << bad.status().message();
  fs::remove_all(dir);
}

// A video that breaks off while poses are being made on TrackVideo's pose thread: the error
// names the file and the frame, the poses of the frames before it are all there, and nothing
// hangs or crashes (the pose thread is joined on the early return).
TEST(Synth, TruncatedVideoWhilePosingEndsCleanly) {
  std::string dir = TempDir("cut");
  std::ofstream(dir + "/scene.yaml") << kScene;
  auto scene = LoadSynthScene(dir + "/scene.yaml");
  ASSERT_TRUE(scene.ok());
  SynthVideoOptions vo;
  vo.progress = false;
  ASSERT_TRUE(WriteSynthVideo(*scene, vo, dir + "/clip.avi", dir + "/truth.csv").ok());
  const auto size = fs::file_size(dir + "/clip.avi");
  {
    std::ifstream in(dir + "/clip.avi", std::ios::binary);
    std::string bytes(size / 2, '\0');  // the AVI index (at the end) goes: 16 frames announced
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(dir + "/cut.avi", std::ios::binary) << bytes;
  }
  for (int prefetch : {4, 0}) {
    auto src = VideoSource::Open(dir + "/cut.avi");
    ASSERT_TRUE(src.ok()) << src.status().message();
    TagTrackerOptions to;
    to.tag_size_by_id_m = {{3, 0.04}, {8, 0.03}};
    to.camera = scene->camera;
    to.prefetch_frames = prefetch;
    std::vector<TagObservation> rows;
    auto ts = TrackVideo(&*src, to, &rows, false);
    ASSERT_FALSE(ts.ok()) << "prefetch " << prefetch;
    EXPECT_EQ(ts.status().code(), util::StatusCode::kIoError) << ts.status().message();
    EXPECT_NE(ts.status().message().find("cut.avi: frame "), std::string::npos)
        << ts.status().message();
    ASSERT_FALSE(rows.empty());
    EXPECT_LT(rows.size(), 32u);
    for (const TagObservation& o : rows) EXPECT_TRUE(o.has_pose) << "frame " << o.frame;
    EXPECT_EQ(rows.size() % 2, 0u) << "both tags of every frame before the break";
  }
  fs::remove_all(dir);
}

// Writes the scene as MJPG (lossy) and PNG frames (lossless), tracks both and
// compares with the ground truth written beside them.
TEST(Synth, VideoTracksBackToGroundTruth) {
  std::string dir = TempDir("video");
  std::ofstream(dir + "/scene.yaml") << kScene;
  auto scene = LoadSynthScene(dir + "/scene.yaml");
  ASSERT_TRUE(scene.ok());
  for (std::string out : {dir + "/clip.avi", dir + "/frames"}) {
    SynthVideoOptions vo;
    vo.progress = false;
    auto sum = WriteSynthVideo(*scene, vo, out, out + "_truth.csv");
    ASSERT_TRUE(sum.ok()) << sum.status().message();
    EXPECT_EQ(sum->frames, 16);
    EXPECT_EQ(sum->tag_rows, 32);
    EXPECT_EQ(sum->tags_out_of_view, 0);
    auto truth = ReadGroundTruthCsv(out + "_truth.csv");
    ASSERT_TRUE(truth.ok()) << truth.status().message();
    ASSERT_EQ(truth->size(), 32u);

    VideoSourceOptions so;
    so.fps = out.find(".avi") == std::string::npos ? 25.0 : 0.0;
    auto src = VideoSource::Open(out, so);
    ASSERT_TRUE(src.ok()) << src.status().message();
    EXPECT_NEAR(src->fps(), 25.0, 1e-9);
    TagTrackerOptions to;
    to.tag_size_by_id_m = {{3, 0.04}, {8, 0.03}};
    to.camera = scene->camera;
    std::vector<TagObservation> rows;
    auto ts = TrackVideo(&*src, to, &rows, false);
    ASSERT_TRUE(ts.ok()) << ts.status().message();
    ASSERT_EQ(rows.size(), 32u) << out;
    {
      // Decoding on the calling thread (no prefetch) gives the same rows to the last bit.
      auto src0 = VideoSource::Open(out, so);
      ASSERT_TRUE(src0.ok());
      TagTrackerOptions to0 = to;
      to0.prefetch_frames = 0;
      std::vector<TagObservation> rows0;
      ASSERT_TRUE(TrackVideo(&*src0, to0, &rows0, false).ok());
      ASSERT_EQ(rows0.size(), rows.size());
      for (size_t i = 0; i < rows.size(); ++i) {
        EXPECT_EQ(rows0[i].frame, rows[i].frame);
        for (int k = 0; k < 4; ++k) {
          EXPECT_EQ(rows0[i].detection.corners_px[k].x, rows[i].detection.corners_px[k].x);
          EXPECT_EQ(rows0[i].detection.corners_px[k].y, rows[i].detection.corners_px[k].y);
        }
        // Poses: made inline here, on TrackVideo's pose thread above.
        EXPECT_TRUE(rows[i].has_pose);
        EXPECT_EQ(rows0[i].has_pose, rows[i].has_pose);
        EXPECT_TRUE(rows0[i].camera_T_tag.matrix() == rows[i].camera_T_tag.matrix());
        EXPECT_EQ(rows0[i].reproj_px, rows[i].reproj_px);
      }
    }
    const bool lossless = out.find(".avi") == std::string::npos;
    double ss = 0, tmax = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      const TagTruth& t = (*truth)[i];
      ASSERT_EQ(rows[i].frame, t.frame);
      ASSERT_EQ(rows[i].detection.id, t.id);
      const cv::Point2d d = rows[i].detection.centre_px - t.centre_px;
      ss += d.dot(d);
      tmax = std::max(tmax,
                      (rows[i].camera_T_tag.translation() - t.camera_T_tag.translation()).norm());
    }
    const double rms = std::sqrt(ss / static_cast<double>(rows.size()));
    EXPECT_LT(rms, lossless ? 0.06 : 0.15) << out;
    EXPECT_LT(tmax, 2e-3) << out;
    // tracks.csv round trip.
    ASSERT_TRUE(WriteTracksCsv(out + "_tracks.csv", rows, true).ok());
    auto back = ReadTracksCsv(out + "_tracks.csv");
    ASSERT_TRUE(back.ok()) << back.status().message();
    ASSERT_EQ(back->size(), rows.size());
    EXPECT_NEAR((*back)[7].detection.corners_px[2].x, rows[7].detection.corners_px[2].x, 1e-6);
    EXPECT_NEAR((*back)[7].camera_T_tag.translation().z(), rows[7].camera_T_tag.translation().z(),
                1e-9);
  }
  // No temp files left behind.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos);
  fs::remove_all(dir);
}

TEST(Synth, EveryDefaultCodecReadsBack) {
  std::string dir = TempDir("codecs");
  SynthScene scene;
  scene.camera = CameraModel::FromFov(320, 240, 60);
  for (int f = 0; f < 5; ++f) {
    TagPlacement t;
    t.id = 1;
    t.camera_T_tag.translation() = Eigen::Vector3d(0, 0, 0.3);
    scene.frames.push_back({t});
  }
  SynthVideoOptions vo;
  vo.progress = false;
  for (const char* name : {"a.mp4", "b.avi", "c.mkv"}) {
    auto sum = WriteSynthVideo(scene, vo, dir + "/" + name, dir + "/" + name + ".csv");
    ASSERT_TRUE(sum.ok()) << name << ": " << sum.status().message();
    auto src = VideoSource::Open(dir + "/" + name);
    ASSERT_TRUE(src.ok()) << name;
    EXPECT_EQ(src->announced_frame_count(), 5) << name;
  }
  auto bad = WriteSynthVideo(scene, vo, dir + "/x.webm", dir + "/x.csv");
  EXPECT_FALSE(bad.ok());
  EXPECT_FALSE(fs::exists(dir + "/x.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fgc::vision
