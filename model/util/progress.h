#pragma once
// Progress for long work (video, sweeps, Monte Carlo): a one-line bar with
// items/s and ETA on a terminal (stderr is a TTY), silent otherwise.

#include <chrono>
#include <cstddef>
#include <string>

namespace fgc::util {

class Progress {
 public:
  // total = 0 when unknown (then only count and rate are shown).
  Progress(std::string label, std::size_t total, std::string unit = "frames");
  ~Progress();
  void Update(std::size_t done);
  void Finish();
  // Force on/off (tests); default: enabled iff stderr is a terminal and
  // FGC_NO_PROGRESS is unset.
  void set_enabled(bool on) { enabled_ = on; }

 private:
  std::string label_, unit_;
  std::size_t total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace fgc::util
