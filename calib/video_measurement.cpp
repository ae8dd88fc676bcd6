#include "calib/video_measurement.h"

#include <map>
#include <memory>

#include "vision/apriltag_tracker.h"

namespace fgc::calib {
namespace {

struct SegmentStats {
  int n = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_of_mean = Eigen::Matrix3d::Zero();
};

}  // namespace

bool NeedsVideoMeasurement(const Experiment& ex) {
  for (const BenchCase& c : ex.cases)
    if (c.video && !c.has_measurement) return true;
  return false;
}

util::Status MeasureFromTracks(const VideoMeasurementOptions& opt, Experiment* ex) {
  if (!ex->tags)
    return util::InvalidArgument(ex->source_path + ": tags: missing (needed to measure cases from video tracks)");
  const TagSetup& tags = *ex->tags;
  std::map<std::string, std::vector<vision::TagObservation>> cache;
  for (BenchCase& c : ex->cases) {
    if (!c.video || (c.has_measurement && !opt.overwrite)) continue;
    const std::string where = c.video->tracks_path + ": case '" + c.name + "'";
    auto it = cache.find(c.video->tracks_path);
    if (it == cache.end()) {
      util::Expected<std::vector<vision::TagObservation>> rows = vision::ReadTracksCsv(c.video->tracks_path);
      if (!rows.ok()) return rows.status();
      it = cache.emplace(c.video->tracks_path, std::move(rows).value()).first;
    }
    // Per frame: the foot tag and the body tags (with poses).
    std::map<int64_t, std::map<int, const vision::TagObservation*>> frames;
    for (const vision::TagObservation& o : it->second) {
      if (!o.has_pose) return util::InvalidArgument(where + ": tracks have no pose columns (track with --camera)");
      frames[o.frame][o.detection.id] = &o;
    }
    // One body tag for both segments (the first listed that is seen in
    // enough frames of each), so the difference is taken in one frame.
    auto segment = [&](const FrameRange& r, int body_id, SegmentStats* st) {
      std::vector<Eigen::Vector3d> pts;
      for (int f = r.first; f <= r.last; ++f) {
        auto fr = frames.find(f);
        if (fr == frames.end()) continue;
        auto b = fr->second.find(body_id), t = fr->second.find(tags.foot_tag_id);
        if (b == fr->second.end() || t == fr->second.end()) continue;
        pts.push_back(b->second->camera_T_tag.inverse() * t->second->camera_T_tag.translation());
      }
      st->n = static_cast<int>(pts.size());
      if (st->n < opt.min_frames) return false;
      st->mean.setZero();
      for (const auto& p : pts) st->mean += p;
      st->mean /= st->n;
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (const auto& p : pts) C += (p - st->mean) * (p - st->mean).transpose();
      C /= std::max(1, st->n - 1);
      st->cov_of_mean = C / st->n;
      return true;
    };
    bool done = false;
    for (int body_id : tags.body_tag_ids) {
      SegmentStats u, l;
      if (!segment(c.video->unloaded, body_id, &u) || !segment(c.video->loaded, body_id, &l)) continue;
      const Eigen::Matrix3d& R = tags.body_R_group;
      c.measured_displacement_m = R * (l.mean - u.mean);
      const double floor_m = opt.sigma_floor_mm * 1e-3;
      c.measurement_cov_m2 = R * (l.cov_of_mean + u.cov_of_mean) * R.transpose() +
                             Eigen::Matrix3d::Identity() * floor_m * floor_m;
      c.has_measurement = true;
      done = true;
      break;
    }
    if (!done)
      return util::InvalidArgument(
          where + ": frames " + std::to_string(c.video->unloaded.first) + "-" +
          std::to_string(c.video->unloaded.last) + " / " + std::to_string(c.video->loaded.first) + "-" +
          std::to_string(c.video->loaded.last) + ": the foot tag " + std::to_string(tags.foot_tag_id) +
          " and one body tag were not both seen in at least " + std::to_string(opt.min_frames) +
          " frames of each segment");
  }
  return util::Status::Ok();
}

}  // namespace fgc::calib
