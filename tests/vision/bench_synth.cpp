// Speed of the synthetic tag-video renderer (`fgc synth`, vision/synth.h) at 1920x1080,
// a demo-like scene: mild distortion (as calib/demo.cpp's rig), six tags of 12..30 mm at
// 290..320 mm (62..170 px edges, tilted up to ~0.4 rad), noise 2, supersample 4.
//
//   bench_synth --benchmark_repetitions=5     (docs/performance.md, "Renderer")
//
// BM_RenderFastVsReference renders the same frames with TagRenderer::Render and
// RenderReference back to back: counters fast_fps, reference_fps, speedup. BM_Render and
// BM_RenderReference time one path each; BM_RendererSetup the construction (undistortion
// map), paid once per video.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::vision {
namespace {

CameraModel Camera1080() {
  CameraModel c = CameraModel::FromFov(1920, 1080, 60);  // fx = fy ~ 1663 px
  c.distortion = {-0.05, 0.01, 0.0, 0.0, 0.0};
  return c;
}

std::vector<TagPlacement> Tags(double t) {
  std::vector<TagPlacement> tags;
  const double sizes[6] = {0.012, 0.016, 0.020, 0.024, 0.027, 0.030};
  for (int i = 0; i < 6; ++i) {
    const double x = -150 + 60 * i + 2 * std::sin(t + i),
                 y = (i % 2 ? 40 : -45) + 1.5 * std::cos(0.7 * t + i);
    tags.push_back({i, sizes[i],
                    PoseFromRvecTvec({0.3 * std::sin(i + 0.1 * t), 0.35 * std::cos(i), 0.5 * i},
                                     {x * 1e-3, y * 1e-3, (290 + 6 * i) * 1e-3})});
  }
  return tags;
}

const TagRenderer& Renderer() {
  static const TagRenderer r(Camera1080(), "tag36h11", SynthRenderOptions{});
  return r;
}

void Render(benchmark::State& state, bool reference) {
  const TagRenderer& r = Renderer();
  int64_t f = 0;
  for (auto _ : state) {
    const std::vector<TagPlacement> tags = Tags(0.1 * static_cast<double>(f));
    cv::Mat img = reference ? r.RenderReference(tags, static_cast<uint64_t>(f))
                            : r.Render(tags, static_cast<uint64_t>(f));
    benchmark::DoNotOptimize(img.data);
    ++f;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_Render(benchmark::State& state) { Render(state, false); }
void BM_RenderReference(benchmark::State& state) { Render(state, true); }
BENCHMARK(BM_Render)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_RenderReference)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Both paths on the same 20 frames, timed back to back: the speed-up ratio.
void BM_RenderFastVsReference(benchmark::State& state) {
  const TagRenderer& r = Renderer();
  double fast_s = 0, ref_s = 0;
  for (auto _ : state) {
    for (bool reference : {false, true}) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int f = 0; f < 20; ++f) {
        const std::vector<TagPlacement> tags = Tags(0.1 * f);
        cv::Mat img = reference ? r.RenderReference(tags, static_cast<uint64_t>(f))
                                : r.Render(tags, static_cast<uint64_t>(f));
        benchmark::DoNotOptimize(img.data);
      }
      (reference ? ref_s : fast_s) +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  const double n = 20.0 * static_cast<double>(state.iterations());
  state.counters["fast_fps"] = n / fast_s;
  state.counters["reference_fps"] = n / ref_s;
  state.counters["speedup"] = ref_s / fast_s;
}
BENCHMARK(BM_RenderFastVsReference)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_RendererSetup(benchmark::State& state) {
  for (auto _ : state) {
    TagRenderer r(Camera1080(), "tag36h11", SynthRenderOptions{});
    benchmark::DoNotOptimize(&r);
  }
}
BENCHMARK(BM_RendererSetup)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace fgc::vision

BENCHMARK_MAIN();
