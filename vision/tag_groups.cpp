#include "fgc/vision/tag_groups.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::vision {

util::Expected<TagGroup> ParseTagGroup(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= spec.size())
    return util::InvalidArgument("group '" + spec + "': expected NAME=ID,ID,... (e.g. body=0,1,2)");
  TagGroup g;
  g.name = util::Trim(spec.substr(0, eq));
  FGC_ASSIGN_OR_RETURN(const std::vector<double> ids,
                       util::ParseDoubleList(spec.substr(eq + 1), "group " + g.name));
  for (double v : ids) {
    if (v < 0 || v != std::floor(v))
      return util::InvalidArgument("group " + g.name + ": tag ids must be integers >= 0");
    if (std::find(g.tag_ids.begin(), g.tag_ids.end(), static_cast<int>(v)) != g.tag_ids.end())
      return util::InvalidArgument("group " + g.name + ": tag " +
                                   std::to_string(static_cast<int>(v)) + " listed twice");
    g.tag_ids.push_back(static_cast<int>(v));
  }
  if (g.tag_ids.empty()) return util::InvalidArgument("group " + g.name + ": no tag ids");
  return g;
}

namespace {

// Rows grouped per frame (rows sorted by frame).
template <typename F>
void ForEachFrame(const std::vector<TagObservation>& rows, F f) {
  size_t i = 0;
  while (i < rows.size()) {
    size_t j = i;
    while (j < rows.size() && rows[j].frame == rows[i].frame) ++j;
    f(std::vector<TagObservation>(rows.begin() + static_cast<long>(i),
                                  rows.begin() + static_cast<long>(j)));
    i = j;
  }
}

const TagObservation* FindTag(const std::vector<TagObservation>& frame_rows, int id) {
  for (const auto& o : frame_rows)
    if (o.detection.id == id) return &o;
  return nullptr;
}

}  // namespace

util::Status EstimateGroupLayout(const std::vector<TagObservation>& rows,
                                 const TagGroupOptions& options, TagGroup* group) {
  const int ref = group->tag_ids.front();
  std::map<int, Eigen::Vector3d> t_sum;
  std::map<int, Eigen::Vector4d> q_sum;
  int used = 0;
  ForEachFrame(rows, [&](const std::vector<TagObservation>& fr) {
    if (options.layout_frames > 0 && used >= options.layout_frames) return;
    std::vector<const TagObservation*> members;
    for (int id : group->tag_ids) {
      const TagObservation* o = FindTag(fr, id);
      if (!o || !o->has_pose) return;
      members.push_back(o);
    }
    const Eigen::Isometry3d ref_T_camera = members.front()->camera_T_tag.inverse();
    for (size_t k = 0; k < members.size(); ++k) {
      const Eigen::Isometry3d g_T_t = ref_T_camera * members[k]->camera_T_tag;
      const int id = group->tag_ids[k];
      Eigen::Quaterniond q(g_T_t.rotation());
      Eigen::Vector4d qv(q.w(), q.x(), q.y(), q.z());
      if (!q_sum.count(id)) {  // Eigen vectors are not zero-initialised
        q_sum[id].setZero();
        t_sum[id].setZero();
      }
      if (q_sum[id].dot(qv) < 0) qv = -qv;  // same hemisphere
      q_sum[id] += qv;
      t_sum[id] += g_T_t.translation();
    }
    ++used;
  });
  if (used == 0)
    return util::NotFound("group " + group->name +
                          ": no frame shows all its tags with a pose, cannot estimate its layout");
  group->group_T_tag.clear();
  for (int id : group->tag_ids) {
    Eigen::Vector4d qv = q_sum[id].normalized();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(qv[0], qv[1], qv[2], qv[3]).toRotationMatrix();
    T.translation() = t_sum[id] / used;
    group->group_T_tag[id] = T;
  }
  group->group_T_tag[ref] = Eigen::Isometry3d::Identity();
  return util::Status::Ok();
}

util::Status TagGroupOptions::Validate() const {
  return util::OptionsCheck()
      .AtLeast("layout_frames", layout_frames, 0)
      .AtLeast("min_tags", min_tags, 1);
}

util::Expected<GroupPose> EstimateGroupPose(const CameraModel& camera,
                                            const TagTrackerOptions& tracker_options,
                                            const TagGroup& group,
                                            const std::vector<TagObservation>& frame_rows,
                                            const TagGroupOptions& options) {
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  GroupPose gp;
  gp.group = group.name;
  const TagObservation* first = nullptr;
  int first_id = -1;
  for (int id : group.tag_ids) {
    const TagObservation* o = FindTag(frame_rows, id);
    auto lay = group.group_T_tag.find(id);
    if (!o || lay == group.group_T_tag.end()) continue;
    const double size = tracker_options.TagSize(id);
    if (!(size > 0))
      return util::InvalidArgument("group " + group.name + ": tag " + std::to_string(id) +
                                   " has no size");
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector3d p = lay->second * TagCorner(k, size);
      obj.emplace_back(p.x(), p.y(), p.z());
      img.push_back(o->detection.corners_px[static_cast<size_t>(k)]);
    }
    if (!first) {
      first = o;
      first_id = id;
    }
    gp.frame = o->frame;
    gp.time_s = o->time_s;
    ++gp.n_tags;
  }
  if (gp.n_tags < std::max(1, options.min_tags))
    return util::NotFound("group " + group.name + ": " + std::to_string(gp.n_tags) +
                          " tags visible");
  // Initial guess from one member's own pose (IPPE on its square), then
  // Levenberg-Marquardt on all corners.
  Eigen::Isometry3d cam_T_tag0;
  if (first->has_pose)
    cam_T_tag0 = first->camera_T_tag;
  else
    EstimateTagPose(camera, first->detection.corners_px, tracker_options.TagSize(first_id),
                    &cam_T_tag0);
  Eigen::Isometry3d init = cam_T_tag0 * group.group_T_tag.at(first_id).inverse();
  cv::Vec3d rv, tv;
  PoseToRvecTvec(init, &rv, &tv);
  cv::Mat rvec(rv), tvec(tv);
  const CameraModel::PnpInput in = camera.ForPnp(img);  // fisheye: ideal pinhole pixels
  cv::solvePnPRefineLM(obj, in.points_px, in.K, in.D, rvec, tvec);
  const std::vector<cv::Point2d> proj = camera.ProjectPoints(obj, rvec, tvec);
  double ss = 0;
  for (size_t k = 0; k < img.size(); ++k) ss += (proj[k] - img[k]).dot(proj[k] - img[k]);
  gp.reproj_px = std::sqrt(ss / static_cast<double>(img.size()));
  gp.camera_T_group =
      PoseFromRvecTvec(cv::Vec3d(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)),
                       cv::Vec3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
  return gp;
}

util::Expected<GroupTrackResult> ComputeGroupPoses(const std::vector<TagObservation>& rows,
                                                   const CameraModel& camera,
                                                   const TagTrackerOptions& tracker_options,
                                                   const std::vector<TagGroup>& groups,
                                                   const TagGroupOptions& options) {
  FGC_RETURN_IF_ERROR(options.Validate());
  for (const auto& g : groups)
    for (int id : g.tag_ids)
      if (!g.group_T_tag.count(id))
        return util::InvalidArgument("group " + g.name + ": no layout for tag " +
                                     std::to_string(id));
  for (size_t i = 1; i < rows.size(); ++i)
    if (rows[i].frame < rows[i - 1].frame)
      return util::InvalidArgument("tracks are not sorted by frame");
  GroupTrackResult result;
  util::Status status;
  ForEachFrame(rows, [&](const std::vector<TagObservation>& fr) {
    for (const auto& g : groups) {
      auto gp = EstimateGroupPose(camera, tracker_options, g, fr, options);
      if (!gp.ok()) {
        if (gp.status().code() != util::StatusCode::kNotFound && status.ok()) status = gp.status();
        continue;
      }
      const Eigen::Isometry3d group_T_camera = gp->camera_T_group.inverse();
      for (const auto& o : fr) {
        if (!o.has_pose ||
            std::find(g.tag_ids.begin(), g.tag_ids.end(), o.detection.id) != g.tag_ids.end())
          continue;
        RelativeTagPose r;
        r.frame = o.frame;
        r.time_s = o.time_s;
        r.group = g.name;
        r.tag_id = o.detection.id;
        r.group_T_tag = group_T_camera * o.camera_T_tag;
        result.relative_poses.push_back(r);
      }
      result.group_poses.push_back(std::move(*gp));
    }
  });
  FGC_RETURN_IF_ERROR(status);
  return result;
}

util::Status WriteGroupCsv(const std::string& path, const GroupTrackResult& result) {
  using util::FormatDouble;
  util::AtomicFileWriter w(path);
  std::ostream& os = w.stream();
  os << "frame,time_s,group,kind,tag_id,n_tags,tx_mm,ty_mm,tz_mm,rx_rad,ry_rad,rz_rad,reproj_"
        "px\n";
  auto pose = [&](const Eigen::Isometry3d& T) {
    cv::Vec3d r, t;
    PoseToRvecTvec(T, &r, &t);
    os << ',' << FormatDouble(t[0] * 1e3) << ',' << FormatDouble(t[1] * 1e3) << ','
       << FormatDouble(t[2] * 1e3) << ',' << FormatDouble(r[0]) << ',' << FormatDouble(r[1]) << ','
       << FormatDouble(r[2]);
  };
  size_t j = 0;
  for (const auto& g : result.group_poses) {
    os << g.frame << ',' << FormatDouble(g.time_s) << ',' << util::CsvField(g.group)
       << ",camera_T_group,-1," << g.n_tags;
    pose(g.camera_T_group);
    os << ',' << FormatDouble(g.reproj_px, 6) << '\n';
    // Relative poses of this frame and group follow their group pose.
    while (j < result.relative_poses.size() && result.relative_poses[j].frame == g.frame &&
           result.relative_poses[j].group == g.group) {
      const auto& r = result.relative_poses[j++];
      os << r.frame << ',' << FormatDouble(r.time_s) << ',' << util::CsvField(r.group)
         << ",group_T_tag," << r.tag_id << ',' << g.n_tags;
      pose(r.group_T_tag);
      os << ',' << FormatDouble(g.reproj_px, 6) << '\n';
    }
  }
  FGC_RETURN_IF_ERROR(w.Commit());
  return util::Status::Ok();
}

}  // namespace fgc::vision
