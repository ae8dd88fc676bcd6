#include "fgc/calib/video_measurement.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include "fgc/calib/bench_prediction.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"
#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/tag_groups.h"

namespace fgc::calib {
namespace {

struct SegmentStats {
  int n = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d body_mean_m = Eigen::Vector3d::Zero();  // body tag translation (camera)
  Eigen::Matrix3d R_mean = Eigen::Matrix3d::Identity();   // foot tag orientation (group frame)
  double rot_frame_var = 0.0;  // per-frame rotation variance per axis (rad^2)
  int rejected = 0;            // outlier frames left out
  Eigen::Matrix3d C_frame = Eigen::Matrix3d::Zero();   // frame-to-frame covariance (m^2)
  Eigen::Matrix3d CR_frame = Eigen::Matrix3d::Zero();  // same of the rotation vectors (rad^2)
};

// A measured bench case whose covariances wait for the pooled frame scatter.
struct PendingCase {
  BenchCase* c = nullptr;
  std::string tracks;
  Eigen::Matrix3d body_R_group = Eigen::Matrix3d::Identity();
  SegmentStats u, l;
};

// Frame-to-frame covariance of a segment shrunk towards the pool of its video:
// a 3x3 scatter from a handful of frames has its smallest eigenvalue far too
// small (6 frames: 5 degrees of freedom), which would give that case a huge
// weight in that direction and intervals far too narrow. The pool (all
// segments of the video, same camera and tags) acts as prior_dof extra frames.
Eigen::Matrix3d Shrunk(const Eigen::Matrix3d& C, int n, const Eigen::Matrix3d& pool,
                       double prior_dof) {
  const double own = std::max(0, n - 1);
  if (own + prior_dof <= 0) return C;
  return (own * C + prior_dof * pool) / (own + prior_dof);
}

using FrameTags = std::map<int64_t, std::map<int, const vision::TagObservation*>>;

// Mean of rigid poses (chordal quaternion mean + mean translation); the
// poses differ by noise only, so the simple mean is accurate.
Eigen::Isometry3d MeanPose(const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Vector4d qsum = Eigen::Vector4d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  const Eigen::Quaterniond q0(poses[0].rotation());
  for (const Eigen::Isometry3d& p : poses) {
    Eigen::Quaterniond q(p.rotation());
    if (q.dot(q0) < 0) q.coeffs() = -q.coeffs();
    qsum += q.coeffs();
    t += p.translation();
  }
  Eigen::Quaterniond q;
  q.coeffs() = qsum.normalized();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = q.toRotationMatrix();
  out.translation() = t / static_cast<double>(poses.size());
  return out;
}

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Frames whose foot pose departs from the segment's median by more than k
// robust sigmas (1.4826 MAD per component, floored at 1 um / 0.006 deg) in any
// component: a small tilted tag's pose can flip to the mirror solution of
// IPPE in single frames, which would dominate a 6-frame covariance. Fewer than
// three inliers: all frames are kept (the scatter then says how bad it is).
std::vector<bool> InlierFrames(const std::vector<Eigen::Isometry3d>& T, double k) {
  const std::size_t n = T.size();
  std::vector<bool> keep(n, true);
  if (n < 4 || !(k > 0)) return keep;
  const Eigen::Matrix3d Rm = MeanPose(T).linear();
  std::vector<Eigen::Matrix<double, 6, 1>> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i].head<3>() = T[i].translation();
    x[i].tail<3>() = RotationVector<double>(Eigen::Matrix3d(T[i].linear() * Rm.transpose()));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  for (int c = 0; c < 6; ++c) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = x[i][c];
    const double med = median(v);
    for (double& e : v) e = std::abs(e - med);
    const double sigma = std::max(1.4826 * median(v), c < 3 ? 1e-6 : 1e-4);
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(x[i][c] - med) > k * sigma) keep[i] = false;
  }
  if (std::count(keep.begin(), keep.end(), true) < 3) keep.assign(n, true);
  return keep;
}

// [t; roll, pitch, yaw] (ZYX, as model::SagResult::rpy_rad) of surface_T_body.
Vector6d PoseVector(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  Vector6d v;
  v.head<3>() = T.translation();
  v.tail<3>() = util::RpyFromRotation(R);
  return v;
}

std::string RangeText(const FrameRange& r) {
  return std::to_string(r.first) + "-" + std::to_string(r.last);
}

util::Status MeasureSagCases(const VideoMeasurementOptions& opt, Experiment* ex) {
  std::optional<vision::CameraModel> camera;
  for (SagCase& c : ex->sag_cases) {
    if (!c.video || (c.has_measurement && !opt.overwrite)) continue;
    const SagVideo& v = *c.video;
    const std::string where = v.tracks_path + ": sag case '" + c.name + "'";
    if (ex->camera_path.empty())
      return util::InvalidArgument(ex->source_path +
                                   ": camera: missing (needed to measure sag case '" + c.name +
                                   "' from video tracks)");
    if (!camera) {
      util::Expected<vision::CameraModel> cam = vision::LoadCamera(ex->camera_path);
      FGC_RETURN_IF_ERROR(cam);
      camera = cam.value();
    }
    util::Expected<std::vector<vision::TagObservation>> rows = vision::ReadTracksCsv(v.tracks_path);
    FGC_RETURN_IF_ERROR(rows);
    for (const vision::TagObservation& o : *rows)
      if (!o.has_pose)
        return util::InvalidArgument(v.tracks_path +
                                     ": tracks have no pose columns (track with a camera)");
    vision::TagGroup surface{"surface", v.surface_tag_ids, {}}, body{"body", v.body_tag_ids, {}};
    for (vision::TagGroup* g : {&surface, &body})
      if (util::Status s = vision::EstimateGroupLayout(*rows, vision::TagGroupOptions{}, g);
          !s.ok())
        return util::InvalidArgument(where + ": " + g->name + " tag group: " + s.message());
    vision::TagTrackerOptions to;
    to.camera = camera;
    to.tag_size_m = v.tag_size_m;
    util::Expected<vision::GroupTrackResult> g =
        vision::ComputeGroupPoses(*rows, *camera, to, {surface, body});
    FGC_RETURN_IF_ERROR(g);
    std::map<int64_t, Eigen::Isometry3d> cam_T_surface, cam_T_body;
    for (const vision::GroupPose& gp : g->group_poses)
      (gp.group == "surface" ? cam_T_surface : cam_T_body)[gp.frame] = gp.camera_T_group;
    struct Seg {
      int n = 0;
      Vector6d mean = Vector6d::Zero(), var_of_mean = Vector6d::Zero();
    };
    std::optional<Vector6d> first;  // angle unwrapping reference
    auto segment = [&](const FrameRange& r) {
      std::vector<Vector6d> x;
      for (int f = r.first; f <= r.last; ++f) {
        auto s = cam_T_surface.find(f), b = cam_T_body.find(f);
        if (s == cam_T_surface.end() || b == cam_T_body.end()) continue;
        Vector6d p = PoseVector(s->second.inverse() * b->second);
        if (!first) first = p;
        for (int k = 3; k < 6; ++k)
          p[k] = (*first)[k] + std::remainder(p[k] - (*first)[k], 2 * util::kPi);
        x.push_back(p);
      }
      Seg st;
      st.n = static_cast<int>(x.size());
      if (st.n == 0) return st;
      for (const Vector6d& p : x) st.mean += p;
      st.mean /= st.n;
      Vector6d var = Vector6d::Zero();
      for (const Vector6d& p : x) var += (p - st.mean).cwiseAbs2();
      var /= std::max(1, st.n - 1);
      st.var_of_mean = var * (1.0 / st.n + opt.static_bias_factor);
      return st;
    };
    const Seg u = segment(v.unloaded), l = segment(v.loaded);
    if (u.n < opt.min_frames || l.n < opt.min_frames)
      return util::InvalidArgument(
          where + ": frames " + RangeText(v.unloaded) + " / " + RangeText(v.loaded) +
          ": the surface and the body tag group were both seen in " + std::to_string(u.n) + " / " +
          std::to_string(l.n) + " frames, need at least " + std::to_string(opt.min_frames) +
          " per segment");
    c.measured_pose_change = l.mean - u.mean;
    const Vector6d var = u.var_of_mean + l.var_of_mean;
    const double ft = opt.sigma_floor_mm * 1e-3, fr = opt.sigma_floor_deg * util::kRadPerDeg;
    c.sigma_translation_m = (var.head<3>().array() + ft * ft).sqrt().matrix();
    c.sigma_rotation_rad = (var.tail<3>().array() + fr * fr).sqrt().matrix();
    c.has_measurement = true;
  }
  return util::Status::Ok();
}

}  // namespace

bool NeedsVideoMeasurement(const Experiment& ex) {
  for (const BenchCase& c : ex.cases)
    if (c.video && !c.has_measurement) return true;
  for (const SagCase& c : ex.sag_cases)
    if (c.video && !c.has_measurement) return true;
  return false;
}

namespace {

// One tracks file, read once for every case that refers to it.
struct TrackData {
  std::vector<vision::TagObservation> rows;
  FrameTags frames;                                  // points into rows
  std::map<int64_t, Eigen::Isometry3d> group_poses;  // camera_T_group per frame (body group)
};

// Reads the tracks of case `c` into *td (td must not move afterwards: frames points into rows)
// and, with a body tag group, its per-frame group poses.
util::Status LoadTrackData(const Experiment& ex, const BenchCase& c, bool use_group,
                           const std::optional<vision::CameraModel>& camera, TrackData* td) {
  const TagSetup& tags = *ex.tags;
  util::Expected<std::vector<vision::TagObservation>> rows =
      vision::ReadTracksCsv(c.video->tracks_path);
  if (!rows.ok())  // name the experiment and case that refer to the tracks
    return util::Status(rows.status().code(), ex.source_path + ": case '" + c.name +
                                                  "': video.tracks: " + rows.status().message());
  td->rows = std::move(rows).value();
  for (const vision::TagObservation& o : td->rows) {
    if (!o.has_pose)
      return util::InvalidArgument(c.video->tracks_path +
                                   ": tracks have no pose columns (track with a camera)");
    td->frames[o.frame][o.detection.id] = &o;
  }
  if (!use_group) return util::Status::Ok();
  vision::TagGroup group{"body", tags.body_tag_ids, {}};
  if (util::Status s = vision::EstimateGroupLayout(td->rows, vision::TagGroupOptions{}, &group);
      !s.ok())
    return util::InvalidArgument(c.video->tracks_path + ": body tag group: " + s.message());
  vision::TagTrackerOptions to;
  to.camera = camera;
  to.tag_size_m = tags.body_tag_size_m;
  to.tag_size_by_id_m[tags.foot_tag_id] = tags.tag_size_m;
  FGC_ASSIGN_OR_RETURN(const vision::GroupTrackResult g,
                       vision::ComputeGroupPoses(td->rows, *camera, to, {group}));
  for (const vision::GroupPose& gp : g.group_poses) td->group_poses[gp.frame] = gp.camera_T_group;
  return util::Status::Ok();
}

// Frames of a segment where both the body (tag `body_id`, or the group) and the foot tag are seen.
void CollectSegment(const TrackData& td, const TagSetup& tags, bool use_group, const FrameRange& r,
                    int body_id, std::vector<Eigen::Isometry3d>* body,
                    std::vector<Eigen::Isometry3d>* foot) {
  for (int f = r.first; f <= r.last; ++f) {
    auto fr = td.frames.find(f);
    if (fr == td.frames.end()) continue;
    auto t = fr->second.find(tags.foot_tag_id);
    if (t == fr->second.end()) continue;
    if (use_group) {
      auto g = td.group_poses.find(f);
      if (g == td.group_poses.end()) continue;
      body->push_back(g->second);
    } else {
      auto b = fr->second.find(body_id);
      if (b == fr->second.end()) continue;
      body->push_back(b->second->camera_T_tag);
    }
    foot->push_back(t->second->camera_T_tag);
  }
}

// Foot-in-body statistics of one segment: outlier frames out, mean position and proper rotation
// mean, frame-to-frame scatter of both (rotations as rotation vectors about the mean).
SegmentStats SegmentStatsOf(const VideoMeasurementOptions& opt, const Eigen::Isometry3d& case_body,
                            const std::vector<Eigen::Isometry3d>& body,
                            const std::vector<Eigen::Isometry3d>& foot) {
  SegmentStats st;
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Isometry3d> all_frames, group_T_foot;
  for (std::size_t i = 0; i < foot.size(); ++i) {
    const Eigen::Isometry3d& ref =
        opt.body_pose == VideoMeasurementOptions::BodyPose::kPerCase ? case_body : body[i];
    all_frames.push_back(ref.inverse() * foot[i]);
    st.body_mean_m += body[i].translation();
  }
  st.body_mean_m /= static_cast<double>(foot.size());
  const std::vector<bool> keep = InlierFrames(all_frames, opt.outlier_sigmas);
  for (std::size_t i = 0; i < all_frames.size(); ++i)
    if (keep[i]) {
      group_T_foot.push_back(all_frames[i]);
      pts.push_back(all_frames[i].translation());
    }
  st.rejected = static_cast<int>(all_frames.size() - group_T_foot.size());
  st.R_mean = MeanPose(group_T_foot).linear();
  Eigen::Matrix3d CR = Eigen::Matrix3d::Zero();
  for (const Eigen::Isometry3d& T : group_T_foot) {
    const Eigen::Vector3d v =
        RotationVector<double>(Eigen::Matrix3d(T.linear() * st.R_mean.transpose()));
    CR += v * v.transpose();
  }
  CR /= std::max<std::size_t>(1, group_T_foot.size() - 1);
  st.rot_frame_var = CR.trace() / 3.0;
  st.CR_frame = CR;
  st.n = static_cast<int>(pts.size());
  for (const auto& p : pts) st.mean += p;
  st.mean /= st.n;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) C += (p - st.mean) * (p - st.mean).transpose();
  C /= std::max(1, st.n - 1);
  st.C_frame = C;
  return st;
}

// Displacement (and rotation) of bench case `c` from its two segments, with one body tag for
// both (the first listed seen in enough frames of each) so the difference is taken in one frame;
// covariances wait in *pending. False when no body tag (or the group) qualifies.
bool MeasureBenchCase(const VideoMeasurementOptions& opt, const TagSetup& tags, bool use_group,
                      const TrackData& td, BenchCase& c, std::vector<PendingCase>* pending,
                      VideoMeasurementDiagnostics* diag) {
  const std::vector<int> candidates =
      use_group ? std::vector<int>{tags.body_tag_ids[0]} : tags.body_tag_ids;
  for (int body_id : candidates) {
    std::vector<Eigen::Isometry3d> bu, bl;
    std::vector<Eigen::Isometry3d> fu, fl;
    CollectSegment(td, tags, use_group, c.video->unloaded, body_id, &bu, &fu);
    CollectSegment(td, tags, use_group, c.video->loaded, body_id, &bl, &fl);
    if (static_cast<int>(fu.size()) < opt.min_frames ||
        static_cast<int>(fl.size()) < opt.min_frames)
      continue;
    std::vector<Eigen::Isometry3d> all = bu;
    all.insert(all.end(), bl.begin(), bl.end());
    const Eigen::Isometry3d case_body = MeanPose(all);
    const SegmentStats u = SegmentStatsOf(opt, case_body, bu, fu),
                       l = SegmentStatsOf(opt, case_body, bl, fl);
    const Eigen::Matrix3d& R = tags.body_R_group;
    c.measured_displacement_m = R * (l.mean - u.mean);
    c.has_measurement = true;  // covariances later, from the pooled frame scatter
    pending->push_back({&c, c.video->tracks_path, R, u, l});
    if (opt.measure_rotation && tags.foot_rotation) {
      // dR in the group's axes, then in body axes: rv(B dR B^T) = B rv(dR).
      c.has_rotation = true;
      c.measured_rotation_rad =
          R * RotationVector<double>(Eigen::Matrix3d(l.R_mean * u.R_mean.transpose()));
    }
    if (diag) {
      diag->case_names.push_back(c.name);
      diag->body_motion_m.push_back(
          (case_body.linear().transpose() * (l.body_mean_m - u.body_mean_m)).norm());
      diag->frames_unloaded.push_back(u.n);
      diag->frames_loaded.push_back(l.n);
      if (c.has_rotation)
        diag->rotation_noise_rad.push_back(std::sqrt(0.5 * (u.rot_frame_var + l.rot_frame_var)));
    }
    return true;
  }
  return false;
}

// Covariances of the measured cases: per segment C (1/n + b) with C the frame scatter shrunk
// towards its video's pool (covariance_prior_dof 0: C itself), static part C b, plus the floors.
void PooledCovariances(const VideoMeasurementOptions& opt,
                       const std::vector<PendingCase>& pending) {
  std::map<std::string, std::pair<Eigen::Matrix3d, Eigen::Matrix3d>> pool;  // C, CR
  std::map<std::string, double> pool_dof;
  for (const PendingCase& p : pending)
    for (const SegmentStats* st : {&p.u, &p.l}) {
      auto& [C, CR] = pool.try_emplace(p.tracks, Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero())
                          .first->second;
      const double dof = std::max(0, st->n - 1);
      C += dof * st->C_frame;
      CR += dof * st->CR_frame;
      pool_dof[p.tracks] += dof;
    }
  const double b = opt.static_bias_factor;
  const double floor_m = opt.sigma_floor_mm * 1e-3;
  const double floor_rad = opt.sigma_floor_deg * util::kRadPerDeg;
  for (const PendingCase& p : pending) {
    const double dof = pool_dof[p.tracks];  // 0 only when every segment has one frame
    const Eigen::Matrix3d C_pool =
        dof > 0 ? Eigen::Matrix3d(pool[p.tracks].first / dof) : Eigen::Matrix3d::Zero();
    const Eigen::Matrix3d CR_pool =
        dof > 0 ? Eigen::Matrix3d(pool[p.tracks].second / dof) : Eigen::Matrix3d::Zero();
    const double nu = dof > 0 ? std::max(0.0, opt.covariance_prior_dof) : 0.0;
    const Eigen::Matrix3d Cu = Shrunk(p.u.C_frame, p.u.n, C_pool, nu);
    const Eigen::Matrix3d Cl = Shrunk(p.l.C_frame, p.l.n, C_pool, nu);
    const Eigen::Matrix3d& R = p.body_R_group;
    BenchCase& c = *p.c;
    c.measurement_cov_m2 = R * (Cu * (1.0 / p.u.n + b) + Cl * (1.0 / p.l.n + b)) * R.transpose() +
                           Eigen::Matrix3d::Identity() * floor_m * floor_m;
    c.measurement_static_cov_m2 = R * ((Cu + Cl) * b) * R.transpose();
    if (c.has_rotation) {
      const Eigen::Matrix3d CRu = Shrunk(p.u.CR_frame, p.u.n, CR_pool, nu);
      const Eigen::Matrix3d CRl = Shrunk(p.l.CR_frame, p.l.n, CR_pool, nu);
      c.rotation_cov_rad2 =
          R * (CRu * (1.0 / p.u.n + b) + CRl * (1.0 / p.l.n + b)) * R.transpose() +
          Eigen::Matrix3d::Identity() * floor_rad * floor_rad;
      c.rotation_static_cov_rad2 = R * ((CRu + CRl) * b) * R.transpose();
    }
  }
}

}  // namespace

util::Status VideoMeasurementOptions::Validate() const {
  return util::OptionsCheck()
      .AtLeast("min_frames", min_frames, 1)
      .NonNegative("sigma_floor_mm", sigma_floor_mm, "mm")
      .NonNegative("static_bias_factor", static_bias_factor)
      .NonNegative("covariance_prior_dof", covariance_prior_dof)
      .NonNegative("sigma_floor_deg", sigma_floor_deg, "deg")
      .NonNegative("outlier_sigmas", outlier_sigmas, "(0 = keep all)");
}

util::Status MeasureFromTracks(const VideoMeasurementOptions& opt, Experiment* ex,
                               VideoMeasurementDiagnostics* diag) {
  FGC_RETURN_IF_ERROR(opt.Validate());
  FGC_RETURN_IF_ERROR(MeasureSagCases(opt, ex));
  bool bench_video = false;
  for (const BenchCase& c : ex->cases) bench_video = bench_video || c.video.has_value();
  if (!bench_video && !ex->sag_cases.empty()) return util::Status::Ok();
  if (!ex->tags)
    return util::InvalidArgument(ex->source_path +
                                 ": tags: missing (needed to measure cases from video tracks)");
  const TagSetup& tags = *ex->tags;
  // Rigid body group (vision::ComputeGroupPoses: one solvePnP over all body
  // tags' corners per frame) when there are several body tags, their size and
  // the camera; otherwise one body tag at a time.
  const bool use_group =
      tags.body_tag_ids.size() > 1 && tags.body_tag_size_m > 0 && !ex->camera_path.empty();
  std::optional<vision::CameraModel> camera;
  if (use_group) {
    FGC_ASSIGN_OR_RETURN(camera, vision::LoadCamera(ex->camera_path));
  }
  std::map<std::string, TrackData> cache;  // map nodes never move: frames stay valid
  std::vector<PendingCase> pending;
  for (BenchCase& c : ex->cases) {
    if (!c.video || (c.has_measurement && !opt.overwrite)) continue;
    auto it = cache.find(c.video->tracks_path);
    if (it == cache.end()) {
      it = cache.emplace(c.video->tracks_path, TrackData{}).first;
      FGC_RETURN_IF_ERROR(LoadTrackData(*ex, c, use_group, camera, &it->second));
    }
    if (!MeasureBenchCase(opt, tags, use_group, it->second, c, &pending, diag))
      return util::InvalidArgument(
          c.video->tracks_path + ": case '" + c.name + "': frames " +
          std::to_string(c.video->unloaded.first) + "-" + std::to_string(c.video->unloaded.last) +
          " / " + std::to_string(c.video->loaded.first) + "-" +
          std::to_string(c.video->loaded.last) + ": the foot tag " +
          std::to_string(tags.foot_tag_id) +
          (use_group ? " and the body tag group were" : " and one body tag were") +
          " not both seen in at least " + std::to_string(opt.min_frames) +
          " frames of each segment");
  }
  PooledCovariances(opt, pending);
  return util::Status::Ok();
}

}  // namespace fgc::calib
