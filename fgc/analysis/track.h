#pragma once
// Reading 2-D position tracks of the robot body: DLTdv "xypts" CSVs (and the
// toolkit's `fgc track-points`, same layout) and `fgc track` CSVs (one row per
// frame and tag, pixel centre and optionally the metric pose tx_mm, ty_mm, tz_mm).
// Positions are converted to metres with the vertical axis pointing UP.
//
// Pixel conventions of xypts files (TrackReadOptions::xypts_origin_px, xypts_y_up): DLTdv8
// itself exports MATLAB image axes (1-based, pixel centres at integers) with y flipped to point
// up (origin at the bottom-left); `fgc track-points` writes OpenCV's 0-based y-down by default.
// The defaults, 0-based y down, are how the bundled DLTdv files (data/samples/dltdv) are
// described by their provider (y grows downwards) and keep earlier results. The origin shifts
// absolute positions only; the y direction flips the sign of the vertical displacement.
// `fgc track` files (cx_px, cy_px, tx_mm, ty_mm) are always 0-based with y down.

#include <string>
#include <vector>

#include "fgc/util/csv.h"
#include "fgc/util/status.h"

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
  // xypts files: the pixel index of the first pixel centre (0 = OpenCV, 1 = MATLAB/DLTdv8)
  // and whether the file's y grows upwards (DLTdv8's own export) or downwards (image rows).
  // Defaults 0 and down (see the top of this file).
  int xypts_origin_px = 0;
  bool xypts_y_up = false;
  // `fgc track` files: use tx_mm/ty_mm when the file has them (metric pose), else pixels.
  bool prefer_metric = true;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct Track {
  std::string source;
  TrackFormat format = TrackFormat::kXypts;
  bool metric_from_file = false;  // positions from tx_mm/ty_mm rather than pixels * scale
  int tag_id = -1;                // the tag used (fgc track files)
  // One entry per frame from first_frame to the last frame in the file (entry i is frame
  // first_frame + i); missing frames and undigitized points are NaN in x/y. Three doubles per
  // frame: a 10 M-frame xypts track is 240 MB.
  long first_frame = 0;
  std::vector<double> time_s;
  std::vector<double> x_m;     // horizontal image axis (right), metres
  std::vector<double> y_up_m;  // vertical, positive UP, metres
  std::size_t size() const { return time_s.size(); }
  long Frame(std::size_t i) const { return first_frame + static_cast<long>(i); }
  bool Valid(std::size_t i) const;
};

// Which layout a header has; InvalidArgument listing the columns found if neither.
util::Expected<TrackFormat> DetectTrackFormat(const util::CsvReader& reader);

// Reads a track as a stream (util::CsvReader) after the up-front checks (missing, not a regular
// file, over 2 GiB); a progress bar for files over 8 MB. The first bad cell fails at once,
// naming file:line and the column. xypts: memory is the three doubles per frame; `fgc track`
// files: the rows of the chosen tag (at most 1 M frames, checked as they are read).
util::Expected<Track> ReadTrack(const std::string& path, const TrackReadOptions& options = {});
// The same from an open reader (header read; drop_trailing_empty should be false: an empty
// trailing cell is a missing value), and from text (`source` names it in messages).
util::Expected<Track> ParseTrack(util::CsvReader& reader, const TrackReadOptions& options = {});
util::Expected<Track> ParseTrackText(const std::string& text, const std::string& source,
                                     const TrackReadOptions& options = {});
// The CSV options tracks are read with.
util::CsvReadOptions TrackCsvOptions();

}  // namespace fgc::analysis
