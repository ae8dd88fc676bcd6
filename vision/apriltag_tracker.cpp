#include "fgc/vision/apriltag_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "fgc/util/atomic_file.h"
#include "fgc/util/bounded_queue.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/util/progress.h"
#include "fgc/vision/frame_prefetch.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::vision {

double TagTrackerOptions::TagSize(int id) const {
  auto it = tag_size_by_id_m.find(id);
  return it != tag_size_by_id_m.end() ? it->second : tag_size_m;
}

util::Status TagTrackerOptions::Validate() const {
  util::OptionsCheck check;
  check.Nested("detector", detector.Validate()).NonNegative("tag_size_m", tag_size_m, "m");
  for (const auto& [id, size_m] : tag_size_by_id_m)
    check.Positive("tag_size_by_id_m[]", size_m, "m").AtLeast("tag_size_by_id_m id", id, 0);
  if (camera) {
    FGC_RETURN_IF_ERROR(check.status());
    FGC_RETURN_IF_ERROR(camera->Validate());
    check.That(tag_size_m > 0 || !tag_size_by_id_m.empty(), "tag_size_m",
               "the tag size (> 0 m) for poses", util::FormatNumber(tag_size_m));
  }
  return check.NonNegative("roi_grow", roi_grow)
      .AtLeast("roi_min_pad_px", roi_min_pad_px, 0)
      .AtLeast("full_frame_interval", full_frame_interval, 0)
      .AtLeast("lost_search_frames", lost_search_frames, 0)
      .AtLeast("lost_search_interval", lost_search_interval, 1)
      .InRange("lost_search_decimate", lost_search_decimate, 1.0, 8.0)
      .IntInRange("prefetch_frames", prefetch_frames, 0, 64);
}

double EstimateTagPose(const CameraModel& camera, const std::array<cv::Point2d, 4>& corners_px,
                       double size_m, Eigen::Isometry3d* camera_T_tag) {
  std::vector<cv::Point3d> obj;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector3d c = TagCorner(k, size_m);  // IPPE_SQUARE's required order
    obj.emplace_back(c.x(), c.y(), c.z());
  }
  std::vector<cv::Point2d> img(corners_px.begin(), corners_px.end());
  // A fisheye lens's corners are solved as ideal pinhole pixels (ForPnp), its error measured
  // in its own pixels.
  const CameraModel::PnpInput in = camera.ForPnp(img);
  cv::Mat rvec, tvec;
  cv::solvePnP(obj, in.points_px, in.K, in.D, rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE);
  cv::solvePnPRefineLM(obj, in.points_px, in.K, in.D, rvec, tvec);
  const std::vector<cv::Point2d> proj = camera.ProjectPoints(obj, rvec, tvec);
  double ss = 0;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d d = proj[static_cast<size_t>(k)] - img[static_cast<size_t>(k)];
    ss += d.dot(d);
  }
  *camera_T_tag =
      PoseFromRvecTvec(cv::Vec3d(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)),
                       cv::Vec3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
  return std::sqrt(ss / 4);
}

AprilTagTracker::AprilTagTracker(const TagTrackerOptions& options)
    : options_(options), detector_(options.detector) {
  // Callers validate first (TrackTags returns the error); here it is a programmer error.
  const util::Status valid = options.Validate();
  FGC_CHECK(valid.ok(), valid.message());
  if (options.lost_search_decimate > 1.0) {
    AprilTagDetectorOptions coarse = options.detector;
    coarse.quad_decimate = std::min(64.0, coarse.quad_decimate * options.lost_search_decimate);
    coarse_detector_ = std::make_unique<AprilTagDetector>(coarse);
  }
}

std::vector<TagDetection> AprilTagTracker::DetectRois(
    const cv::Mat& grey, const std::vector<TagDetection>& around) const {
  const cv::Rect image(0, 0, grey.cols, grey.rows);
  std::vector<cv::Rect> rois;
  for (const auto& d : around) {
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (const auto& c : d.corners_px) {
      x0 = std::min(x0, c.x), y0 = std::min(y0, c.y), x1 = std::max(x1, c.x),
      y1 = std::max(y1, c.y);
    }
    const double pad =
        std::max<double>(options_.roi_min_pad_px, options_.roi_grow * std::max(x1 - x0, y1 - y0));
    cv::Rect r(
        cv::Point(static_cast<int>(std::floor(x0 - pad)), static_cast<int>(std::floor(y0 - pad))),
        cv::Point(static_cast<int>(std::ceil(x1 + pad)), static_cast<int>(std::ceil(y1 + pad))));
    rois.push_back(r & image);
  }
  // Merge overlapping regions so no tag is cut in two.
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < rois.size() && !merged; ++i)
      for (size_t j = i + 1; j < rois.size() && !merged; ++j)
        if ((rois[i] & rois[j]).area() > 0) {
          rois[i] |= rois[j];
          rois.erase(rois.begin() + static_cast<long>(j));
          merged = true;
        }
  }
  return detector_.Detect(grey, rois);
}

std::vector<TagDetection> AprilTagTracker::SearchLost(const cv::Mat& grey,
                                                      const std::set<int>& found) {
  if (frames_to_lost_search_ > 0) {
    --frames_to_lost_search_;
    return {};
  }
  frames_to_lost_search_ = options_.lost_search_interval - 1;
  ++stats_.lost_searches;
  std::vector<TagDetection> missing;  // from the coarse detector when there is one
  for (TagDetection& d : (coarse_detector_ ? *coarse_detector_ : detector_).Detect(grey))
    if (!found.count(d.id)) missing.push_back(std::move(d));
  if (missing.empty() || !coarse_detector_) return missing;
  // The same detector as every other frame in the regions found: the same precision.
  std::vector<TagDetection> fine = DetectRois(grey, missing);
  std::vector<TagDetection> out;
  for (TagDetection& d : fine)
    if (!found.count(d.id)) out.push_back(std::move(d));
  return out;
}

std::vector<TagObservation> AprilTagTracker::Process(const cv::Mat& grey, int64_t frame,
                                                     double time_s) {
  std::vector<TagObservation> out = Detect(grey, frame, time_s);
  AddPoses(&out);
  return out;
}

void AprilTagTracker::AddPoses(std::vector<TagObservation>* observations) const {
  if (!options_.camera) return;
  for (TagObservation& o : *observations) {
    const double size = options_.TagSize(o.detection.id);
    if (size <= 0) continue;
    o.reproj_px = EstimateTagPose(*options_.camera, o.detection.corners_px, size, &o.camera_T_tag);
    o.has_pose = true;
  }
}

std::vector<TagObservation> AprilTagTracker::Detect(const cv::Mat& grey_in, int64_t frame,
                                                    double time_s) {
  cv::Mat grey;
  ConvertToGrey(grey_in, &grey);
  FGC_CHECK(grey.type() == CV_8UC1, "AprilTagTracker needs 8-bit frames");
  std::vector<TagDetection> dets;
  const bool full = !options_.roi_redetect || last_seen_.empty() ||
                    (options_.full_frame_interval > 0 && frame % options_.full_frame_interval == 0);
  if (!full) {
    // Around the tags of the previous frame and where each lost tag was last seen.
    std::vector<TagDetection> around = previous_;
    std::set<int> previous_ids;
    for (const auto& d : previous_) previous_ids.insert(d.id);
    bool any_lost = previous_.empty();  // nothing tracked: keep looking, bounded
    for (const auto& [id, seen] : last_seen_)
      if (!previous_ids.count(id) && frame - seen <= options_.lost_search_frames) {
        around.push_back(last_detection_.at(id));
        any_lost = true;
      }
    dets = DetectRois(grey, around);
    std::set<int> found;
    for (const auto& d : dets) found.insert(d.id);
    for (const auto& [id, seen] : last_seen_)
      if (!found.count(id) && frame - seen <= options_.lost_search_frames) any_lost = true;
    if (any_lost) {
      std::vector<TagDetection> more = SearchLost(grey, found);
      dets.insert(dets.end(), more.begin(), more.end());
    } else {
      frames_to_lost_search_ = 0;  // the next loss is searched for at once
    }
  }
  if (full) {
    dets = detector_.Detect(grey);
    ++stats_.full_frame_detections;
  } else {
    ++stats_.roi_detections;
  }
  ++stats_.frames;
  // One detection per id (the most confident) and only the requested ids.
  std::sort(dets.begin(), dets.end(), [](const TagDetection& a, const TagDetection& b) {
    return a.id != b.id ? a.id < b.id : a.margin > b.margin;
  });
  std::vector<TagDetection> unique;
  for (const auto& d : dets) {
    if (!unique.empty() && unique.back().id == d.id) continue;
    if (!options_.only_ids.empty() && std::find(options_.only_ids.begin(), options_.only_ids.end(),
                                                d.id) == options_.only_ids.end())
      continue;
    unique.push_back(d);
  }
  previous_ = unique;
  for (const auto& d : unique) {
    last_seen_[d.id] = frame;
    last_detection_[d.id] = d;
  }
  std::vector<TagObservation> out;
  out.reserve(unique.size());
  for (const auto& d : unique) {
    TagObservation o;
    o.frame = frame;
    o.time_s = time_s;
    o.detection = d;
    if (options_.camera && options_.camera->has_distortion()) {
      // The projective centre in the undistorted image, distorted back: the
      // diagonals of the distorted corners do not meet at the centre's image.
      std::vector<cv::Point2d> c(d.corners_px.begin(), d.corners_px.end());
      std::vector<cv::Point2d> n = options_.camera->Undistort(c);
      const cv::Point2d m = DiagonalIntersection({n[0], n[1], n[2], n[3]});
      o.detection.centre_px = options_.camera->Project(Eigen::Vector3d(m.x, m.y, 1.0));
    }
    out.push_back(o);
  }
  stats_.observations += static_cast<int64_t>(out.size());
  return out;
}

std::string TrackSummary::BriefReport() const {
  std::ostringstream os;
  os << "track: " << stats.frames << " frames, " << stats.observations << " tag observations, "
     << frames_without_tags << " frames without tags, " << stats.full_frame_detections
     << " full-frame + " << stats.roi_detections << " ROI searches (" << stats.lost_searches
     << " for lost tags), " << fps() << " frames/s; tags:";
  for (const auto& [id, n] : frames_per_tag) os << " " << id << "(" << n << ")";
  return os.str();
}

namespace {

// Poses on a third thread: they are not needed to track the next frame (only the corners are),
// and on two cores the decoder thread has idle time to share. Frames' observations are
// appended to rows in frame order, as the tracker gave them.
class PoseStage {
 public:
  PoseStage(const AprilTagTracker* tracker, std::vector<TagObservation>* rows)
      : tracker_(tracker), rows_(rows), queue_(kCapacity), thread_([this] { Run(); }) {}
  ~PoseStage() { Stop(); }  // also on an early return or exception: joins, never throws
  PoseStage(const PoseStage&) = delete;
  PoseStage& operator=(const PoseStage&) = delete;

  void Push(std::vector<TagObservation> frame_observations) {
    queue_.Push(std::move(frame_observations));
  }
  // Waits until every frame pushed is in rows; rethrows what the pose thread threw.
  void Finish() {
    Stop();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static constexpr std::size_t kCapacity = 64;  // frames (a few kB each)
  void Stop() {
    if (!thread_.joinable()) return;
    queue_.Close();
    thread_.join();
  }
  void Run() {
    std::vector<TagObservation> obs;
    while (queue_.Pop(&obs)) {
      if (error_) continue;  // drain the queue so Push never blocks
      try {
        tracker_->AddPoses(&obs);
      } catch (...) {
        error_ = std::current_exception();
        continue;
      }
      rows_->insert(rows_->end(), obs.begin(), obs.end());
    }
  }

  const AprilTagTracker* tracker_;
  std::vector<TagObservation>* rows_;  // written by the pose thread only, until Finish
  util::BoundedQueue<std::vector<TagObservation>> queue_;
  std::exception_ptr error_;  // pose thread only, read after join
  std::thread thread_;        // last: starts after the members it uses
};

}  // namespace

util::Expected<TrackSummary> TrackVideo(VideoSource* source, const TagTrackerOptions& options,
                                        std::vector<TagObservation>* rows, bool progress) {
  util::Status s = options.Validate();
  FGC_RETURN_IF_ERROR(s);
  if (options.camera &&
      (options.camera->width != source->width() || options.camera->height != source->height()))
    return util::InvalidArgument(
        source->path() + ": frames are " + std::to_string(source->width()) + "x" +
        std::to_string(source->height()) + " but the camera was calibrated at " +
        std::to_string(options.camera->width) + "x" + std::to_string(options.camera->height));
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<FramePrefetcher> prefetch;
  if (options.prefetch_frames > 0)
    prefetch.emplace(source, static_cast<std::size_t>(options.prefetch_frames), /*to_grey=*/true);
  AprilTagTracker tracker(options);
  TrackSummary sum;
  util::Progress bar("track", static_cast<size_t>(source->range_frame_count()));
  if (!progress) bar.set_enabled(false);
  // Threads allowed (prefetch > 0) and poses to make: poses on their own thread.
  std::optional<PoseStage> poses;
  if (prefetch && options.camera) poses.emplace(&tracker, rows);
  Frame f;
  size_t done = 0;
  while (true) {
    s = prefetch ? prefetch->Next(&f) : source->Read(&f);
    if (s.code() == util::StatusCode::kNotFound) break;
    FGC_RETURN_IF_ERROR(s);
    std::vector<TagObservation> obs = tracker.Detect(f.image, f.index, f.time_s);  // grey or BGR
    if (obs.empty()) ++sum.frames_without_tags;
    for (const auto& o : obs) ++sum.frames_per_tag[o.detection.id];
    if (poses) {
      poses->Push(std::move(obs));
    } else {
      tracker.AddPoses(&obs);
      rows->insert(rows->end(), obs.begin(), obs.end());
    }
    bar.Update(++done);
  }
  if (poses) poses->Finish();
  bar.Finish();
  sum.stats = tracker.stats();
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

util::Status WriteTracksCsv(const std::string& path, const std::vector<TagObservation>& rows,
                            bool with_pose) {
  using util::FormatDouble;
  util::AtomicFileWriter w(path);
  std::ostream& os = w.stream();
  os << "frame,time_s,tag_id,cx_px,cy_px,c0x_px,c0y_px,c1x_px,c1y_px,c2x_px,c2y_px,c3x_px,c3y_px,"
        "margin";
  if (with_pose) os << ",tx_mm,ty_mm,tz_mm,rx_rad,ry_rad,rz_rad,reproj_px";
  os << '\n';
  for (const auto& o : rows) {
    const auto& d = o.detection;
    os << o.frame << ',' << FormatDouble(o.time_s) << ',' << d.id << ','
       << FormatDouble(d.centre_px.x, 10) << ',' << FormatDouble(d.centre_px.y, 10);
    for (const auto& c : d.corners_px)
      os << ',' << FormatDouble(c.x, 10) << ',' << FormatDouble(c.y, 10);
    os << ',' << FormatDouble(d.margin, 6);
    if (with_pose) {
      if (o.has_pose) {
        cv::Vec3d r, t;
        PoseToRvecTvec(o.camera_T_tag, &r, &t);
        os << ',' << FormatDouble(t[0] * 1e3) << ',' << FormatDouble(t[1] * 1e3) << ','
           << FormatDouble(t[2] * 1e3) << ',' << FormatDouble(r[0]) << ',' << FormatDouble(r[1])
           << ',' << FormatDouble(r[2]) << ',' << FormatDouble(o.reproj_px, 6);
      } else {
        os << ",nan,nan,nan,nan,nan,nan,nan";
      }
    }
    os << '\n';
  }
  FGC_RETURN_IF_ERROR(w.Commit());
  return util::Status::Ok();
}

namespace {
// Rows parsed as they are read: memory is the observations, never the file's text.
util::Expected<std::vector<TagObservation>> TracksFromReader(util::CsvReader& T) {
  std::vector<TagObservation> rows;
  const char* names[] = {"frame",  "time_s", "tag_id", "cx_px",  "cy_px",  "c0x_px", "c0y_px",
                         "c1x_px", "c1y_px", "c2x_px", "c2y_px", "c3x_px", "c3y_px", "margin"};
  FGC_ASSIGN_OR_RETURN(const std::vector<int> col,
                       T.RequireColumns({std::begin(names), std::end(names)}));
  const char* pose_names[] = {"tx_mm", "ty_mm", "tz_mm", "rx_rad", "ry_rad", "rz_rad", "reproj_px"};
  std::vector<int> pcol;
  for (const char* n : pose_names) pcol.push_back(T.Find(n));
  const bool with_pose = std::all_of(pcol.begin(), pcol.end(), [](int c) { return c >= 0; });
  util::CsvRow row;
  while (T.Next(&row)) {
    double v[14];  // the columns of `names`, in order
    for (int k = 0; k < 14; ++k) {
      FGC_ASSIGN_OR_RETURN(v[k], row.Number(col[static_cast<size_t>(k)]));
      const double max = k == 0 ? 1e15 : 2147483647.0;  // frame and tag_id: integers that fit
      if ((k == 0 || k == 2) && (v[k] != std::floor(v[k]) || std::abs(v[k]) > max))
        return util::InvalidArgument(
            row.where() + ": column '" + names[k] + "': expected an integer, got '" +
            row.cell(static_cast<size_t>(col[static_cast<size_t>(k)])) + "'");
    }
    TagObservation o;
    o.frame = static_cast<int64_t>(v[0]);
    o.time_s = v[1];
    o.detection.id = static_cast<int>(v[2]);
    o.detection.centre_px = {v[3], v[4]};
    for (int k = 0; k < 4; ++k)
      o.detection.corners_px[static_cast<size_t>(k)] = {v[5 + 2 * k], v[6 + 2 * k]};
    o.detection.margin = v[13];
    if (with_pose) {
      double p[7];
      for (int k = 0; k < 7; ++k) {
        FGC_ASSIGN_OR_RETURN(p[k], row.Number(pcol[static_cast<size_t>(k)], /*allow_nan=*/true));
      }
      if (std::isfinite(p[0])) {
        o.has_pose = true;
        o.camera_T_tag =
            PoseFromRvecTvec({p[3], p[4], p[5]}, {p[0] * 1e-3, p[1] * 1e-3, p[2] * 1e-3});
        o.reproj_px = p[6];
      }
    }
    util::ReserveForRows(rows, T);
    rows.push_back(o);
  }
  FGC_RETURN_IF_ERROR(T.status());
  return rows;
}

util::CsvReadOptions TracksCsvOptions() {
  util::CsvReadOptions ro;
  ro.what = "an `fgc track` CSV";
  return ro;
}
}  // namespace

util::Expected<std::vector<TagObservation>> ReadTracksCsv(const std::string& path) {
  util::CsvReadOptions ro = TracksCsvOptions();
  ro.progress_label = "read " + std::filesystem::path(path).filename().string();
  auto reader = util::CsvReader::Open(path, ro);
  FGC_RETURN_IF_ERROR(reader);
  return TracksFromReader(*reader);
}

util::Expected<std::vector<TagObservation>> ParseTracksCsv(const std::string& text,
                                                           const std::string& source) {
  auto reader = util::CsvReader::FromString(text, source, TracksCsvOptions());
  FGC_RETURN_IF_ERROR(reader);
  return TracksFromReader(*reader);
}

}  // namespace fgc::vision
