// Steady-segment detection of a filmed bench test (calib/segments.h) on
// synthetic tracks whose still runs are known by construction.
#include "fgc/calib/segments.h"

#include "../cli_runner.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

namespace fgc::calib {
namespace {
namespace fs = std::filesystem;

vision::TagObservation Obs(int64_t frame, int id, double x, double y) {
  vision::TagObservation o;
  o.frame = frame;
  o.time_s = frame / 10.0;
  o.detection.id = id;
  o.detection.centre_px = {x, y};
  for (int k = 0; k < 4; ++k)
    o.detection.corners_px[k] = {x + (k % 2 ? 5 : -5), y + (k < 2 ? 5 : -5)};
  return o;
}

// `cases` cases; per case a still unloaded run of `still` frames, one moving
// frame, a still loaded run, one moving frame. The foot sits at a new place
// per run (>= 8 px apart); Gaussian noise 0.05 px; the body tag (id 0) shakes
// by up to 3 px per frame, identically for the foot (camera shake).
struct Film {
  std::vector<vision::TagObservation> tracks;
  std::vector<FrameRange> runs;  // the still runs as constructed
};
Film MakeFilm(int cases, int still, uint32_t seed = 7) {
  Film film;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> shake(-3.0, 3.0);
  int64_t f = 0;
  for (int r = 0; r < 2 * cases; ++r) {
    const double fx = 300 + 10.0 * ((r * 7) % 11), fy = 200 + 8.0 * ((r * 5) % 9);
    film.runs.push_back({static_cast<int>(f), static_cast<int>(f + still - 1)});
    for (int i = 0; i < still + 1; ++i, ++f) {
      const double sx = shake(rng), sy = shake(rng);
      const bool moving = i == still;  // half-way to the next place
      const double x = moving ? fx + 5 : fx, y = moving ? fy + 4 : fy;
      film.tracks.push_back(Obs(f, 0, 100 + sx, 100 + sy));
      film.tracks.push_back(Obs(f, 10, x + sx + noise(rng), y + sy + noise(rng)));
    }
  }
  return film;
}

TEST(Segments, FindsTheConstructedStillRunsTrimmed) {
  const Film film = MakeFilm(5, 8);
  SegmentOptions o;
  o.foot_tag_id = 10;
  o.body_tag_ids = {0, 1};
  o.trim_frames = 1;
  auto sum = FindSteadySegments(film.tracks, o);
  ASSERT_TRUE(sum.ok()) << sum.status().message();
  ASSERT_EQ(sum->segments.size(), 10u) << sum->BriefReport();
  for (size_t i = 0; i < 10; ++i) {
    // A run of 8 still frames [a, a+7]; the next (moving) frame ends it; trim 1.
    EXPECT_EQ(sum->segments[i].frames.first, film.runs[i].first + 1) << i;
    EXPECT_EQ(sum->segments[i].frames.last, film.runs[i].last - 1) << i;
    EXPECT_LT(sum->segments[i].max_step_px, 0.3);
  }
  EXPECT_EQ(sum->frames, 90);
  EXPECT_EQ(sum->frames_with_foot, 90);
  // Without the body reference the camera shake (up to 6 px/frame) breaks every run.
  o.body_tag_ids.clear();
  auto shaky = FindSteadySegments(film.tracks, o);
  ASSERT_TRUE(shaky.ok());
  EXPECT_EQ(shaky->segments.size(), 0u);
}

TEST(Segments, LostFramesSplitRunsAndShortRunsAreDropped) {
  Film film = MakeFilm(1, 10);
  // Drop the foot in frame 4 of the first run [0, 9]: runs [0, 3] and [5, 9].
  std::vector<vision::TagObservation> t;
  for (const auto& o : film.tracks)
    if (!(o.frame == 4 && o.detection.id == 10)) t.push_back(o);
  SegmentOptions o;
  o.foot_tag_id = 10;
  o.body_tag_ids = {0};
  o.trim_frames = 0;
  o.min_frames = 5;
  auto sum = FindSteadySegments(t, o);
  ASSERT_TRUE(sum.ok());
  ASSERT_EQ(sum->segments.size(), 2u);
  EXPECT_EQ(sum->segments[0].frames.first, 5);  // [0, 3] has 4 < 5 frames
  EXPECT_EQ(sum->segments[0].frames.last, 9);
  EXPECT_EQ(sum->segments[1].frames.first, 11);
  EXPECT_EQ(sum->segments[1].frames.last, 20);
  o.foot_tag_id = 3;
  auto none = FindSteadySegments(t, o);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("foot tag 3 is in no frame"), std::string::npos);
}

TEST(Segments, AssignmentNeedsTwoSegmentsPerCase) {
  const Film film = MakeFilm(3, 6);
  SegmentOptions o;
  o.foot_tag_id = 10;
  o.body_tag_ids = {0};
  auto sum = FindSteadySegments(film.tracks, o);
  ASSERT_TRUE(sum.ok());
  ASSERT_EQ(sum->segments.size(), 6u);
  Experiment ex;
  ex.source_path = "exp.yaml";
  for (int i = 0; i < 3; ++i) {
    BenchCase c;
    c.name = "p" + std::to_string(i);
    c.has_measurement = true;
    ex.cases.push_back(c);
  }
  ASSERT_TRUE(AssignSegments(*sum, "tracks.csv", &ex).ok());
  ASSERT_TRUE(ex.cases[2].video.has_value());
  EXPECT_EQ(ex.cases[2].video->unloaded.first, film.runs[4].first + 1);
  EXPECT_EQ(ex.cases[2].video->loaded.last, film.runs[5].last - 1);
  EXPECT_FALSE(ex.cases[2].has_measurement);
  ex.cases.pop_back();
  const util::Status s = AssignSegments(*sum, "tracks.csv", &ex);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("found 6 steady segments but exp.yaml has 2 bench cases (expected 4"),
            std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find("[1, 4] [8, 11]"), std::string::npos) << s.message();
}

// The CLI fills an experiment that calibrate reads back; a count mismatch
// exits 1 and leaves no experiment file.
TEST(Segments, CliWritesTheExperimentOrNothing) {
  const fs::path dir = fs::temp_directory_path() / ("fgc_segments_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const Film film = MakeFilm(2, 6);
  ASSERT_TRUE(vision::WriteTracksCsv((dir / "tracks.csv").string(), film.tracks, false).ok());
  std::ofstream(dir / "plan.yaml")
      << "format_version: 1\ntype: bench\ncases:\n"
         "  - {name: a, leg: LF, q_cmd_rad: [0, 0, 0], load: {force_N: [0, 0, 1]}}\n"
         "  - {name: b, leg: LF, q_cmd_rad: [0, 0.1, 0], load: {force_N: [1, 0, 0]}}\n";
  auto run = [&](const std::string& args) {
    const cli_test::CliResult r = cli_test::Run("find-segments " + args, 60, dir.string());
    return std::make_pair(r.code, r.all());
  };
  const std::string common =
      "--tracks tracks.csv --foot-tag 10 --body-tags 0 --foot-tag-size-mm 12 "
      "--body-tag-size-mm 20 --body-rpy-deg -90,0,0 ";
  auto ok = run("--experiment plan.yaml --out exp.yaml " + common);
  ASSERT_EQ(ok.first, 0) << ok.second;
  auto ex = LoadExperiment((dir / "exp.yaml").string());
  ASSERT_TRUE(ex.ok()) << ex.status().message();
  ASSERT_EQ(ex->cases.size(), 2u);
  ASSERT_TRUE(ex->cases[1].video.has_value());
  EXPECT_EQ(ex->cases[1].video->unloaded.first, film.runs[2].first + 1);
  EXPECT_EQ(ex->cases[1].video->loaded.last, film.runs[3].last - 1);
  ASSERT_TRUE(ex->tags.has_value());
  EXPECT_EQ(ex->tags->foot_tag_id, 10);
  EXPECT_NEAR(ex->tags->tag_size_m, 0.012, 1e-12);
  EXPECT_TRUE(fs::exists(dir / "exp_segments.csv"));

  std::ofstream(dir / "plan3.yaml")
      << "format_version: 1\ntype: bench\ncases:\n"
         "  - {name: a, leg: LF, q_cmd_rad: [0, 0, 0], load: {force_N: [0, 0, 1]}}\n"
         "  - {name: b, leg: LF, q_cmd_rad: [0, 0, 0], load: {force_N: [0, 1, 0]}}\n"
         "  - {name: c, leg: LF, q_cmd_rad: [0, 0, 0], load: {force_N: [1, 0, 0]}}\n";
  auto bad = run("--experiment plan3.yaml --out exp3.yaml " + common);
  EXPECT_EQ(bad.first, 1) << bad.second;
  EXPECT_NE(bad.second.find("found 4 steady segments"), std::string::npos) << bad.second;
  EXPECT_FALSE(fs::exists(dir / "exp3.yaml"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fgc::calib
