#include "fgc/calib/segments.h"
#include "fgc/util/options_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "fgc/util/csv.h"

namespace fgc::calib {

std::string SegmentSummary::BriefReport() const {
  std::ostringstream s;
  s << segments.size() << " steady segments in " << frames << " frames (foot seen in "
    << frames_with_foot << ")";
  return s.str();
}

util::Status SegmentOptions::Validate() const {
  util::OptionsCheck check;
  check.That(foot_tag_id >= 0, "foot_tag_id", "the foot tag id (required, >= 0)",
             std::to_string(foot_tag_id));
  for (int id : body_tag_ids) check.AtLeast("body_tag_ids[]", id, 0);
  return check.Positive("still_px", still_px, "px")
      .AtLeast("min_frames", min_frames, 1)
      .AtLeast("trim_frames", trim_frames, 0);
}

util::Expected<SegmentSummary> FindSteadySegments(const std::vector<vision::TagObservation>& tracks,
                                                  const SegmentOptions& o) {
  if (util::Status s = o.Validate(); !s.ok())
    return util::InvalidArgument("find segments: " + s.message());
  const int ref_id = o.body_tag_ids.empty() ? -1 : o.body_tag_ids.front();
  // Per frame: foot centre and reference centre (when seen).
  std::map<int64_t, Eigen::Vector2d> foot, ref;
  int64_t last_frame = -1;
  for (const vision::TagObservation& t : tracks) {
    last_frame = std::max(last_frame, t.frame);
    const Eigen::Vector2d c(t.detection.centre_px.x, t.detection.centre_px.y);
    if (t.detection.id == o.foot_tag_id) foot[t.frame] = c;
    if (t.detection.id == ref_id) ref[t.frame] = c;
  }
  SegmentSummary sum;
  sum.frames = static_cast<int>(last_frame + 1);
  if (foot.empty())
    return util::InvalidArgument("find segments: foot tag " + std::to_string(o.foot_tag_id) +
                                 " is in no frame of the tracks");
  // Relative foot position per usable frame, in frame order.
  std::vector<std::pair<int64_t, Eigen::Vector2d>> p;
  for (const auto& [f, c] : foot) {
    if (ref_id >= 0) {
      auto r = ref.find(f);
      if (r == ref.end()) continue;
      p.emplace_back(f, c - r->second);
    } else {
      p.emplace_back(f, c);
    }
  }
  sum.frames_with_foot = static_cast<int>(p.size());
  if (p.empty())
    return util::InvalidArgument("find segments: foot tag " + std::to_string(o.foot_tag_id) +
                                 " and body tag " + std::to_string(ref_id) +
                                 " are never seen in the same frame");
  // Still runs: consecutive usable frames (no gap) with small steps.
  auto close_run = [&](size_t begin, size_t end, double max_step) {  // [begin, end) indices of p
    const long n = static_cast<long>(end) - static_cast<long>(begin) - 2L * o.trim_frames;
    if (n < o.min_frames) return;
    Segment s;
    const size_t b = begin + static_cast<size_t>(o.trim_frames);
    const size_t e = end - static_cast<size_t>(o.trim_frames);
    s.frames = {static_cast<int>(p[b].first), static_cast<int>(p[e - 1].first)};
    for (size_t i = b; i < e; ++i) s.mean_px += p[i].second;
    s.mean_px /= static_cast<double>(e - b);
    s.max_step_px = max_step;
    sum.segments.push_back(s);
  };
  size_t start = 0;
  double max_step = 0;
  for (size_t i = 1; i <= p.size(); ++i) {
    bool still = false;
    double step = 0;
    if (i < p.size()) {
      step = (p[i].second - p[i - 1].second).norm();
      still = p[i].first == p[i - 1].first + 1 && step < o.still_px;
    }
    if (still) {
      max_step = std::max(max_step, step);
      continue;
    }
    close_run(start, i, max_step);
    start = i;
    max_step = 0;
  }
  return sum;
}

util::Status AssignSegments(const SegmentSummary& sum, const std::string& tracks_path,
                            Experiment* ex) {
  const size_t n = ex->cases.size();
  if (n == 0)
    return util::InvalidArgument(ex->source_path + ": no bench cases to assign segments to");
  if (sum.segments.size() != 2 * n) {
    std::ostringstream s;
    s << tracks_path << ": found " << sum.segments.size() << " steady segments but "
      << ex->source_path << " has " << n << " bench cases (expected " << 2 * n
      << " = unloaded + loaded per case); segments (frames):";
    for (size_t i = 0; i < sum.segments.size() && i < 60; ++i)
      s << " [" << sum.segments[i].frames.first << ", " << sum.segments[i].frames.last << "]";
    if (sum.segments.size() > 60) s << " ...";
    s << "; check the film, or tune --still-px / --min-frames / --trim-frames";
    return util::InvalidArgument(s.str());
  }
  for (size_t i = 0; i < n; ++i) {
    CaseVideo v;
    v.tracks_path = tracks_path;
    v.unloaded = sum.segments[2 * i].frames;
    v.loaded = sum.segments[2 * i + 1].frames;
    ex->cases[i].video = v;
    ex->cases[i].has_measurement = false;  // measured from the tracks by calibrate
    ex->cases[i].measured_displacement_m.setZero();
    ex->cases[i].measurement_cov_m2.setZero();
    ex->cases[i].measurement_static_cov_m2.setZero();
    ex->cases[i].has_rotation = false;
    ex->cases[i].rotation_cov_rad2.setZero();
    ex->cases[i].rotation_static_cov_rad2.setZero();
  }
  return {};
}

std::string SegmentsCsv(const SegmentSummary& sum, const Experiment& ex) {
  std::ostringstream s;
  s << "segment,role,case,first_frame,last_frame,frames,mean_x_px,mean_y_px,max_step_px\n";
  for (size_t i = 0; i < sum.segments.size(); ++i) {
    const auto& g = sum.segments[i];
    const size_t c = i / 2;
    s << i << "," << (i % 2 ? "loaded" : "unloaded") << ","
      << util::CsvField(c < ex.cases.size() ? ex.cases[c].name : std::string("-")) << ","
      << g.frames.first << "," << g.frames.last << "," << g.frames.count() << ","
      << util::FormatDouble(g.mean_px.x(), 6) << "," << util::FormatDouble(g.mean_px.y(), 6) << ","
      << util::FormatDouble(g.max_step_px, 4) << "\n";
  }
  return s.str();
}

}  // namespace fgc::calib
