#pragma once
// AprilTag tracking through a video: detection (full frame, or in regions of
// interest around the previous frame's tags), optional pose per tag with a
// calibrated camera, and the tracks CSV of `fgc track`.
//
//   TagTrackerOptions opt;  opt.tag_size_m = 0.03;  opt.camera = camera;
//   AprilTagTracker tracker(opt);
//   for each grey frame: std::vector<TagObservation> obs = tracker.Process(grey, index, time_s);
// or all at once:
//   auto summary = TrackVideo(&source, opt, &rows);   // rows: one per frame and tag
//   WriteTracksCsv("tracks.csv", rows, /*with_pose=*/true);

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fgc/util/status.h"
#include "fgc/vision/apriltag_detector.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/video_source.h"

namespace fgc::vision {

struct TagTrackerOptions {
  AprilTagDetectorOptions detector;
  // Black-square edge of every tag [m] (needed for poses); per-id overrides below.
  double tag_size_m = 0.0;
  std::map<int, double> tag_size_by_id_m;
  // Calibrated camera: poses (camera_T_tag) and reprojection errors. Without
  // it only pixel coordinates are produced.
  std::optional<CameraModel> camera;
  // Re-detect inside regions of interest around the previous frame's tags;
  // the whole frame is searched when a tag is lost, on the first frame, and
  // every full_frame_interval frames (to pick up new tags; 0 = never).
  bool roi_redetect = true;
  double roi_grow = 0.3;  // ROI = tag bounding box grown by this fraction of its size on each side
  int roi_min_pad_px = 16;  // ... and by at least this many pixels
  int full_frame_interval = 0;
  // A tag seen within this many frames but missing now counts as lost. A lost tag is looked
  // for in its last region of interest every frame (a tag a leg hid reappears there), and in the
  // whole frame at once when it goes missing (a tag that jumped), then only on every
  // lost_search_interval-th frame: a tag hidden for seconds, or a covered camera, costs a
  // fraction of the frame time instead of a full search per frame. lost_search_decimate > 1
  // makes those searches coarse (quad decimation multiplied by it: a quarter of the pixels at 2;
  // the tags found are then detected again at the normal settings in their regions, so the
  // precision is the normal one): cheaper, but tags under ~40 px are missed.
  int lost_search_frames = 600;
  int lost_search_interval = 4;
  double lost_search_decimate = 1.0;
  // TrackVideo: frames decoded ahead on a second thread (vision/frame_prefetch.h), so decoding
  // overlaps detection, and poses (with a camera) made on a third; 0 = everything in the calling
  // thread. Results are the same either way, to the bit.
  int prefetch_frames = 4;
  // Tags to keep (empty = all).
  std::vector<int> only_ids;

  double TagSize(int id) const;
  util::Status Validate() const;
};

// One tag in one frame (a row of tracks.csv).
struct TagObservation {
  int64_t frame = 0;
  double time_s = 0;
  // id, corners (AprilTag order), centre, margin; OpenCV pixels. With a
  // distorted camera the centre is the projective centre of the undistorted
  // corners, distorted back.
  TagDetection detection;
  bool has_pose = false;
  Eigen::Isometry3d camera_T_tag = Eigen::Isometry3d::Identity();  // [m]
  double reproj_px = 0;  // RMS reprojection error of the four corners
};

// Pose of a square tag from its four corners: IPPE (solvePnP IPPE_SQUARE)
// then Levenberg-Marquardt refinement. Returns the RMS reprojection error [px].
double EstimateTagPose(const CameraModel& camera, const std::array<cv::Point2d, 4>& corners_px,
                       double size_m, Eigen::Isometry3d* camera_T_tag);

struct TrackStats {
  int64_t frames = 0;
  int64_t full_frame_detections = 0;  // frames searched whole
  int64_t roi_detections = 0;         // frames searched in ROIs only
  int64_t lost_searches = 0;          // bounded whole-frame searches for lost tags (coarse)
  int64_t observations = 0;
};

class AprilTagTracker {
 public:
  explicit AprilTagTracker(const TagTrackerOptions& options);
  // Detects (and, with a camera, poses) the tags of one 8-bit grey frame.
  std::vector<TagObservation> Process(const cv::Mat& grey, int64_t frame, double time_s);
  // Process in two steps: Detect (no poses: has_pose false) then AddPoses gives what Process
  // gives. AddPoses reads only the options, so it may run on another thread while the next
  // frames are detected (TrackVideo does: poses are not needed to track).
  std::vector<TagObservation> Detect(const cv::Mat& grey, int64_t frame, double time_s);
  void AddPoses(std::vector<TagObservation>* observations) const;
  // Forget the previous detections (next frame is searched whole).
  void Reset() {
    previous_.clear();
    last_seen_.clear();
    last_detection_.clear();
    frames_to_lost_search_ = 0;
  }
  const TrackStats& stats() const { return stats_; }
  const TagTrackerOptions& options() const { return options_; }

 private:
  std::vector<TagDetection> DetectRois(const cv::Mat& grey,
                                       const std::vector<TagDetection>& around) const;
  // The bounded search for lost tags (see lost_search_interval): detections of tags not in
  // `found`, at the normal settings.
  std::vector<TagDetection> SearchLost(const cv::Mat& grey, const std::set<int>& found);
  TagTrackerOptions options_;
  AprilTagDetector detector_;
  std::unique_ptr<AprilTagDetector> coarse_detector_;  // for lost tags
  std::vector<TagDetection> previous_;
  std::map<int, int64_t> last_seen_;            // tag id -> last frame it was detected in
  std::map<int, TagDetection> last_detection_;  // tag id -> where it was then
  int frames_to_lost_search_ = 0;
  TrackStats stats_;
};

struct TrackSummary {
  TrackStats stats;
  int64_t frames_without_tags = 0;
  std::map<int, int64_t> frames_per_tag;  // tag id -> frames it was seen in
  double seconds = 0;
  double fps() const { return seconds > 0 ? static_cast<double>(stats.frames) / seconds : 0; }
  std::string BriefReport() const;
};

// Tracks every frame of the source (util::Progress on a terminal). Fails with
// the source's error (naming file and frame) on unreadable frames.
util::Expected<TrackSummary> TrackVideo(VideoSource* source, const TagTrackerOptions& options,
                                        std::vector<TagObservation>* rows, bool progress = true);

// tracks.csv: frame, time_s, tag_id, cx_px, cy_px, c0x_px, c0y_px ... c3y_px,
// margin[, tx_mm, ty_mm, tz_mm, rx_rad, ry_rad, rz_rad, reproj_px]. Atomic.
util::Status WriteTracksCsv(const std::string& path, const std::vector<TagObservation>& rows,
                            bool with_pose);
// Reads it back (pose columns optional) as a stream (util::CsvReader: up-front file checks,
// size limit 2 GiB, progress bar over 8 MB); the first bad cell fails at once naming
// file:line and the column.
util::Expected<std::vector<TagObservation>> ReadTracksCsv(const std::string& path);
// Same from the file's text (`source` names it in messages).
util::Expected<std::vector<TagObservation>> ParseTracksCsv(const std::string& text,
                                                           const std::string& source);

}  // namespace fgc::vision
