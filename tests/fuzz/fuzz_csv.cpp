// Fuzz target: strict CSV reader (util::ParseCsv, util::CsvReader) and the readers that
// stream it: IMU logs (analysis::ParseImuLog) and body tracks (analysis::ParseTrack).
// The first input byte picks the CSV and track options; the rest is the file.
// Also util::ParseDoubleList on the first line (returns a Status; any exception is a bug).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/track.h"
#include "fgc/util/csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t opt = data[0];
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);

  fgc::util::CsvReadOptions ro;
  const char delimiters[4] = {',', ',', ';', '\t'};
  ro.delimiter = delimiters[opt & 3];
  ro.has_header = (opt & 4) == 0;
  ro.skip_empty_lines = (opt & 8) == 0;
  ro.drop_trailing_empty = (opt & 16) == 0;

  (void)fgc::util::ParseDoubleList(text.substr(0, text.find('\n')), "list");

  auto table = fgc::util::ParseCsv(text, "fuzz.csv", ro);
  if (!table.ok()) return 0;
  if (auto imu = fgc::util::CsvReader::FromString(text, "fuzz.csv", ro); imu.ok())
    (void)fgc::analysis::ParseImuLog(*imu);

  fgc::analysis::TrackReadOptions to;
  to.fps = (opt & 32) ? 0.0 : 30.0;
  to.tag_id = (opt & 64) ? 3 : -1;
  to.point = (opt & 128) ? 2 : 1;
  to.prefer_metric = (opt & 1) == 0;
  if (auto track = fgc::util::CsvReader::FromString(text, "fuzz.csv", ro); track.ok())
    (void)fgc::analysis::ParseTrack(*track, to);
  return 0;
}
