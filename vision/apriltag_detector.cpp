#include "fgc/vision/apriltag_detector.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>

#include <opencv2/imgproc.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>
}

#include "fgc/util/options_check.h"
#include "fgc/util/status.h"
#include "fgc/vision/edge_profile.h"

namespace fgc::vision {
namespace {

// Debian's apriltag library is built with its debug_print enabled: it writes
// "apriltag.c:457:homography_compute2(): WRN: Matrix is singular." to stderr for
// degenerate quads (harmless, the quad is dropped), which would interleave with
// our one-line messages. What the library writes to stderr during a detection
// goes to a scratch file instead; FGC_THIRD_PARTY_LOGS=1 keeps it on stderr.
// One detection at a time per process (the mutex), as fd 2 is process-wide.
class ScopedStderrToScratch {
 public:
  ScopedStderrToScratch() {
    static const bool keep = std::getenv("FGC_THIRD_PARTY_LOGS") != nullptr;
    static const int scratch = [] {
      std::FILE* f = std::tmpfile();  // lives for the process (unlinked already)
      return f ? fileno(f) : -1;
    }();
    if (keep || scratch < 0) return;
    lock_ = std::unique_lock<std::mutex>(Mutex());
    std::fflush(stderr);
    saved_ = ::dup(2);
    if (saved_ < 0 || ::dup2(scratch, 2) < 0) return;
    scratch_ = scratch;
  }
  ~ScopedStderrToScratch() {
    if (scratch_ < 0) {
      if (saved_ >= 0) ::close(saved_);
      return;
    }
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
    if (::ftruncate(scratch_, 0) == 0) ::lseek(scratch_, 0, SEEK_SET);
  }
  ScopedStderrToScratch(const ScopedStderrToScratch&) = delete;
  ScopedStderrToScratch& operator=(const ScopedStderrToScratch&) = delete;

 private:
  static std::mutex& Mutex() {
    static std::mutex m;
    return m;
  }
  std::unique_lock<std::mutex> lock_;
  int saved_ = -1, scratch_ = -1;
};

}  // namespace
}  // namespace fgc::vision

namespace fgc::vision {
namespace {

struct FamilyFns {
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

const std::map<std::string, FamilyFns>& Families() {
  static const std::map<std::string, FamilyFns> kFamilies = {
      {"tag36h11", {tag36h11_create, tag36h11_destroy}},
      {"tag36h10", {tag36h10_create, tag36h10_destroy}},
      {"tag25h9", {tag25h9_create, tag25h9_destroy}},
      {"tag16h5", {tag16h5_create, tag16h5_destroy}},
      {"tagCircle21h7", {tagCircle21h7_create, tagCircle21h7_destroy}},
      {"tagStandard41h12", {tagStandard41h12_create, tagStandard41h12_destroy}},
      {"tagStandard52h13", {tagStandard52h13_create, tagStandard52h13_destroy}},
  };
  return kFamilies;
}

cv::Point2d LineIntersection(const cv::Vec3d& a, const cv::Vec3d& b) {
  cv::Vec3d p = a.cross(b);
  return {p[0] / p[2], p[1] / p[2]};
}

// Homogeneous line through two points.
cv::Vec3d LineThrough(const cv::Point2d& p, const cv::Point2d& q) {
  return cv::Vec3d(p.x, p.y, 1).cross(cv::Vec3d(q.x, q.y, 1));
}

// Buffers of SubpixelRefine, kept between edges and calls (one set per thread) so that a frame
// allocates nothing.
struct RefineScratch {
  std::vector<double> profiles;  // stations x nprof
  std::vector<double> off_x, off_y;
  std::vector<cv::Point2d> origins, pts;
  std::vector<double> lows, highs;
};

// Refines the four edges of a quad: along each edge, at many stations, the
// grey profile across the edge is sampled and its sub-pixel edge position
// found as the point where the profile crosses the mid level between the
// dark and bright plateaus (robust to blur, unbiased for a symmetric PSF);
// a total-least-squares line is fitted to those points; corners are the
// intersections of adjacent lines. Returns false (corners unchanged) when an
// edge has too few usable stations.
bool SubpixelRefine(const cv::Mat& grey, std::array<cv::Point2d, 4>* corners) {
  thread_local RefineScratch scratch;
  std::vector<double>& profiles = scratch.profiles;
  std::vector<cv::Point2d>& origins = scratch.origins;
  std::vector<double>&lows = scratch.lows, &highs = scratch.highs;
  const std::array<cv::Point2d, 4> c = *corners;
  const cv::Point2d centre = DiagonalIntersection(c);
  std::array<cv::Vec3d, 4> lines;
  for (int e = 0; e < 4; ++e) {
    const cv::Point2d a = c[e], b = c[(e + 1) % 4];
    const cv::Point2d d = b - a;
    const double len = std::hypot(d.x, d.y);
    if (len < 8) return false;
    const cv::Point2d u = d / len;
    cv::Point2d n(-u.y, u.x);
    // Orient the normal outwards (away from the tag centre): inside is black.
    const cv::Point2d mid = 0.5 * (a + b);
    if ((mid - centre).dot(n) < 0) n = -n;
    // Half-width of the profile: 0.6 of a bit cell (edge/8 for 36h11), so that
    // with the 1 px anti-aliasing and interpolation footprint the ends stay in
    // the black border and the white ring and never see the data bits.
    const double cell = len / 8.0;
    const double half = std::clamp(0.6 * cell, 1.5, 6.0);
    const int nprof = static_cast<int>(std::round(2 * half / 0.25)) + 1;
    const double step = 2 * half / (nprof - 1);  // samples span exactly [-half, half]
    const int stations = std::max(4, static_cast<int>(len));
    profiles.clear();
    origins.clear();
    lows.clear();
    highs.clear();
    const auto np = static_cast<size_t>(nprof);
    // Offsets of the samples from the station, the same for every station of the edge.
    scratch.off_x.resize(np);
    scratch.off_y.resize(np);
    for (int k = 0; k < nprof; ++k) {
      const double off = -half + k * step;
      scratch.off_x[static_cast<size_t>(k)] = off * n.x;
      scratch.off_y[static_cast<size_t>(k)] = off * n.y;
    }
    const double* off_x = scratch.off_x.data();
    const double* off_y = scratch.off_y.data();
    profiles.resize(static_cast<size_t>(stations) * np);
    size_t kept = 0;  // stations whose whole profile is inside the image
    const int q = std::max(2, static_cast<int>(std::round(0.75 / step)));  // plateau: outer 0.75 px
    const uint8_t* data = grey.data;
    const size_t stride = grey.step[0];
    for (int s = 0; s < stations; ++s) {
      // Stay away from the corners, where the neighbouring edge mixes in.
      const double t = 0.12 + 0.76 * (s + 0.5) / stations;
      const cv::Point2d p0 = a + t * d;
      // The samples lie in order on a segment (x and y monotonic in k): when both ends can be
      // interpolated, every sample can. A station with a sample outside the image is dropped.
      if (!InsideForBilinear(grey, p0.x + off_x[0], p0.y + off_y[0]) ||
          !InsideForBilinear(grey, p0.x + off_x[nprof - 1], p0.y + off_y[nprof - 1]))
        continue;
      double* prof = &profiles[kept * np];
      SampleProfile(data, stride, p0.x, p0.y, off_x, off_y, nprof, prof);
      double lo = 0, hi = 0;
      for (int k = 0; k < q; ++k) {
        lo += prof[k];
        hi += prof[nprof - 1 - k];
      }
      lows.push_back(lo / q);
      highs.push_back(hi / q);
      origins.push_back(p0);
      ++kept;
    }
    if (origins.size() < 4) return false;
    // Dark and bright levels of the whole edge (medians: robust to noise and
    // to a station that touches something else).
    auto median = [](std::vector<double>& v) {  // reorders v (not needed afterwards)
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    const double lo = median(lows), hi = median(highs);
    if (hi - lo < 20) return false;  // no clear dark->bright edge
    std::vector<cv::Point2d>& pts = scratch.pts;
    pts.clear();
    // Edge position from the area under the normalised profile: for a step from lo to hi at
    // offset x0 on [-h, h], integral((v - lo)/(hi - lo)) = h - x0, for any symmetric blur. Uses
    // the whole profile, so it averages the noise better than a single threshold crossing.
    const double range = hi - lo;
    for (size_t s = 0; s < kept; s += 4) {
      const size_t count = std::min<size_t>(4, kept - s);
      double areas[4];
      ProfileAreas(&profiles[s * np], np, count, lo, range, areas);
      for (size_t j = 0; j < count; ++j) {
        const double x0 = half - areas[j] * step;
        if (std::abs(x0) > half - 0.75) continue;
        pts.push_back(origins[s + j] + x0 * n);
      }
    }
    if (static_cast<int>(pts.size()) < std::max(4, stations / 3)) return false;
    // Total least squares line.
    cv::Point2d m(0, 0);
    for (const auto& p : pts) m += p;
    m *= 1.0 / static_cast<double>(pts.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (const auto& p : pts) {
      const cv::Point2d r = p - m;
      sxx += r.x * r.x;
      sxy += r.x * r.y;
      syy += r.y * r.y;
    }
    const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);  // direction of the line
    const cv::Point2d dir(std::cos(theta), std::sin(theta));
    lines[static_cast<size_t>(e)] = LineThrough(m, m + dir);
  }
  std::array<cv::Point2d, 4> out;
  for (int k = 0; k < 4; ++k)
    out[static_cast<size_t>(k)] =
        LineIntersection(lines[static_cast<size_t>((k + 3) % 4)], lines[static_cast<size_t>(k)]);
  // Reject a refinement that moved a corner implausibly far.
  for (int k = 0; k < 4; ++k)
    if (cv::norm(out[static_cast<size_t>(k)] - c[static_cast<size_t>(k)]) > 2.0) return false;
  *corners = out;
  return true;
}

}  // namespace

std::vector<std::string> SupportedTagFamilies() {
  std::vector<std::string> v;
  for (const auto& kv : Families()) v.push_back(kv.first);
  return v;
}

bool IsSupportedTagFamily(const std::string& name) { return Families().count(name) > 0; }

cv::Point2d DiagonalIntersection(const std::array<cv::Point2d, 4>& c) {
  return LineIntersection(LineThrough(c[0], c[2]), LineThrough(c[1], c[3]));
}

util::Status AprilTagDetectorOptions::Validate() const {
  return util::OptionsCheck()
      .That(IsSupportedTagFamily(family), "family", "a supported tag family", "'" + family + "'")
      .InRange("quad_decimate", quad_decimate, 1.0, 64.0)
      .Finite("quad_sigma", quad_sigma, "px")
      .IntInRange("threads", threads, 1, 256)
      .NonNegative("decode_sharpening", decode_sharpening)
      .IntInRange("max_bits_corrected", max_bits_corrected, 0, 3)  // the C library's limit
      .Finite("min_margin", min_margin);
}

namespace {

// The C library keeps a family's decoding table in the family object (fam->impl, built by
// apriltag_detector_add_family_bits for the first detector it is added to; 36 MB and 60-80 ms
// for tag36h11 with 2 bits corrected, half of it page faults) and frees it when a detector
// holding the family is destroyed. Here one family object per (family, bits corrected) is
// built once per process and shared by every detector: the table is only read while
// detecting, so sharing is safe across threads. Kept until exit (reachable, not a leak).
apriltag_family_t* SharedFamily(const std::string& name, int bits_corrected) {
  static std::mutex mutex;
  static auto* families = new std::map<std::pair<std::string, int>, apriltag_family_t*>();
  const std::lock_guard<std::mutex> lock(mutex);
  apriltag_family_t*& family = (*families)[{name, bits_corrected}];
  if (!family) {
    family = Families().at(name).create();
    // Builds the table; the detector is released without clearing its families (below).
    apriltag_detector_t* td = apriltag_detector_create();
    apriltag_detector_add_family_bits(td, family, bits_corrected);
    zarray_clear(td->tag_families);
    apriltag_detector_destroy(td);
  }
  return family;
}

}  // namespace

AprilTagDetector::AprilTagDetector(const AprilTagDetectorOptions& options) : options_(options) {
  const util::Status valid = options.Validate();
  FGC_CHECK(valid.ok(), "AprilTagDetectorOptions: " + valid.message());
  family_ = SharedFamily(options.family, options.max_bits_corrected);
  td_ = apriltag_detector_create();
  apriltag_detector_add_family_bits(td_, family_, options.max_bits_corrected);  // table exists
  td_->quad_decimate = static_cast<float>(options.quad_decimate);
  td_->quad_sigma = static_cast<float>(options.quad_sigma);
  td_->nthreads = options.threads;
  td_->refine_edges = options.refine_edges;
  td_->decode_sharpening = options.decode_sharpening;
}

AprilTagDetector::~AprilTagDetector() {
  // Not apriltag_detector_clear_families: that would free the shared family's table.
  zarray_clear(td_->tag_families);
  apriltag_detector_destroy(td_);
}

int AprilTagDetector::black_width_cells() const { return family_->width_at_border; }
int AprilTagDetector::total_width_cells() const { return family_->total_width; }
int AprilTagDetector::family_size() const { return static_cast<int>(family_->ncodes); }

std::vector<TagDetection> AprilTagDetector::Detect(const cv::Mat& grey, const cv::Rect& roi) const {
  return Detect(grey, std::vector<cv::Rect>{roi});
}

std::vector<TagDetection> AprilTagDetector::Detect(const cv::Mat& grey,
                                                   const std::vector<cv::Rect>& rois) const {
  FGC_CHECK(grey.type() == CV_8UC1, "AprilTagDetector::Detect needs an 8-bit grey image");
  std::vector<TagDetection> out;
  if (rois.empty()) return out;
  // One redirection for all regions (it costs ~6 system calls).
  const ScopedStderrToScratch quiet;
  for (const cv::Rect& roi : rois) DetectInside(grey, roi, &out);
  return out;
}

void AprilTagDetector::DetectInside(const cv::Mat& grey, const cv::Rect& roi_in,
                                    std::vector<TagDetection>* all) const {
  cv::Rect roi = roi_in.area() > 0 ? (roi_in & cv::Rect(0, 0, grey.cols, grey.rows))
                                   : cv::Rect(0, 0, grey.cols, grey.rows);
  if (roi.width < 16 || roi.height < 16) return;
  cv::Mat sub = grey(roi);
  // image_u8_t over the Mat's own buffer (stride = row step); the library only
  // reads it. Built here because image_u8_* helpers are not exported by the
  // Debian build.
  image_u8_t im = {sub.cols, sub.rows, static_cast<int32_t>(sub.step[0]), sub.data};
  zarray_t* dets = apriltag_detector_detect(td_, &im);
  std::vector<TagDetection> out;
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* det;
    zarray_get(dets, i, &det);
    if (det->decision_margin < options_.min_margin) continue;
    TagDetection t;
    t.id = det->id;
    t.margin = det->decision_margin;
    t.hamming = det->hamming;
    for (int k = 0; k < 4; ++k)
      t.corners_px[static_cast<size_t>(k)] = cv::Point2d(
          det->p[k][0] + kAprilTagPixelOffset + roi.x, det->p[k][1] + kAprilTagPixelOffset + roi.y);
    if (options_.subpixel_refine) SubpixelRefine(grey, &t.corners_px);
    t.centre_px = DiagonalIntersection(t.corners_px);
    out.push_back(t);
  }
  apriltag_detections_destroy(dets);
  // Sorted by id within the region (the library's order is its own).
  std::sort(out.begin(), out.end(),
            [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  all->insert(all->end(), out.begin(), out.end());
}

namespace {

cv::Mat FamilyBitmap(apriltag_family_t* family, int id) {
  FGC_CHECK(id >= 0 && id < static_cast<int>(family->ncodes), "tag id out of the family");
  // The library's own rendering. Its image_u8_t comes from calloc (image_u8_create),
  // and image_u8_destroy is not exported by the Debian build, so release it
  // the way image_u8_destroy does: free(buf), free(struct).
  image_u8_t* im = apriltag_to_image(family, id);
  FGC_CHECK(im != nullptr, "apriltag_to_image failed");
  cv::Mat img =
      cv::Mat(im->height, im->width, CV_8UC1, im->buf, static_cast<size_t>(im->stride)).clone();
  std::free(im->buf);
  std::free(im);
  return img;
}

}  // namespace

cv::Mat AprilTagDetector::TagBitmap(int id) const { return FamilyBitmap(family_, id); }

cv::Mat AprilTagBitmap(const std::string& family, int id, int* black_width_cells) {
  FGC_CHECK(IsSupportedTagFamily(family), "unknown tag family " + family);
  const FamilyFns& fns = Families().at(family);
  apriltag_family_t* f = fns.create();
  if (black_width_cells) *black_width_cells = f->width_at_border;
  cv::Mat img;
  try {
    img = FamilyBitmap(f, id);
  } catch (...) {
    fns.destroy(f);
    throw;
  }
  fns.destroy(f);
  return img;
}

int TagFamilySize(const std::string& family) {
  FGC_CHECK(IsSupportedTagFamily(family), "unknown tag family " + family);
  const FamilyFns& fns = Families().at(family);
  apriltag_family_t* f = fns.create();
  const int n = static_cast<int>(f->ncodes);
  fns.destroy(f);
  return n;
}

}  // namespace fgc::vision
