#include "fgc/util/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace fgc::util {

Progress::Progress(std::string label, std::size_t total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total) {
  enabled_ = ::isatty(STDERR_FILENO) && std::getenv("FGC_NO_PROGRESS") == nullptr;
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { Finish(); }

void Progress::Update(std::size_t done) {
  if (!enabled_ || finished_) return;
  auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done != total_) return;
  last_draw_ = now;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double rate = elapsed > 0 ? done / elapsed : 0.0;
  if (total_ > 0) {
    double frac = static_cast<double>(done) / total_;
    int width = 30, filled = static_cast<int>(frac * width + 0.5);
    double eta = rate > 0 ? (total_ - done) / rate : 0.0;
    std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu %s  %.1f %s/s  ETA %.0f s ", label_.c_str(),
                 filled, "##############################", width - filled, "", done, total_,
                 unit_.c_str(), rate, unit_.c_str(), eta);
  } else {
    std::fprintf(stderr, "\r%s %zu %s  %.1f %s/s ", label_.c_str(), done, unit_.c_str(), rate,
                 unit_.c_str());
  }
  std::fflush(stderr);
}

void Progress::Finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\n");
}

}  // namespace fgc::util
