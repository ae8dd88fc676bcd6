// The whole tracking pipeline on MJPG video files, per resolution: decode only (VideoSource,
// grey) against TrackVideo (decode + AprilTag detection + sub-pixel fit + pose), with the decoder
// on its own thread (prefetch, the default) and on the calling thread. Issue 16 target 1 asks for
// track >= 0.9x decode.
//
//   bench_pipeline                      (all; the videos are rendered once into $TMPDIR)
//   bench_pipeline --benchmark_filter=1080
//
// Counters: fps (frames/s of the run), track_over_decode (track fps / decode fps of the same
// file, measured in the same process just before). Both open the file as `fgc track` does (grey).
//
// BM_TrackOverDecode: the same ratio with decoding and tracking alternated within each iteration,
// so a machine whose speed drifts between benchmarks (shared VMs: decode-only varied 560-615 fps
// at 720p between runs) does not skew it. BM_ProcessDecoded: the tracking thread's own cost
// (AprilTagTracker::Process on frames decoded beforehand; without:1 no poses, without:2 neither
// poses nor the sub-pixel fit). BM_TrackerSetupFirst / BM_TrackerSetup: what a TrackVideo call
// pays before its first frame, the first in a process (the family's decoding table) and later.
//
// BM_TrackHidden: the same video with tag 3 hidden for 1 s (frames 30-59) and back elsewhere:
// the bounded lost-tag searches (default options), the same with coarse searches
// (BM_TrackHiddenCoarse, lost_search_decimate 2), against a search of the whole frame every frame
// while it is lost (lost_search_interval 1: the behaviour before);
// over_visible = fps / fps of the all-visible video, over_real_time = fps / 30.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "fgc/util/heap_tuning.h"
#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"
#include "fgc/vision/video_source.h"

namespace fgc::vision {
namespace {

constexpr int kFrames = 90;                      // 3 s at 30 fps
constexpr int kHiddenFrom = 30, kHiddenTo = 60;  // tag 3 in BM_TrackHidden

struct Resolution {
  int width, height;
};
const Resolution kResolutions[] = {{1280, 720}, {1920, 1080}, {3840, 2160}};

Resolution ByHeight(int64_t height) {
  for (const Resolution& r : kResolutions)
    if (r.height == height) return r;
  return kResolutions[0];
}

CameraModel Camera(const Resolution& r) { return CameraModel::FromFov(r.width, r.height, 60); }

// Six 20-30 mm tags at ~300 mm (about 100-170 px at 1080p), moving slowly like feet on a bench.
std::vector<TagPlacement> Tags(int frame, bool hide = false) {
  std::vector<TagPlacement> tags;
  const double t = frame / 30.0;
  const bool hidden = hide && frame >= kHiddenFrom && frame < kHiddenTo;
  for (int i = 0; i < 6; ++i) {
    if (i == 3 && hidden) continue;
    // Back 25 mm higher than where it vanished: out of its last region of interest.
    const double back = hide && i == 3 && frame >= kHiddenTo ? 25 : 0;
    const double x = -120 + 48 * i + 3 * std::sin(t + i), y = (i % 2 ? 35 : -40) + back;
    tags.push_back({i, 0.020 + 0.002 * i,
                    PoseFromRvecTvec({0.2 * std::sin(i + 0.3 * t), 0.25 * std::cos(i), 0.4 * i},
                                     {x * 1e-3, y * 1e-3, (300 + 5 * i) * 1e-3})});
  }
  return tags;
}

TagTrackerOptions TrackerOptions(const Resolution& r, int prefetch) {
  TagTrackerOptions o;
  for (int i = 0; i < 6; ++i) o.tag_size_by_id_m[i] = 0.020 + 0.002 * i;
  o.camera = Camera(r);
  o.prefetch_frames = prefetch;
  return o;
}

// Rendered once per resolution (supersample 2: the benchmark needs realistic frames, not
// the renderer's best anti-aliasing) and kept in the temp folder for later runs.
std::string Video(const Resolution& r, bool hide = false) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("fgc_bench_pipeline_" + std::to_string(r.width) + "x" +
                             std::to_string(r.height) + (hide ? "_hidden_v1.avi" : "_v1.avi")))
                               .string();
  if (std::filesystem::exists(path)) return path;
  SynthScene scene;
  scene.camera = Camera(r);
  scene.fps = 30;
  for (int f = 0; f < kFrames; ++f) scene.frames.push_back(Tags(f, hide));
  SynthVideoOptions vo;
  vo.render.supersample = 2;
  vo.progress = false;
  const std::string truth = path + ".truth." + std::to_string(::getpid()) + ".csv";
  auto sum = WriteSynthVideo(scene, vo, path, truth);
  std::filesystem::remove(truth);
  if (!sum.ok()) return "";
  return path;
}

// What TrackVideo pays before its first frame: the tracker and its AprilTag detector. The first
// detector of a family in a process also builds the family's decoding table (kept and shared
// after that): BM_TrackerSetupFirst is that first one (registered first, one iteration: run it
// in its own process, e.g. --benchmark_filter=SetupFirst, for the cold cost).
void BM_TrackerSetupFirst(benchmark::State& state) {
  const TagTrackerOptions options = TrackerOptions(kResolutions[0], 4);
  for (auto _ : state) {
    AprilTagTracker tracker(options);
    benchmark::DoNotOptimize(&tracker);
  }
}
BENCHMARK(BM_TrackerSetupFirst)->Iterations(1)->Unit(benchmark::kMillisecond);
void BM_TrackerSetup(benchmark::State& state) { BM_TrackerSetupFirst(state); }
BENCHMARK(BM_TrackerSetup)->Unit(benchmark::kMillisecond);

// The file opened as `fgc track` opens it (grey: the conversion runs in VideoSource::Read).
util::Expected<VideoSource> OpenGrey(const std::string& path) {
  VideoSourceOptions so;
  so.grey = true;
  return VideoSource::Open(path, so);
}

// Decodes every frame of `src`, adds the time taken to *seconds and returns the frame count.
int64_t DecodeAll(VideoSource* src, double* seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  Frame f;
  int64_t n = 0;
  while (src->Read(&f).ok()) ++n;
  *seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return n;
}

std::map<int, double>& DecodeFps() {
  static std::map<int, double> fps;  // by height
  return fps;
}

void BM_Decode(benchmark::State& state) {
  const Resolution r = ByHeight(state.range(0));
  const std::string path = Video(r);
  if (path.empty()) return state.SkipWithError("could not render the video");
  int64_t frames = 0;
  double seconds = 0;
  for (auto _ : state) {
    auto src = OpenGrey(path);
    if (!src.ok()) return state.SkipWithError(src.status().message().c_str());
    frames += DecodeAll(&*src, &seconds);
  }
  const double fps = static_cast<double>(frames) / seconds;
  DecodeFps()[r.height] = fps;
  state.counters["fps"] = fps;
}

std::map<int, double>& VisibleTrackFps() {
  static std::map<int, double> fps;  // by height, BM_TrackPrefetch
  return fps;
}

// hidden: 0 all visible, 1 tag 3 hidden (bounded searches), 2 hidden (search every frame),
// 3 hidden (bounded coarse searches).
void Track(benchmark::State& state, int prefetch, int hidden = 0) {
  const Resolution r = ByHeight(state.range(0));
  const std::string path = Video(r, hidden > 0);
  if (path.empty()) return state.SkipWithError("could not render the video");
  int64_t frames = 0;
  double seconds = 0;
  for (auto _ : state) {
    auto src = OpenGrey(path);  // on the decoder thread when prefetching
    if (!src.ok()) return state.SkipWithError(src.status().message().c_str());
    std::vector<TagObservation> rows;
    const auto t0 = std::chrono::steady_clock::now();
    TagTrackerOptions options = TrackerOptions(r, prefetch);
    if (hidden == 2) options.lost_search_interval = 1;
    if (hidden == 3) options.lost_search_decimate = 2;
    auto sum = TrackVideo(&*src, options, &rows, false);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!sum.ok()) return state.SkipWithError(sum.status().message().c_str());
    // Hidden: found again within the search interval of its return.
    const std::size_t least = hidden ? 6u * kFrames - (kHiddenTo - kHiddenFrom) - 4 : 6u * kFrames;
    if (rows.size() < least || rows.size() > 6u * kFrames)
      return state.SkipWithError("not every tag tracked");
    frames += kFrames;
  }
  const double fps = static_cast<double>(frames) / seconds;
  state.counters["fps"] = fps;
  if (DecodeFps().count(r.height))
    state.counters["track_over_decode"] = fps / DecodeFps()[r.height];
  if (hidden == 0 && prefetch > 0) VisibleTrackFps()[r.height] = fps;
  if (hidden > 0) {
    state.counters["over_real_time"] = fps / 30.0;
    if (VisibleTrackFps().count(r.height))
      state.counters["over_visible"] = fps / VisibleTrackFps()[r.height];
  }
}
void BM_TrackPrefetch(benchmark::State& state) { Track(state, 4); }

// The ratio on a machine whose speed drifts (shared VMs): each iteration decodes the file
// (grey VideoSource, as BM_Decode) and then tracks it (TrackVideo, as BM_TrackPrefetch), so
// both see the same conditions; track_over_decode = total decode time / total track time.
void BM_TrackOverDecode(benchmark::State& state) {
  const Resolution r = ByHeight(state.range(0));
  const std::string path = Video(r);
  if (path.empty()) return state.SkipWithError("could not render the video");
  double decode_s = 0, track_s = 0;
  int64_t frames = 0;
  for (auto _ : state) {
    int64_t n = 0;
    {
      auto grey = OpenGrey(path);
      if (!grey.ok()) return state.SkipWithError(grey.status().message().c_str());
      n = DecodeAll(&*grey, &decode_s);
    }  // closed before tracking: an open second decoder slowed tracking by a fifth at 1080p
    auto src = OpenGrey(path);
    if (!src.ok()) return state.SkipWithError(src.status().message().c_str());
    std::vector<TagObservation> rows;
    const auto t0 = std::chrono::steady_clock::now();
    auto sum = TrackVideo(&*src, TrackerOptions(r, 4), &rows, false);
    track_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!sum.ok() || n != kFrames || rows.size() != 6u * kFrames)
      return state.SkipWithError("not every frame decoded or every tag tracked");
    frames += n;
  }
  state.counters["decode_fps"] = static_cast<double>(frames) / decode_s;
  state.counters["track_fps"] = static_cast<double>(frames) / track_s;
  state.counters["track_over_decode"] = decode_s / track_s;
}
void BM_TrackSerial(benchmark::State& state) { Track(state, 0); }
void BM_TrackHidden(benchmark::State& state) { Track(state, 4, 1); }
void BM_TrackHiddenEveryFrame(benchmark::State& state) { Track(state, 4, 2); }
void BM_TrackHiddenCoarse(benchmark::State& state) { Track(state, 4, 3); }

// The tracking thread's share alone: AprilTagTracker::Process over frames decoded to grey
// beforehand (no decoding in the timed loop). Arg 1: 0 everything (as TrackVideo), 1 without
// poses, 2 without poses and sub-pixel refinement.
void BM_ProcessDecoded(benchmark::State& state) {
  const Resolution r = ByHeight(state.range(0));
  const std::string path = Video(r);
  if (path.empty()) return state.SkipWithError("could not render the video");
  auto src = OpenGrey(path);
  if (!src.ok()) return state.SkipWithError(src.status().message().c_str());
  std::vector<Frame> frames;
  for (Frame f; src->Read(&f).ok();) frames.push_back(f);
  TagTrackerOptions options = TrackerOptions(r, 0);
  if (state.range(1) >= 1) options.camera.reset();
  if (state.range(1) >= 2) options.detector.subpixel_refine = false;
  int64_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    AprilTagTracker tracker(options);
    state.ResumeTiming();
    for (const Frame& f : frames)
      benchmark::DoNotOptimize(tracker.Process(f.image, f.index, f.time_s));
    n += static_cast<int64_t>(frames.size());
  }
  state.counters["ms_per_frame"] = benchmark::Counter(
      static_cast<double>(n) * 1e-3, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ProcessDecoded)
    ->ArgNames({"height", "without"})
    ->ArgsProduct({{720, 1080}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

void Resolutions(benchmark::internal::Benchmark* b) {
  b->ArgName("height")->Arg(720)->Arg(1080)->Arg(2160)->Unit(benchmark::kMillisecond);
  b->UseRealTime();
  b->Iterations(2);
}
BENCHMARK(BM_Decode)->Apply(Resolutions);
BENCHMARK(BM_TrackPrefetch)->Apply(Resolutions);
BENCHMARK(BM_TrackSerial)->Apply(Resolutions);
BENCHMARK(BM_TrackOverDecode)
    ->ArgName("height")
    ->Arg(720)
    ->Arg(1080)
    ->Arg(2160)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(6);
BENCHMARK(BM_TrackHidden)->Apply(Resolutions);
BENCHMARK(BM_TrackHiddenEveryFrame)->Apply(Resolutions);
BENCHMARK(BM_TrackHiddenCoarse)->Apply(Resolutions);

}  // namespace
}  // namespace fgc::vision

// As `fgc` does at start (fgc/util/heap_tuning.h), so the benchmark measures what the CLI runs.
int main(int argc, char** argv) {
  fgc::util::RetainFreedHeapMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
