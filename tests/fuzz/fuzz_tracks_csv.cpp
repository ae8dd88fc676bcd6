// Fuzz target: `fgc track` CSV reader of the vision module (vision::ParseTracksCsv,
// the text form of ReadTracksCsv).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fgc/vision/apriltag_tracker.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)fgc::vision::ParseTracksCsv(text, "fuzz_tracks.csv");
  return 0;
}
