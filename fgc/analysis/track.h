#pragma once
// Reading 2-D position tracks of the robot body: DLTdv "xypts" CSVs (and the
// toolkit's `fgc track-points`, same layout) and `fgc track` CSVs (one row per
// frame and tag, pixel centre and optionally the metric pose tx_mm, ty_mm, tz_mm).
// Positions are converted to metres with the vertical axis pointing UP
// (image y grows downwards).

#include <string>
#include <vector>

#include "model/util/csv.h"
#include "model/util/status.h"

namespace fgc::analysis {

enum class TrackFormat {
  kXypts,     // pt1_cam1_X, pt1_cam1_Y, ... ; one row per frame; NaN = not digitized
  kFgcTrack,  // frame, time_s, tag_id, cx_px, cy_px [, tx_mm, ty_mm, tz_mm, ...]
};
const char* ToString(TrackFormat format);

struct TrackReadOptions {
  // Frame rate (frames/s). Required (> 0) for xypts files, which carry no time;
  // ignored for `fgc track` files (their time_s column is used). Default 0 = not given.
  double fps = 0.0;
  // Image scale (m per pixel) for pixel columns. Default 490 mm / 1733 px, the paper's scale.
  double m_per_px = 0.490 / 1733.0;
  // `fgc track` files: which tag to use; -1 = the only tag in the file (error if several).
  int tag_id = -1;
  // xypts files: which point (1-based, pt<N>_cam1_X/Y). Default 1.
  int point = 1;
  // `fgc track` files: use tx_mm/ty_mm when the file has them (metric pose), else pixels.
  bool prefer_metric = true;
};

struct Track {
  std::string source;
  TrackFormat format = TrackFormat::kXypts;
  bool metric_from_file = false;  // positions from tx_mm/ty_mm rather than pixels * scale
  int tag_id = -1;                // the tag used (fgc track files)
  // One entry per frame from the first to the last frame in the file; missing frames
  // and undigitized points are NaN in x/y.
  std::vector<long> frame;
  std::vector<double> time_s;
  std::vector<double> x_m;     // horizontal image axis (right), metres
  std::vector<double> y_up_m;  // vertical, positive UP, metres
  bool Valid(std::size_t i) const;
};

// Which layout a table has; InvalidArgument listing the columns found if neither.
util::Expected<TrackFormat> DetectTrackFormat(const util::CsvTable& table);

util::Expected<Track> ReadTrack(const std::string& path, const TrackReadOptions& options = {});
util::Expected<Track> ParseTrack(const util::CsvTable& table, const TrackReadOptions& options = {});

}  // namespace fgc::analysis
