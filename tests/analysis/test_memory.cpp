// Memory per log row of the streamed attitude analysis (issue 16, "flat memory"): the heap is
// counted by replacing the global operator new/delete in this test binary, so the bound is on
// bytes allocated, not on time or RSS. A 100k-row WitMotion log read by AnalyseAttitudeFile
// must peak below 100 bytes per row, the resampled series it returns (the output: 4 doubles
// per grid sample) included.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>

#include <unistd.h>

#include "fgc/analysis/attitude.h"
#include "tests/analysis/synthetic.h"

namespace {
// Live heap bytes and their peak since the last ResetPeak(). Every block carries its size in a
// 16-byte header so operator delete can subtract it.
std::atomic<long long> g_live{0}, g_peak{0};
constexpr std::size_t kHeader = 16;

void* CountedAlloc(std::size_t n) {
  void* p = std::malloc(n + kHeader);
  if (!p) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = n;
  const long long live = g_live += static_cast<long long>(n);
  long long peak = g_peak.load();
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return static_cast<char*>(p) + kHeader;
}

void CountedFree(void* p) {
  if (!p) return;
  char* block = static_cast<char*>(p) - kHeader;
  g_live -= static_cast<long long>(*reinterpret_cast<std::size_t*>(block));
  std::free(block);
}

void ResetPeak() { g_peak = g_live.load(); }
}  // namespace

void* operator new(std::size_t n) { return CountedAlloc(n); }
void* operator new[](std::size_t n) { return CountedAlloc(n); }
void operator delete(void* p) noexcept { CountedFree(p); }
void operator delete[](void* p) noexcept { CountedFree(p); }
void operator delete(void* p, std::size_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::size_t) noexcept { CountedFree(p); }

namespace fgc::analysis {
namespace {

TEST(AttitudeMemory, StreamedLogPeaksBelow100BytesPerRow) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("fgc_memory_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  std::size_t rows = 0;
  {
    testing::SynthImu s;
    s.gait_s = 992.0;  // 5 s rest + 992 s gait + 3 s = 1000 s at 100 Hz: 100k rows
    const ImuLog log = testing::MakeImuLog(s);
    rows = log.time_s.size();
    std::ofstream(path, std::ios::binary) << testing::MakeWitMotionEnglish(log, 3600.0);
  }
  ASSERT_EQ(rows, 100000u);
  const long long before = g_live.load();
  ResetPeak();
  ImuLogInfo info;
  auto r = AnalyseAttitudeFile(path, AttitudeOptions{}, &info);
  const long long peak = g_peak.load() - before;
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(info.samples, rows);
  EXPECT_EQ(r->grid.n, rows);
  const double per_row = static_cast<double>(peak) / static_cast<double>(rows);
  std::printf("peak heap %lld bytes for %zu rows: %.1f bytes/row\n", peak, rows, per_row);
  // The series alone is 32 bytes per row; the reader's buffer and the period detection's
  // per-lag sums are fixed, not per row.
  EXPECT_LT(per_row, 100.0) << "peak heap " << peak << " bytes for " << rows << " rows";
  EXPECT_LT(per_row, 40.0) << "peak heap " << peak << " bytes for " << rows << " rows";
  // The same numbers as reading the whole log first.
  auto whole = AnalyseAttitude(ReadImuLog(path).value(), AttitudeOptions{});
  std::filesystem::remove(path);
  ASSERT_TRUE(whole.ok());
  EXPECT_EQ(whole->grid.n, r->grid.n);
  for (int a = 0; a < 3; ++a) EXPECT_TRUE(whole->zeroed_rad[a] == r->zeroed_rad[a]);
  EXPECT_TRUE(whole->gyro_norm_rad_s == r->gyro_norm_rad_s);
  EXPECT_EQ(whole->period_s, r->period_s);
  EXPECT_EQ(whole->cycles, r->cycles);
}

}  // namespace
}  // namespace fgc::analysis
