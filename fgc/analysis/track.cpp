#include "fgc/analysis/track.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

namespace fgc::analysis {

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// Longest frame span of one tag (over 9 hours at 30 frames/s): bounds the NaN-filled output.
constexpr long kMaxFrameSpan = 1000000;

std::string LineOf(const util::CsvTable& t, std::size_t r) {
  return t.source + ":" + std::to_string(t.line_numbers[r]);
}

// Cell as a number (NaN allowed); a row shorter than the header = cut mid-line.
double Num(const util::CsvTable& t, std::size_t r, int c) {
  if (static_cast<std::size_t>(c) >= t.rows[r].size()) {
    // DLTdv writes trailing NaN cells, never drops them; a short row is a cut file.
    throw util::Error(LineOf(t, r) + ": column '" + t.header[c] + "' missing: the row has only " +
                      std::to_string(t.rows[r].size()) + " fields (file cut mid-line?)");
  }
  return t.Number(r, c, /*allow_nan=*/true);
}

util::Expected<Track> ParseXypts(const util::CsvTable& t, const TrackReadOptions& o) {
  Track tr;
  tr.source = t.source;
  tr.format = TrackFormat::kXypts;
  if (!(o.fps > 0))
    return util::InvalidArgument(t.source +
                                 ": a DLTdv/xypts track has no time column; give the frame rate "
                                 "(--fps, frames/s)");
  const std::string p = "pt" + std::to_string(o.point) + "_cam1_";
  const int cx = t.Find(p + "X"), cy = t.Find(p + "Y");
  if (cx < 0 || cy < 0)
    return util::InvalidArgument(t.source + ": point " + std::to_string(o.point) +
                                 " not in the file: missing column '" + p + (cx < 0 ? "X" : "Y") +
                                 "' (found: " + t.HeaderList() + ")");
  try {
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const double x = Num(t, r, cx), y = Num(t, r, cy);
      tr.frame.push_back(static_cast<long>(r));
      tr.time_s.push_back(static_cast<double>(r) / o.fps);
      tr.x_m.push_back(x * o.m_per_px);
      tr.y_up_m.push_back(-y * o.m_per_px);
    }
  } catch (const util::Error& e) {
    return util::InvalidArgument(e.what());
  }
  return tr;
}

util::Expected<Track> ParseFgcTrack(const util::CsvTable& t, const TrackReadOptions& o) {
  Track tr;
  tr.source = t.source;
  tr.format = TrackFormat::kFgcTrack;
  const int cf = t.Find("frame"), ct = t.Find("time_s"), cid = t.Find("tag_id"),
            ccx = t.Find("cx_px"), ccy = t.Find("cy_px");
  const int ctx = t.Find("tx_mm"), cty = t.Find("ty_mm");
  tr.metric_from_file = o.prefer_metric && ctx >= 0 && cty >= 0;
  try {
    std::set<int> ids;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const double id = Num(t, r, cid);
      if (!std::isfinite(id) || id != std::floor(id) || std::abs(id) > INT_MAX)
        throw util::Error(LineOf(t, r) + ": column 'tag_id': expected an integer tag id");
      ids.insert(static_cast<int>(id));
    }
    if (ids.empty()) return util::InvalidArgument(t.source + ": no data rows after the header");
    int tag = o.tag_id;
    if (tag < 0) {
      if (ids.size() > 1) {
        std::string list;
        for (int i : ids) list += (list.empty() ? "" : ", ") + std::to_string(i);
        return util::InvalidArgument(t.source + ": several tags in the track (" + list +
                                     "); choose one with --tag-id");
      }
      tag = *ids.begin();
    } else if (!ids.count(tag)) {
      std::string list;
      for (int i : ids) list += (list.empty() ? "" : ", ") + std::to_string(i);
      return util::InvalidArgument(t.source + ": tag " + std::to_string(tag) +
                                   " not in the track (tags found: " + list + ")");
    }
    tr.tag_id = tag;
    struct Row {
      double time, x, y;
    };
    std::map<long, Row> rows;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      if (static_cast<int>(Num(t, r, cid)) != tag) continue;
      const double f = Num(t, r, cf);
      if (!std::isfinite(f) || f != std::floor(f) || f < 0 || f > 1e15)
        throw util::Error(LineOf(t, r) + ": column 'frame': expected a 0-based frame number");
      Row row;
      row.time = Num(t, r, ct);
      if (tr.metric_from_file) {
        row.x = Num(t, r, ctx) * 1e-3;
        row.y = -Num(t, r, cty) * 1e-3;  // camera y points down in the image
      } else {
        row.x = Num(t, r, ccx) * o.m_per_px;
        row.y = -Num(t, r, ccy) * o.m_per_px;
      }
      if (!rows.emplace(static_cast<long>(f), row).second)
        throw util::Error(LineOf(t, r) + ": frame " + std::to_string(static_cast<long>(f)) +
                          " appears twice for tag " + std::to_string(tag));
    }
    const long first = rows.begin()->first, last = rows.rbegin()->first;
    if (last - first >= kMaxFrameSpan)
      return util::InvalidArgument(t.source + ": tag " + std::to_string(tag) + " spans frames " +
                                   std::to_string(first) + ".." + std::to_string(last) +
                                   ", more than " + std::to_string(kMaxFrameSpan) + " frames");
    // Frames where the tag was not detected stay NaN.
    const std::size_t n = static_cast<std::size_t>(last - first + 1);
    tr.frame.resize(n);
    std::iota(tr.frame.begin(), tr.frame.end(), first);
    tr.time_s.assign(n, kNan);
    tr.x_m.assign(n, kNan);
    tr.y_up_m.assign(n, kNan);
    for (const auto& [f, row] : rows) {
      const std::size_t i = static_cast<std::size_t>(f - first);
      tr.time_s[i] = row.time;
      tr.x_m[i] = row.x;
      tr.y_up_m[i] = row.y;
    }
  } catch (const util::Error& e) {
    return util::InvalidArgument(e.what());
  }
  return tr;
}

}  // namespace

const char* ToString(TrackFormat format) {
  return format == TrackFormat::kXypts ? "xypts" : "fgc_track";
}

bool Track::Valid(std::size_t i) const {
  return std::isfinite(time_s[i]) && std::isfinite(x_m[i]) && std::isfinite(y_up_m[i]);
}

util::Expected<TrackFormat> DetectTrackFormat(const util::CsvTable& t) {
  if (t.Find("frame") >= 0 && t.Find("time_s") >= 0 && t.Find("tag_id") >= 0 &&
      t.Find("cx_px") >= 0 && t.Find("cy_px") >= 0)
    return TrackFormat::kFgcTrack;
  for (const std::string& h : t.header)
    if (h.rfind("pt", 0) == 0 && h.find("_cam") != std::string::npos) return TrackFormat::kXypts;
  return util::InvalidArgument(
      t.source +
      ": unknown track layout; expected DLTdv xypts columns (pt1_cam1_X, pt1_cam1_Y, ...) or an "
      "`fgc track` CSV (frame, time_s, tag_id, cx_px, cy_px[, tx_mm, ty_mm, tz_mm]) (found: " +
      t.HeaderList() + ")");
}

util::Expected<Track> ParseTrack(const util::CsvTable& t, const TrackReadOptions& o) {
  if (!(o.m_per_px > 0)) return util::InvalidArgument("image scale must be positive");
  auto format = DetectTrackFormat(t);
  if (!format.ok()) return format.status();
  if (*format == TrackFormat::kFgcTrack) return ParseFgcTrack(t, o);
  auto tr = ParseXypts(t, o);
  if (tr.ok() && tr->frame.empty())
    return util::InvalidArgument(t.source + ": no data rows after the header");
  return tr;
}

util::Expected<Track> ReadTrack(const std::string& path, const TrackReadOptions& options) {
  util::CsvReadOptions ro;
  ro.drop_trailing_empty = false;  // an empty trailing cell is a missing value here
  auto table = util::ReadCsv(path, ro);
  if (!table.ok()) return table.status();
  return ParseTrack(*table, options);
}

}  // namespace fgc::analysis
