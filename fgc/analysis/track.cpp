#include "fgc/analysis/track.h"
#include "fgc/util/options_check.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace fgc::analysis {

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// Longest frame span of one tag (over 9 hours at 30 frames/s): bounds the NaN-filled output.
constexpr long kMaxFrameSpan = 1000000;

std::string ListIds(const std::set<int>& ids, bool more) {
  std::string list;
  for (int i : ids) list += (list.empty() ? "" : ", ") + std::to_string(i);
  return more ? list + ", ..." : list;
}

util::Expected<Track> ParseXypts(util::CsvReader& t, const TrackReadOptions& o) {
  Track tr;
  tr.source = t.source();
  tr.format = TrackFormat::kXypts;
  if (!(o.fps > 0))
    return util::InvalidArgument(t.source() +
                                 ": a DLTdv/xypts track has no time column; give the frame rate "
                                 "(--fps, frames/s)");
  const std::string p = "pt" + std::to_string(o.point) + "_cam1_";
  const int cx = t.Find(p + "X"), cy = t.Find(p + "Y");
  if (cx < 0 || cy < 0)
    return util::InvalidArgument(t.source() + ": point " + std::to_string(o.point) +
                                 " not in the file: missing column '" + p + (cx < 0 ? "X" : "Y") +
                                 "' (found: " + t.HeaderList() + ")");
  util::CsvRow row;
  while (t.Next(&row)) {
    // DLTdv writes trailing NaN cells, never drops them; a short row is a cut file.
    FGC_ASSIGN_OR_RETURN(const double x, row.Number(cx, /*allow_nan=*/true));
    FGC_ASSIGN_OR_RETURN(const double y, row.Number(cy, true));
    util::ReserveForRows(tr.time_s, t);
    util::ReserveForRows(tr.x_m, t);
    util::ReserveForRows(tr.y_up_m, t);
    tr.time_s.push_back(static_cast<double>(tr.x_m.size()) / o.fps);
    tr.x_m.push_back((x - o.xypts_origin_px) * o.m_per_px);
    const double y_from_origin = y - o.xypts_origin_px;
    tr.y_up_m.push_back((o.xypts_y_up ? y_from_origin : -y_from_origin) * o.m_per_px);
  }
  FGC_RETURN_IF_ERROR(t.status());
  return tr;
}

util::Expected<Track> ParseFgcTrack(util::CsvReader& t, const TrackReadOptions& o) {
  Track tr;
  tr.source = t.source();
  tr.format = TrackFormat::kFgcTrack;
  const int cf = t.Find("frame"), ct = t.Find("time_s"), cid = t.Find("tag_id"),
            ccx = t.Find("cx_px"), ccy = t.Find("cy_px");
  const int ctx = t.Find("tx_mm"), cty = t.Find("ty_mm");
  tr.metric_from_file = o.prefer_metric && ctx >= 0 && cty >= 0;
  struct Row {
    double time, x, y;
  };
  std::map<long, Row> rows;  // of the tag used; at most kMaxFrameSpan frames (checked per row)
  std::set<int> ids;         // tags in the file, for messages (the first 1000)
  bool more_ids = false;
  int tag = o.tag_id;  // -1: the first tag in the file, as long as it is the only one
  util::CsvRow row;
  while (t.Next(&row)) {
    FGC_ASSIGN_OR_RETURN(const double id, row.Number(cid, /*allow_nan=*/true));
    if (!std::isfinite(id) || id != std::floor(id) || std::abs(id) > INT_MAX)
      return util::InvalidArgument(row.where() + ": column 'tag_id': expected an integer tag id");
    const int idi = static_cast<int>(id);
    if (ids.size() < 1000)
      ids.insert(idi);
    else if (!ids.count(idi))
      more_ids = true;
    if (o.tag_id < 0 && tag < 0) tag = idi;
    if (idi != tag) continue;
    if (o.tag_id < 0 && ids.size() > 1) continue;  // several tags: an error after the scan
    FGC_ASSIGN_OR_RETURN(const double f, row.Number(cf, true));
    if (!std::isfinite(f) || f != std::floor(f) || f < 0 || f > 1e15)
      return util::InvalidArgument(row.where() +
                                   ": column 'frame': expected a 0-based frame number");
    const long fl = static_cast<long>(f);
    Row r;
    FGC_ASSIGN_OR_RETURN(r.time, row.Number(ct, true));
    const bool mm = tr.metric_from_file;
    FGC_ASSIGN_OR_RETURN(const double x, row.Number(mm ? ctx : ccx, true));
    FGC_ASSIGN_OR_RETURN(const double y, row.Number(mm ? cty : ccy, true));
    const double scale = mm ? 1e-3 : o.m_per_px;
    r.x = x * scale;
    r.y = -y * scale;  // camera y points down in the image
    if (!rows.empty()) {
      const long first = std::min(rows.begin()->first, fl),
                 last = std::max(rows.rbegin()->first, fl);
      if (last - first >= kMaxFrameSpan)
        return util::InvalidArgument(row.where() + ": tag " + std::to_string(tag) +
                                     " spans frames " + std::to_string(first) + ".." +
                                     std::to_string(last) + ", more than " +
                                     std::to_string(kMaxFrameSpan) + " frames");
    }
    if (!rows.emplace(fl, r).second)
      return util::InvalidArgument(row.where() + ": frame " + std::to_string(fl) +
                                   " appears twice for tag " + std::to_string(tag));
  }
  FGC_RETURN_IF_ERROR(t.status());
  if (ids.empty()) return util::InvalidArgument(t.source() + ": no data rows after the header");
  if (o.tag_id < 0 && ids.size() > 1)
    return util::InvalidArgument(t.source() + ": several tags in the track (" +
                                 ListIds(ids, more_ids) + "); choose one with --tag-id");
  if (rows.empty())
    return util::InvalidArgument(t.source() + ": tag " + std::to_string(tag) +
                                 " not in the track (tags found: " + ListIds(ids, more_ids) + ")");
  tr.tag_id = tag;
  // Frames where the tag was not detected stay NaN.
  const long first = rows.begin()->first, last = rows.rbegin()->first;
  const std::size_t n = static_cast<std::size_t>(last - first + 1);
  tr.first_frame = first;
  tr.time_s.assign(n, kNan);
  tr.x_m.assign(n, kNan);
  tr.y_up_m.assign(n, kNan);
  for (const auto& [f, r] : rows) {
    const std::size_t i = static_cast<std::size_t>(f - first);
    tr.time_s[i] = r.time;
    tr.x_m[i] = r.x;
    tr.y_up_m[i] = r.y;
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

util::Expected<TrackFormat> DetectTrackFormat(const util::CsvReader& t) {
  if (t.Find("frame") >= 0 && t.Find("time_s") >= 0 && t.Find("tag_id") >= 0 &&
      t.Find("cx_px") >= 0 && t.Find("cy_px") >= 0)
    return TrackFormat::kFgcTrack;
  for (const std::string& h : t.header())
    if (h.rfind("pt", 0) == 0 && h.find("_cam") != std::string::npos) return TrackFormat::kXypts;
  return util::InvalidArgument(
      t.source() +
      ": unknown track layout; expected DLTdv xypts columns (pt1_cam1_X, pt1_cam1_Y, ...) or an "
      "`fgc track` CSV (frame, time_s, tag_id, cx_px, cy_px[, tx_mm, ty_mm, tz_mm]) (found: " +
      t.HeaderList() + ")");
}

util::Status TrackReadOptions::Validate() const {
  return util::OptionsCheck()
      .NonNegative("fps", fps, "frames/s (0 = not given)")
      .Positive("m_per_px", m_per_px, "m/px")
      .AtLeast("tag_id", tag_id, -1)
      .AtLeast("point", point, 1)
      .IntInRange("xypts_origin_px", xypts_origin_px, 0, 1);
}

util::Expected<Track> ParseTrack(util::CsvReader& t, const TrackReadOptions& o) {
  FGC_RETURN_IF_ERROR(o.Validate());
  auto format = DetectTrackFormat(t);
  FGC_RETURN_IF_ERROR(format);
  if (*format == TrackFormat::kFgcTrack) return ParseFgcTrack(t, o);
  auto tr = ParseXypts(t, o);
  if (tr.ok() && tr->size() == 0)
    return util::InvalidArgument(t.source() + ": no data rows after the header");
  return tr;
}

util::CsvReadOptions TrackCsvOptions() {
  util::CsvReadOptions ro;
  ro.drop_trailing_empty = false;  // an empty trailing cell is a missing value here
  ro.what = "a track CSV (DLTdv xypts or `fgc track`)";
  return ro;
}

util::Expected<Track> ParseTrackText(const std::string& text, const std::string& source,
                                     const TrackReadOptions& options) {
  auto reader = util::CsvReader::FromString(text, source, TrackCsvOptions());
  FGC_RETURN_IF_ERROR(reader);
  return ParseTrack(*reader, options);
}

util::Expected<Track> ReadTrack(const std::string& path, const TrackReadOptions& options) {
  util::CsvReadOptions ro = TrackCsvOptions();
  ro.progress_label = "read " + std::filesystem::path(path).filename().string();
  auto reader = util::CsvReader::Open(path, ro);
  FGC_RETURN_IF_ERROR(reader);
  return ParseTrack(*reader, options);
}

}  // namespace fgc::analysis
