// Accuracy and speed of AprilTag tracking on synthetic 1920x1080 video (tags
// >= 40 px, noise sigma = 2 grey levels, no blur, lossless frames in memory).
//
//   bench_vision --benchmark_filter=Accuracy     (counters: centre RMS, static
//                displacement error, pose error at 300 mm)
//   bench_vision --benchmark_filter=Track        (frames/s, ROI vs full frame, one core)
//
// Counters: centre_rms_px (tag centre vs ground truth), static_disp_rms_px
// (displacement between two held poses, each averaged over 30 frames, minus
// the true displacement), pose_t_rms_mm (camera_T_tag translation error, tags
// at ~300 mm), roi_fps / full_fps / roi_speedup.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::vision {
namespace {

CameraModel Camera1080() { return CameraModel::FromFov(1920, 1080, 60); }  // fx = fy ~ 1663 px

// Six tags of 12..30 mm at 290..320 mm: 62..170 px edges, tilted up to ~0.4 rad.
std::vector<TagPlacement> Tags(double t, double dx_mm = 0) {
  std::vector<TagPlacement> tags;
  const double sizes[6] = {0.012, 0.016, 0.020, 0.024, 0.027, 0.030};
  for (int i = 0; i < 6; ++i) {
    const double x = -150 + 60 * i + dx_mm + 2 * std::sin(t + i),
                 y = (i % 2 ? 40 : -45) + 1.5 * std::cos(0.7 * t + i);
    tags.push_back({i, sizes[i],
                    PoseFromRvecTvec({0.3 * std::sin(i + 0.1 * t), 0.35 * std::cos(i), 0.5 * i},
                                     {x * 1e-3, y * 1e-3, (290 + 6 * i) * 1e-3})});
  }
  return tags;
}

TagTrackerOptions TrackerOptions(bool roi, double decimate = 2.0) {
  TagTrackerOptions o;
  o.detector.quad_decimate = decimate;
  o.tag_size_by_id_m = {{0, 0.012}, {1, 0.016}, {2, 0.020}, {3, 0.024}, {4, 0.027}, {5, 0.030}};
  o.camera = Camera1080();
  o.roi_redetect = roi;
  o.detector.threads = 1;
  return o;
}

const TagRenderer& Renderer() {
  static const TagRenderer r(Camera1080(), "tag36h11", SynthRenderOptions{});  // noise 2, no blur
  return r;
}

void BM_Accuracy(benchmark::State& state) {
  const CameraModel cam = Camera1080();
  double centre_ss = 0, pose_ss = 0, disp_ss = 0;
  int centre_n = 0, disp_n = 0;
  for (auto _ : state) {
    centre_ss = pose_ss = disp_ss = 0;
    centre_n = disp_n = 0;
    // Moving tags: centre and pose errors over 40 frames.
    AprilTagTracker tracker(TrackerOptions(true));
    for (int f = 0; f < 40; ++f) {
      auto tags = Tags(0.2 * f);
      auto obs = tracker.Process(Renderer().Render(tags, static_cast<uint64_t>(f)), f, f / 30.0);
      for (const auto& o : obs) {
        TagTruth t = ComputeTagTruth(cam, tags[static_cast<size_t>(o.detection.id)]);
        const cv::Point2d d = o.detection.centre_px - t.centre_px;
        centre_ss += d.dot(d);
        pose_ss +=
            (o.camera_T_tag.translation() - t.camera_T_tag.translation()).squaredNorm() * 1e6;
        ++centre_n;
      }
    }
    // Static displacement: pose A held 30 frames, pose B (0.1 mm ~ 0.55 px
    // further in x) held 30 frames; mean centre of each, difference vs truth.
    std::vector<cv::Point2d> mean_a(6), mean_b(6);
    for (int phase = 0; phase < 2; ++phase) {
      AprilTagTracker tr(TrackerOptions(true));
      auto tags = Tags(1.0, phase ? 0.1 : 0.0);
      std::vector<cv::Point2d>& m = phase ? mean_b : mean_a;
      for (int f = 0; f < 30; ++f) {
        for (const auto& o : tr.Process(
                 Renderer().Render(tags, static_cast<uint64_t>(1000 + 100 * phase + f)), f, 0))
          m[static_cast<size_t>(o.detection.id)] += o.detection.centre_px / 30.0;
      }
    }
    for (int i = 0; i < 6; ++i) {
      const cv::Point2d truth =
          ComputeTagTruth(cam, Tags(1.0, 0.1)[static_cast<size_t>(i)]).centre_px -
          ComputeTagTruth(cam, Tags(1.0, 0.0)[static_cast<size_t>(i)]).centre_px;
      const cv::Point2d e =
          (mean_b[static_cast<size_t>(i)] - mean_a[static_cast<size_t>(i)]) - truth;
      disp_ss += e.dot(e);
      ++disp_n;
    }
  }
  state.counters["centre_rms_px"] = std::sqrt(centre_ss / centre_n);
  state.counters["pose_t_rms_mm"] = std::sqrt(pose_ss / centre_n);
  state.counters["static_disp_rms_px"] = std::sqrt(disp_ss / disp_n);
  state.counters["observations"] = centre_n;
}
BENCHMARK(BM_Accuracy)->Iterations(1)->Unit(benchmark::kMillisecond);

const std::vector<cv::Mat>& Frames() {
  static const std::vector<cv::Mat> frames = [] {
    std::vector<cv::Mat> v;
    for (int f = 0; f < 40; ++f)
      v.push_back(Renderer().Render(Tags(0.1 * f), static_cast<uint64_t>(f)));
    return v;
  }();
  return frames;
}

// Argument: quad_decimate (1 = none, 2 = default).
void Track(benchmark::State& state, bool roi) {
  const auto& frames = Frames();
  AprilTagTracker tracker(TrackerOptions(roi, static_cast<double>(state.range(0))));
  int64_t f = 0;
  for (auto _ : state) {
    auto obs = tracker.Process(frames[static_cast<size_t>(f % 40)], f, 0);
    benchmark::DoNotOptimize(obs.data());
    ++f;
  }
  state.SetItemsProcessed(state.iterations());  // items/s = frames/s
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["full_frame_searches"] =
      static_cast<double>(tracker.stats().full_frame_detections);
}
void BM_TrackRoi(benchmark::State& state) { Track(state, true); }
void BM_TrackFullFrame(benchmark::State& state) { Track(state, false); }
BENCHMARK(BM_TrackRoi)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TrackFullFrame)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Both modes on the same 40 frames, timed back to back: the speed-up ratio.
void BM_TrackRoiVsFull(benchmark::State& state) {
  const auto& frames = Frames();
  double roi_s = 0, full_s = 0;
  for (auto _ : state) {
    for (bool roi : {true, false}) {
      AprilTagTracker tracker(TrackerOptions(roi));
      const auto t0 = std::chrono::steady_clock::now();
      for (int rep = 0; rep < 2; ++rep)
        for (int f = 0; f < 40; ++f)
          benchmark::DoNotOptimize(
              tracker.Process(frames[static_cast<size_t>(f)], rep * 40 + f, 0));
      (roi ? roi_s : full_s) +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  const double n = 80.0 * static_cast<double>(state.iterations());
  state.counters["roi_fps"] = n / roi_s;
  state.counters["full_fps"] = n / full_s;
  state.counters["roi_speedup"] = full_s / roi_s;
}
BENCHMARK(BM_TrackRoiVsFull)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fgc::vision

BENCHMARK_MAIN();
