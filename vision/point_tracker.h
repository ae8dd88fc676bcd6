#pragma once
// Markerless point tracking of legacy footage (DLTdv-style digitising without
// fiducials): pyramidal Lucas-Kanade from frame to frame, re-anchored against
// the point's template so the track does not drift, a forward-backward
// consistency check, NaN when the point is lost, and re-acquisition by a
// template search when the point shows up again.
//
//   vision::PointTrackerOptions opt;                      // documented defaults
//   vision::PointTracker tracker(opt, {{0, 320.5, 200.25}}, /*first*/0, /*last*/599);
//   for (each frame k = first..last in order) tracker.AddFrame(k, image);   // grey or BGR
//   util::Expected<vision::PointTracks> tracks = tracker.Finish();
//   vision::WriteXyptsCsv("xypts.csv", *tracks);
//
// A seed can sit on any frame of the range: the point is tracked forwards from
// its seed frame as frames arrive, and backwards from it in Finish() (frames
// before the latest seed are kept, in grey, for that).
//
// Pixel convention: OpenCV's -- x right, y down, origin at the CENTRE of the
// top-left pixel (pixel centres at integer coordinates, 0-based). Seeds are
// given and tracks are returned in this convention. (MATLAB/DLTdv's image
// axes are 1-based: add 1 to x and y to get them.)
//
// Per-frame algorithm for one point (p = its position in the previous frame):
//  1. LK: calcOpticalFlowPyrLK p -> q (previous -> current frame), then back
//     q -> p'; forward-backward error |p' - p| must be <= fb_max_error_px.
//  2. Anchor: ECC alignment (shift + turn by default; zero-mean normalised, so
//     robust to brightness changes) of the anchor template -- the patch cut at the seed --
//     in the current frame, started at q. If its correlation is >=
//     anchor_min_corr and it moves q by <= anchor_max_correction_px, the
//     anchored position is the answer: the error no longer accumulates.
//  3. Appearance changed (lost_corr <= corr < anchor_min_corr) but LK is
//     consistent: take q and re-anchor, i.e. replace the template by the patch
//     at q (drift then only grows at re-anchors, not every frame).
//  4. Otherwise (LK failed, FB error too large, corr < lost_corr): search the
//     template by normalised cross-correlation in a window around the last good
//     position; accept if the ECC-refined correlation >= reacquire_min_corr,
//     else the point is lost in this frame (NaN) and the search is repeated on
//     later frames.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fgc/util/status.h"

namespace fgc::vision {

// Motion model of the template alignment (anchoring).
enum class AnchorMotion : uint8_t {
  kTranslation,  // shift only
  kEuclidean,    // shift and turn: a turning target keeps its seed template
};

struct PointTrackerOptions {
  // Lucas-Kanade window (side, odd) [px]. Larger is more robust, smaller more local.
  int lk_window_px = 21;
  // Pyramid levels above the full-resolution image (motion up to ~lk_window * 2^levels / 2).
  int lk_pyramid_levels = 3;
  // LK iteration stop: this many iterations or a step below lk_epsilon_px [px].
  int lk_max_iterations = 30;
  double lk_epsilon_px = 0.01;
  // Forward-backward consistency: max |back-tracked - start| [px].
  double fb_max_error_px = 1.0;
  // Anchor template half size [px]: the template is (2h+1) x (2h+1) around the point.
  int template_half_px = 12;
  // Motion model of the anchoring (Euclidean: turns of the target up to ~30 deg
  // do not force a re-anchor).
  AnchorMotion anchor_motion = AnchorMotion::kEuclidean;
  // Accept the anchored (template-aligned) position when the ECC correlation
  // coefficient is at least this [-] and ...
  double anchor_min_corr = 0.85;
  // ... it moves the LK estimate by at most this [px].
  double anchor_max_correction_px = 2.0;
  // Below this correlation with the template the LK estimate is not trusted
  // either: the point is occluded / lost [-].
  double lost_corr = 0.5;
  // Re-acquisition: search the template within +- this radius around the last
  // good position [px] ...
  int reacquire_radius_px = 30;
  // ... widened by this much per frame the point has been lost [px/frame], up
  // to reacquire_max_radius_px [px] ...
  double reacquire_growth_px_per_frame = 3.0;
  int reacquire_max_radius_px = 90;
  // ... and accept a match only with at least this correlation [-].
  double reacquire_min_corr = 0.9;
  // ECC refinement stop: iterations, or a change of the correlation coefficient
  // below ecc_epsilon between iterations [-].
  int ecc_max_iterations = 50;
  double ecc_epsilon = 1e-6;

  util::Status Validate() const;
};

// A point to track, given on one frame (0-based index in the whole video).
struct PointSeed {
  int64_t frame = 0;
  double x_px = 0, y_px = 0;  // OpenCV convention (pixel centres at integers)
};

// How a frame's position came about (for diagnostics and the overlay).
enum class TrackState : uint8_t {
  kNone = 0,    // not reached (outside the tracked range) or lost: NaN
  kSeed,        // the seed itself
  kAnchored,    // LK then aligned to the anchor template (no drift)
  kFlow,        // LK only; template re-anchored here
  kReacquired,  // found again by template search after a loss
};
const char* ToString(TrackState s);

struct PointSample {
  double x_px = std::numeric_limits<double>::quiet_NaN();
  double y_px = std::numeric_limits<double>::quiet_NaN();
  TrackState state = TrackState::kNone;
  float corr = std::numeric_limits<float>::quiet_NaN();         // template correlation [-]
  float fb_error_px = std::numeric_limits<float>::quiet_NaN();  // forward-backward error [px]
  bool valid() const { return state != TrackState::kNone; }
};

struct PointTrackSummary {
  int64_t first_frame = 0, last_frame = -1;
  int num_points = 0;
  std::vector<int64_t> valid_frames;  // per point
  int64_t anchored = 0, flow_only = 0, reanchors = 0, losses = 0, reacquisitions = 0,
          fb_rejections = 0;
  std::string BriefReport() const;
};

struct PointTracks {
  int64_t first_frame = 0;  // frame of samples[i][0]
  std::vector<PointSeed> seeds;
  std::vector<std::vector<PointSample>> samples;  // [point][frame - first_frame]
  PointTrackSummary summary;
  int64_t num_frames() const { return samples.empty() ? 0 : int64_t(samples[0].size()); }
  const PointSample& at(int point, int64_t frame) const {
    return samples[point][frame - first_frame];
  }
};

namespace detail {
struct TrackerImpl;
}

class PointTracker {
 public:
  // Frames first_frame..last_frame (0-based, inclusive) will be added in order.
  // Checks the options and that every seed frame lies in the range; the
  // position of a seed is checked against the image size in AddFrame().
  // Bad options or seeds are a programmer error here (FGC_CHECK): call Check() first.
  PointTracker(const PointTrackerOptions& options, std::vector<PointSeed> seeds,
               int64_t first_frame, int64_t last_frame);
  ~PointTracker();
  PointTracker(PointTracker&&) noexcept;
  PointTracker& operator=(PointTracker&&) noexcept;

  // The same checks as the constructor, as a Status.
  static util::Status Check(const PointTrackerOptions& options, const std::vector<PointSeed>& seeds,
                            int64_t first_frame, int64_t last_frame);

  // Next frame (grey CV_8UC1 or BGR CV_8UC3, all the same size). `frame` must
  // be the next index of the range. Errors: wrong frame order/size, a seed
  // outside the image ("seed 2 (frame 10): (700, 20) px is outside the 640x368 image").
  util::Status AddFrame(int64_t frame, const cv::Mat& image);
  // Backward tracking from the seeds; returns the tracks. Fails when frames are
  // missing (a seed frame was never added).
  util::Expected<PointTracks> Finish();

 private:
  std::unique_ptr<detail::TrackerImpl> impl_;
};

// Convenience: tracks over an in-memory clip (frames[i] is frame first_frame + i).
util::Expected<PointTracks> TrackPoints(const std::vector<cv::Mat>& frames,
                                        const std::vector<PointSeed>& seeds,
                                        const PointTrackerOptions& options = {},
                                        int64_t first_frame = 0);

// Pixel convention of a written xypts file (the tracker works in OpenCV's, above). Defaults:
// OpenCV's, 0-based with y down, as earlier versions wrote. DLTdv8's own files are 1-based with
// y up from the bottom row: origin_px 1, y_up, and the image height.
struct XyptsConvention {
  int origin_px = 0;        // index of the first pixel centre: 0 (OpenCV) or 1 (MATLAB/DLTdv8)
  bool y_up = false;        // y = (image_height_px - 1 - y_opencv) + origin_px
  int image_height_px = 0;  // rows of the image; needed (> 0) for y_up
  util::Status Validate() const;  // names the field, the allowed range and the value
};

// DLTdv xypts layout: header "pt1_cam1_X,pt1_cam1_Y,pt2_cam1_X,...", one row
// per frame, "NaN" where the point is not tracked. rows_from_frame_zero: rows
// start at frame 0 (DLTdv: row i is frame i), frames before the tracked range
// are NaN; otherwise the first row is tracks.first_frame. Pixels in `convention`
// (x = x_opencv + origin_px). Atomic write; an invalid convention is an error (Write) or a
// programmer error (Format, std::logic_error).
util::Status WriteXyptsCsv(const std::string& path, const PointTracks& tracks,
                           bool rows_from_frame_zero = true,
                           const XyptsConvention& convention = {});
std::string FormatXyptsCsv(const PointTracks& tracks, bool rows_from_frame_zero = true,
                           const XyptsConvention& convention = {});

// Per-frame diagnostics of every point: header "frame,time_s,point,x_px,y_px,state,corr,
// fb_error_px", one row per point (1-based) and tracked frame, point by point; time_s =
// frame / fps. Written as it is formatted (one row in memory), atomically.
util::Status WritePointDiagnosticsCsv(const std::string& path, const PointTracks& tracks,
                                      double fps);

}  // namespace fgc::vision
