// Accuracy and speed of the markerless point tracker on the synthetic textured
// target (vision/point_synth.h): 600 frames of 640x480, sensor noise sigma = 2
// grey levels, the target moving along a known sub-pixel Lissajous path
// (amplitudes 60 / 40 px, up to ~2.5 px/frame) and optionally turning.
// Counters: rms_px / max_px = track error against the ground truth over the
// valid frames, valid = tracked frames (of 600). Issue 4 target: rms <= 0.3 px.
//
//   build-*/bin/bench_point_tracker --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "fgc/vision/point_synth.h"
#include "fgc/vision/point_tracker.h"

namespace fgc::vision {
namespace {

constexpr int kFrames = 600;

// Args: turning amplitude [mrad], anchoring (0 translation, 1 Euclidean).
void BM_TrackTexturedTarget600(benchmark::State& state) {
  TexturedTargetOptions o;
  o.rot_amp_rad = state.range(0) * 1e-3;
  TexturedTargetClip clip(o);
  PointTrackerOptions po;
  po.anchor_motion = state.range(1) ? AnchorMotion::kEuclidean : AnchorMotion::kTranslation;
  // Three points: the target centre and two off-centre points (which move
  // along arcs when the target turns).
  const std::vector<cv::Point2d> offsets = {{0, 0}, {35, -30}, {-30, 35}};
  double rms = 0, max_err = 0, valid = 0;
  for (auto _ : state) {
    std::vector<PointSeed> seeds;
    for (const auto& off : offsets) {
      const cv::Point2d p = clip.TruePoint(0, off);
      seeds.push_back({0, p.x, p.y});
    }
    PointTracker tracker(po, seeds, 0, kFrames - 1);
    for (int k = 0; k < kFrames; ++k) {
      cv::Mat frame = clip.Render(k);  // rendering is part of the timing, see BM_TrackOnly
      if (!tracker.AddFrame(k, frame).ok()) state.SkipWithError("AddFrame failed");
    }
    util::Expected<PointTracks> t = tracker.Finish();
    if (!t.ok()) {
      state.SkipWithError(t.status().message().c_str());
      break;
    }
    double se = 0;
    int n = 0;
    max_err = 0;
    for (int i = 0; i < static_cast<int>(offsets.size()); ++i) {
      for (int k = 0; k < kFrames; ++k) {
        const PointSample& s = t->at(i, k);
        if (!s.valid()) continue;
        const cv::Point2d g = clip.TruePoint(k, offsets[i]);
        const double e2 = (s.x_px - g.x) * (s.x_px - g.x) + (s.y_px - g.y) * (s.y_px - g.y);
        se += e2;
        ++n;
        max_err = std::max(max_err, std::sqrt(e2));
      }
    }
    rms = n ? std::sqrt(se / n) : NAN;
    valid = static_cast<double>(n) / offsets.size();
  }
  state.counters["rms_px"] = rms;
  state.counters["max_px"] = max_err;
  state.counters["valid"] = valid;
}
BENCHMARK(BM_TrackTexturedTarget600)
    ->Args({0, 1})
    ->Args({100, 1})
    ->Args({350, 1})
    ->Args({0, 0})
    ->Args({350, 0})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// Tracking throughput alone (frames pre-rendered): one point, 640x480.
void BM_TrackOnly(benchmark::State& state) {
  TexturedTargetOptions o;
  TexturedTargetClip clip(o);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 100; ++k) frames.push_back(clip.Render(k));
  const cv::Point2d p = clip.TruePoint(0);
  std::vector<PointSeed> seeds(static_cast<std::size_t>(state.range(0)), PointSeed{0, p.x, p.y});
  for (auto _ : state) {
    util::Expected<PointTracks> t = TrackPoints(frames, seeds);
    benchmark::DoNotOptimize(t.ok());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(100.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrackOnly)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fgc::vision

BENCHMARK_MAIN();
