#include "fgc/vision/point_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/vision/video_source.h"

namespace fgc::vision {

const char* ToString(TrackState s) {
  switch (s) {
    case TrackState::kNone:
      return "none";
    case TrackState::kSeed:
      return "seed";
    case TrackState::kAnchored:
      return "anchored";
    case TrackState::kFlow:
      return "flow";
    case TrackState::kReacquired:
      return "reacquired";
  }
  return "?";
}

util::Status PointTrackerOptions::Validate() const {
  return util::OptionsCheck()
      .That(lk_window_px >= 5 && lk_window_px % 2 == 1, "lk_window_px", "an odd integer >= 5",
            std::to_string(lk_window_px))
      .IntInRange("lk_pyramid_levels", lk_pyramid_levels, 0, 8)
      .AtLeast("lk_max_iterations", lk_max_iterations, 1)
      .Positive("lk_epsilon_px", lk_epsilon_px, "px")
      .Positive("fb_max_error_px", fb_max_error_px, "px")
      .IntInRange("template_half_px", template_half_px, 3, 100)
      .InRange("anchor_min_corr", anchor_min_corr, -1.0, 1.0)
      .InRange("lost_corr", lost_corr, -1.0, anchor_min_corr)  // lost below the anchor threshold
      .InRange("reacquire_min_corr", reacquire_min_corr, -1.0, 1.0)
      .Positive("anchor_max_correction_px", anchor_max_correction_px, "px")
      .AtLeast("reacquire_radius_px", reacquire_radius_px, 0)
      .AtLeast("reacquire_max_radius_px", reacquire_max_radius_px, reacquire_radius_px)
      .NonNegative("reacquire_growth_px_per_frame", reacquire_growth_px_per_frame, "px")
      .AtLeast("ecc_max_iterations", ecc_max_iterations, 1)
      .Positive("ecc_epsilon", ecc_epsilon);
}

std::string PointTrackSummary::BriefReport() const {
  std::ostringstream os;
  os << num_points << " point(s), frames " << first_frame << ".." << last_frame << ": valid";
  for (std::size_t i = 0; i < valid_frames.size(); ++i)
    os << (i ? ", " : " ") << "pt" << i + 1 << " " << valid_frames[i];
  os << "; anchored " << anchored << ", flow-only (re-anchored) " << flow_only << ", losses "
     << losses << ", re-acquired " << reacquisitions << ", FB rejections " << fb_rejections;
  return os.str();
}

namespace detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Tracking state of one point in one direction (forwards or backwards).
struct PointState {
  bool started = false;   // the seed frame has been passed
  bool active = false;    // valid position in the previous processed frame
  cv::Point2f pos;        // position in the previous processed frame (if active)
  cv::Point2f last_good;  // last valid position (for re-acquisition)
  cv::Mat templ;          // anchor template, CV_32F, (2h+1)^2
  float angle_rad = 0;    // turn of the template in the last frame (Euclidean anchoring)
  int frames_lost = 0;    // consecutive frames without a position
};

bool InsideImage(cv::Point2f p, cv::Size size) {
  return p.x >= 0 && p.y >= 0 && p.x <= size.width - 1 && p.y <= size.height - 1;
}

}  // namespace

struct TrackerImpl {
  PointTrackerOptions opt;
  std::vector<PointSeed> seeds;
  int64_t first = 0, last = -1;  // last = -1: open-ended
  int64_t next = 0;              // next frame expected
  int64_t max_seed = 0;
  cv::Size size;
  std::vector<std::vector<PointSample>> samples;
  std::vector<cv::Mat> seed_templ;  // template cut at each seed (starts the backward pass)
  std::vector<cv::Mat> cache;       // grey frames first..max_seed (backward pass)
  std::vector<cv::Mat> prev_pyr;
  std::vector<PointState> fwd;
  int64_t fb_rejections = 0;

  cv::Size Win() const { return {opt.lk_window_px, opt.lk_window_px}; }
  int TemplSide() const { return 2 * opt.template_half_px + 1; }

  cv::Mat CutTemplate(const cv::Mat& grey, cv::Point2f p) const {
    cv::Mat t;
    cv::getRectSubPix(grey, cv::Size(TemplSide(), TemplSide()), p, t, CV_32F);
    return t;
  }

  // ECC alignment of `templ` in `grey`, started with the template centre on q
  // (turned by *angle_rad when the motion model is Euclidean) and allowed to
  // move up to `margin` px. Returns the correlation coefficient (NaN on
  // failure), the aligned centre in *out and the angle in *angle_rad.
  double Align(const cv::Mat& grey, const cv::Mat& templ, cv::Point2f q, int margin,
               cv::Point2f* out, float* angle_rad) const {
    const int h = opt.template_half_px;
    // Room for the turned template corners as well as the shift.
    const int half = static_cast<int>(std::ceil(h * 1.42)) + margin;
    const int cx = cvRound(q.x), cy = cvRound(q.y);
    cv::Rect roi(cx - half, cy - half, 2 * half + 1, 2 * half + 1);
    roi &= cv::Rect(0, 0, grey.cols, grey.rows);
    if (roi.width < TemplSide() || roi.height < TemplSide()) return kNaN;
    cv::Mat patch;
    grey(roi).convertTo(patch, CV_32F);
    // The warp maps template (u, v) to patch coordinates: A (u, v) + t; the
    // template centre (h, h) lands on roi.tl() + A (h, h) + t in the image.
    const bool euclid = opt.anchor_motion == AnchorMotion::kEuclidean;
    const float a0 = euclid ? *angle_rad : 0.0f;
    const float c = std::cos(a0), s = std::sin(a0);
    cv::Mat warp = (cv::Mat_<float>(2, 3) << c, -s, q.x - roi.x - (c * h - s * h), s, c,
                    q.y - roi.y - (s * h + c * h));
    double rho = kNaN;
    try {
      rho = cv::findTransformECC(templ, patch, warp,
                                 euclid ? cv::MOTION_EUCLIDEAN : cv::MOTION_TRANSLATION,
                                 cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                                  opt.ecc_max_iterations, opt.ecc_epsilon),
                                 cv::noArray(), 1);
    } catch (const cv::Exception&) {
      return kNaN;  // no texture / uncorrelated: treated as "not found"
    }
    const cv::Mat_<float> w = warp;
    cv::Point2f a(roi.x + w(0, 0) * h + w(0, 1) * h + w(0, 2),
                  roi.y + w(1, 0) * h + w(1, 1) * h + w(1, 2));
    if (!std::isfinite(rho) || !InsideImage(a, size)) return kNaN;
    if (std::abs(a.x - q.x) > margin || std::abs(a.y - q.y) > margin) return kNaN;
    *out = a;
    if (euclid) *angle_rad = std::atan2(w(1, 0), w(0, 0));
    return rho;
  }

  // Template search (normalised cross-correlation) around `centre`, then ECC
  // refinement; true and *out when the match is confident.
  bool Reacquire(const cv::Mat& grey, const PointState& st, cv::Point2f* out, double* corr,
                 float* angle_rad) const {
    // The point may have moved on while hidden: widen the search with the time lost.
    const int h = opt.template_half_px;
    const int r = static_cast<int>(std::min<double>(
        opt.reacquire_max_radius_px,
        opt.reacquire_radius_px + opt.reacquire_growth_px_per_frame * st.frames_lost));
    const int cx = cvRound(st.last_good.x), cy = cvRound(st.last_good.y);
    cv::Rect roi(cx - r - h, cy - r - h, 2 * (r + h) + 1, 2 * (r + h) + 1);
    roi &= cv::Rect(0, 0, grey.cols, grey.rows);
    if (roi.width < TemplSide() || roi.height < TemplSide()) return false;
    cv::Mat patch, score;
    grey(roi).convertTo(patch, CV_32F);
    cv::matchTemplate(patch, st.templ, score, cv::TM_CCOEFF_NORMED);
    double best;
    cv::Point loc;
    cv::minMaxLoc(score, nullptr, &best, nullptr, &loc);
    if (!(best >= opt.reacquire_min_corr - 0.1)) return false;  // cheap early reject
    cv::Point2f q(roi.x + loc.x + h, roi.y + loc.y + h);
    cv::Point2f a;
    float angle = 0.0f;  // the search is for the untilted template
    double rho = Align(grey, st.templ, q, 2, &a, &angle);
    if (!(rho >= opt.reacquire_min_corr)) return false;
    *out = a;
    *angle_rad = angle;
    *corr = rho;
    return true;
  }

  // One step of the points `ids` from frame `from` (pyramid prev) to frame
  // `to` (pyramid cur, grey image cur_grey), in either direction.
  void Step(const std::vector<cv::Mat>& prev, const std::vector<cv::Mat>& cur,
            const cv::Mat& cur_grey, int64_t to, std::vector<PointState>& states,
            const std::vector<int>& ids) {
    std::vector<cv::Point2f> p0, p1, pb;
    std::vector<int> tracked;
    for (int i : ids)
      if (states[i].active) {
        tracked.push_back(i);
        p0.push_back(states[i].pos);
      }
    std::vector<uchar> st_f, st_b;
    std::vector<float> err;
    const cv::TermCriteria crit(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                opt.lk_max_iterations, opt.lk_epsilon_px);
    if (!p0.empty()) {
      cv::calcOpticalFlowPyrLK(prev, cur, p0, p1, st_f, err, Win(), opt.lk_pyramid_levels, crit);
      cv::calcOpticalFlowPyrLK(cur, prev, p1, pb, st_b, err, Win(), opt.lk_pyramid_levels, crit);
    }
    const int margin = static_cast<int>(std::ceil(opt.anchor_max_correction_px)) + 1;
    std::vector<bool> done(states.size(), false);
    for (std::size_t k = 0; k < tracked.size(); ++k) {
      const int i = tracked[k];
      PointState& s = states[i];
      PointSample& out = samples[i][to - first];
      const float fb = static_cast<float>(cv::norm(pb[k] - p0[k]));
      const bool lk_ok = st_f[k] && st_b[k] && InsideImage(p1[k], size);
      if (!lk_ok || !(fb <= opt.fb_max_error_px)) {
        if (lk_ok) ++fb_rejections;
        continue;  // lost in LK: try re-acquisition below
      }
      cv::Point2f a;
      float angle = s.angle_rad;
      const double rho = Align(cur_grey, s.templ, p1[k], margin, &a, &angle);
      if (rho >= opt.anchor_min_corr && cv::norm(a - p1[k]) <= opt.anchor_max_correction_px) {
        s.pos = a;
        s.angle_rad = angle;
        out.state = TrackState::kAnchored;
      } else if (rho >= opt.lost_corr) {
        // The appearance changed (rotation, scale, light): trust LK and take the
        // current patch as the new anchor.
        s.pos = p1[k];
        s.templ = CutTemplate(cur_grey, s.pos);
        s.angle_rad = 0.0f;  // the new template is cut upright
        out.state = TrackState::kFlow;
      } else {
        continue;  // LK moved onto something that is not the point: lost
      }
      out.x_px = s.pos.x;
      out.y_px = s.pos.y;
      out.corr = static_cast<float>(rho);
      out.fb_error_px = fb;
      s.last_good = s.pos;
      s.frames_lost = 0;
      done[i] = true;
    }
    for (int i : ids) {
      PointState& s = states[i];
      if (done[i]) continue;
      s.active = false;
      if (!s.started) continue;
      cv::Point2f a;
      double rho;
      ++s.frames_lost;
      if (Reacquire(cur_grey, s, &a, &rho, &s.angle_rad)) {
        PointSample& out = samples[i][to - first];
        s.active = true;
        s.frames_lost = 0;
        s.pos = s.last_good = a;
        out.x_px = a.x;
        out.y_px = a.y;
        out.corr = static_cast<float>(rho);
        out.state = TrackState::kReacquired;
      }
    }
  }

  util::Status StartSeed(int i, const cv::Mat& grey, std::vector<PointState>& states) {
    const PointSeed& sd = seeds[i];
    cv::Point2f p(static_cast<float>(sd.x_px), static_cast<float>(sd.y_px));
    if (!InsideImage(p, size)) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "seed %d (frame %lld): (%g, %g) px is outside the %dx%d image (x in 0..%d, "
                    "y in 0..%d)",
                    i + 1, static_cast<long long>(sd.frame), sd.x_px, sd.y_px, size.width,
                    size.height, size.width - 1, size.height - 1);
      return util::InvalidArgument(buf);
    }
    PointState& s = states[i];
    s.started = s.active = true;
    s.pos = s.last_good = p;
    s.angle_rad = 0.0f;
    s.frames_lost = 0;
    s.templ = seed_templ[i].empty() ? CutTemplate(grey, p) : seed_templ[i].clone();
    if (seed_templ[i].empty()) seed_templ[i] = s.templ.clone();
    PointSample& out = samples[i][sd.frame - first];
    out.x_px = sd.x_px;
    out.y_px = sd.y_px;
    out.state = TrackState::kSeed;
    out.corr = 1.0f;
    out.fb_error_px = 0.0f;
    return util::Status::Ok();
  }

  std::vector<cv::Mat> Pyramid(const cv::Mat& grey) const {
    std::vector<cv::Mat> pyr;
    cv::buildOpticalFlowPyramid(grey, pyr, Win(), opt.lk_pyramid_levels, true);
    return pyr;
  }

  util::Status Add(int64_t frame, const cv::Mat& image) {
    if (frame != next) {
      return util::InvalidArgument("point tracker: expected frame " + std::to_string(next) +
                                   ", got frame " + std::to_string(frame));
    }
    if (last >= 0 && frame > last) {
      return util::InvalidArgument("point tracker: frame " + std::to_string(frame) +
                                   " is beyond the last frame of the range (" +
                                   std::to_string(last) + ")");
    }
    if (image.empty() || image.depth() != CV_8U ||
        (image.channels() != 1 && image.channels() != 3)) {
      return util::InvalidArgument("point tracker: frame " + std::to_string(frame) +
                                   ": expected an 8-bit grey or BGR image");
    }
    cv::Mat grey;
    if (image.channels() == 3)
      ConvertToGrey(image, &grey);
    else
      grey = image.clone();
    if (frame == first) {
      size = grey.size();
    } else if (grey.size() != size) {
      return util::InvalidArgument("point tracker: frame " + std::to_string(frame) + " is " +
                                   std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                                   ", earlier frames are " + std::to_string(size.width) + "x" +
                                   std::to_string(size.height));
    }
    for (auto& s : samples) s.emplace_back();
    std::vector<cv::Mat> pyr = Pyramid(grey);
    std::vector<int> ids;
    for (int i = 0; i < static_cast<int>(seeds.size()); ++i) ids.push_back(i);
    if (frame > first) Step(prev_pyr, pyr, grey, frame, fwd, ids);
    for (int i = 0; i < static_cast<int>(seeds.size()); ++i) {
      if (seeds[i].frame == frame) {
        util::Status st = StartSeed(i, grey, fwd);
        FGC_RETURN_IF_ERROR(st);
      }
    }
    if (frame <= max_seed && max_seed > first) cache.push_back(grey);
    prev_pyr = std::move(pyr);
    ++next;
    return util::Status::Ok();
  }

  util::Expected<PointTracks> Finish() {
    const int64_t last_added = next - 1;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      if (seeds[i].frame > last_added) {
        return util::InvalidArgument(
            "seed " + std::to_string(i + 1) + ": frame " + std::to_string(seeds[i].frame) +
            " is beyond the last frame read (" + std::to_string(last_added) + ")");
      }
    }
    // Backward pass over the cached frames, from the latest seed down to `first`.
    std::vector<PointState> bwd(seeds.size());
    if (max_seed > first) {
      std::vector<cv::Mat> pyr_next = Pyramid(cache[max_seed - first]);
      for (int64_t k = max_seed - 1; k >= first; --k) {
        std::vector<int> ids;
        for (int i = 0; i < static_cast<int>(seeds.size()); ++i) {
          if (seeds[i].frame == k + 1) {
            util::Status st = StartSeed(i, cache[k + 1 - first], bwd);
            FGC_RETURN_IF_ERROR(st);
          }
          if (seeds[i].frame > k) ids.push_back(i);
        }
        const cv::Mat& grey = cache[k - first];
        std::vector<cv::Mat> pyr = Pyramid(grey);
        Step(pyr_next, pyr, grey, k, bwd, ids);
        pyr_next = std::move(pyr);
      }
    }
    PointTracks t;
    t.first_frame = first;
    t.seeds = seeds;
    t.samples = samples;
    PointTrackSummary& sum = t.summary;
    sum.first_frame = first;
    sum.last_frame = last_added;
    sum.num_points = static_cast<int>(seeds.size());
    sum.fb_rejections = fb_rejections;
    for (const auto& track : samples) {
      int64_t valid = 0;
      for (std::size_t k = 0; k < track.size(); ++k) {
        const PointSample& s = track[k];
        valid += s.valid();
        sum.anchored += s.state == TrackState::kAnchored;
        sum.flow_only += s.state == TrackState::kFlow;
        sum.reacquisitions += s.state == TrackState::kReacquired;
        if (k > 0 && track[k - 1].valid() && !s.valid()) ++sum.losses;
      }
      sum.valid_frames.push_back(valid);
    }
    sum.reanchors = sum.flow_only;
    return t;
  }
};

}  // namespace detail

util::Status PointTracker::Check(const PointTrackerOptions& options,
                                 const std::vector<PointSeed>& seeds, int64_t first_frame,
                                 int64_t last_frame) {
  util::Status st = options.Validate();
  FGC_RETURN_IF_ERROR(st);
  if (seeds.empty()) return util::InvalidArgument("point tracker: no seed points given");
  if (first_frame < 0) return util::InvalidArgument("point tracker: first frame must be >= 0");
  if (last_frame >= 0 && last_frame < first_frame)
    return util::InvalidArgument("point tracker: last frame " + std::to_string(last_frame) +
                                 " is before the first frame " + std::to_string(first_frame));
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const PointSeed& s = seeds[i];
    const std::string name =
        "seed " + std::to_string(i + 1) + " (frame " + std::to_string(s.frame) + ")";
    if (!std::isfinite(s.x_px) || !std::isfinite(s.y_px))
      return util::InvalidArgument(name + ": position must be finite");
    if (s.frame < first_frame || (last_frame >= 0 && s.frame > last_frame)) {
      return util::InvalidArgument(
          name + ": frame is outside the tracked range " + std::to_string(first_frame) + ".." +
          (last_frame >= 0 ? std::to_string(last_frame) : std::string("end")));
    }
  }
  return util::Status::Ok();
}

PointTracker::PointTracker(const PointTrackerOptions& options, std::vector<PointSeed> seeds,
                           int64_t first_frame, int64_t last_frame)
    : impl_(std::make_unique<detail::TrackerImpl>()) {
  // Callers validate first (TrackPoints returns the error); here it is a programmer error.
  const util::Status valid = Check(options, seeds, first_frame, last_frame);
  FGC_CHECK(valid.ok(), valid.message());
  auto& m = *impl_;
  m.opt = options;
  m.seeds = std::move(seeds);
  m.first = m.next = first_frame;
  m.last = last_frame;
  m.max_seed = first_frame;
  for (const PointSeed& s : m.seeds) m.max_seed = std::max(m.max_seed, s.frame);
  m.samples.resize(m.seeds.size());
  m.seed_templ.resize(m.seeds.size());
  m.fwd.resize(m.seeds.size());
}

PointTracker::~PointTracker() = default;
PointTracker::PointTracker(PointTracker&&) noexcept = default;
PointTracker& PointTracker::operator=(PointTracker&&) noexcept = default;

util::Status PointTracker::AddFrame(int64_t frame, const cv::Mat& image) {
  return impl_->Add(frame, image);
}

util::Expected<PointTracks> PointTracker::Finish() { return impl_->Finish(); }

util::Expected<PointTracks> TrackPoints(const std::vector<cv::Mat>& frames,
                                        const std::vector<PointSeed>& seeds,
                                        const PointTrackerOptions& options, int64_t first_frame) {
  util::Status st = PointTracker::Check(options, seeds, first_frame,
                                        first_frame + static_cast<int64_t>(frames.size()) - 1);
  FGC_RETURN_IF_ERROR(st);
  PointTracker tracker(options, seeds, first_frame,
                       first_frame + static_cast<int64_t>(frames.size()) - 1);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    st = tracker.AddFrame(first_frame + static_cast<int64_t>(i), frames[i]);
    FGC_RETURN_IF_ERROR(st);
  }
  return tracker.Finish();
}

util::Status XyptsConvention::Validate() const {
  return util::OptionsCheck()
      .IntInRange("origin_px", origin_px, 0, 1)
      .That(!y_up || image_height_px > 0, "image_height_px",
            "an image height > 0 px when y_up is set", std::to_string(image_height_px));
}

std::string FormatXyptsCsv(const PointTracks& tracks, bool rows_from_frame_zero,
                           const XyptsConvention& convention) {
  const util::Status valid = convention.Validate();
  FGC_CHECK(valid.ok(), valid.message());
  const double x0 = convention.origin_px;
  // y_up: row r (0 = top) becomes H - 1 - r, so the bottom row is y = origin.
  const double y_sign = convention.y_up ? -1.0 : 1.0;
  const double y0 = convention.origin_px + (convention.y_up ? convention.image_height_px - 1 : 0);
  std::string out;
  const std::size_t n = tracks.samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string p = "pt" + std::to_string(i + 1) + "_cam1_";
    out += (i ? "," : "") + p + "X," + p + "Y";
  }
  out += "\n";
  const int64_t row0 = rows_from_frame_zero ? 0 : tracks.first_frame;
  const int64_t end = tracks.first_frame + tracks.num_frames();
  char buf[64];
  for (int64_t f = row0; f < end; ++f) {
    for (std::size_t i = 0; i < n; ++i) {
      if (i) out += ",";
      const PointSample* s = f >= tracks.first_frame ? &tracks.at(int(i), f) : nullptr;
      if (s && s->valid()) {
        std::snprintf(buf, sizeof buf, "%.6f,%.6f", s->x_px + x0, y0 + y_sign * s->y_px);
        out += buf;
      } else {
        out += "NaN,NaN";
      }
    }
    out += "\n";
  }
  return out;
}

util::Status WriteXyptsCsv(const std::string& path, const PointTracks& tracks,
                           bool rows_from_frame_zero, const XyptsConvention& convention) {
  FGC_RETURN_IF_ERROR(convention.Validate());
  FGC_RETURN_IF_ERROR(
      util::WriteFileAtomic(path, FormatXyptsCsv(tracks, rows_from_frame_zero, convention)));
  return util::Status::Ok();
}

util::Status WritePointDiagnosticsCsv(const std::string& path, const PointTracks& tracks,
                                      double fps) {
  util::AtomicFileWriter w(path);
  w.stream() << "frame,time_s,point,x_px,y_px,state,corr,fb_error_px\n";
  for (int p = 0; p < static_cast<int>(tracks.samples.size()); ++p) {
    for (int64_t k = 0; k < tracks.num_frames(); ++k) {
      const int64_t fr = tracks.first_frame + k;
      const PointSample& s = tracks.at(p, fr);
      w.stream() << fr << ',' << util::FormatDouble(fr / fps) << ',' << p + 1 << ','
                 << util::FormatDouble(s.x_px) << ',' << util::FormatDouble(s.y_px) << ','
                 << ToString(s.state) << ',' << util::FormatDouble(s.corr) << ','
                 << util::FormatDouble(s.fb_error_px) << '\n';
    }
  }
  return w.Commit();
}

}  // namespace fgc::vision
