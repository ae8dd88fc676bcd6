#pragma once
// Rigid groups of tags ("body" = several tags on the robot body): one pose per
// group and frame from all the group's visible corners (solvePnP), and the
// pose of other tags relative to the group (group_T_tag: what load tests need,
// e.g. a foot tag relative to the body).
//
// The group frame is the frame of its reference tag (the first listed id).
// The layout (group_T_tag of every member) is either given (known geometry,
// e.g. from synth) or estimated from the frames where all members are seen
// (EstimateGroupLayout: mean of the single-tag relative poses).
//
//   TagGroup body{"body", {0, 1, 2}, {}};
//   EstimateGroupLayout(rows, TagGroupOptions{}, &body);
//   auto result = ComputeGroupPoses(rows, camera, tracker_options, {body}, TagGroupOptions{});
//   WriteGroupCsv("groups.csv", *result);

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fgc/util/status.h"
#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/camera.h"

namespace fgc::vision {

struct TagGroup {
  std::string name;
  std::vector<int> tag_ids;                      // first = reference tag (group frame)
  std::map<int, Eigen::Isometry3d> group_T_tag;  // layout [m]; empty = estimate it
};

struct TagGroupOptions {
  // Frames with every member seen that EstimateGroupLayout averages (0 = all).
  int layout_frames = 0;
  // Members a frame needs for a group pose (>= 1; 1 = any single member).
  int min_tags = 1;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

// Parses "name=id,id,..." (the CLI's --group value); InvalidArgument otherwise.
util::Expected<TagGroup> ParseTagGroup(const std::string& spec);

// Fills group->group_T_tag from the observations (which must have poses).
// NotFound when no frame shows every member.
util::Status EstimateGroupLayout(const std::vector<TagObservation>& rows,
                                 const TagGroupOptions& options, TagGroup* group);

struct GroupPose {
  int64_t frame = 0;
  double time_s = 0;
  std::string group;
  int n_tags = 0;                                                    // members used
  Eigen::Isometry3d camera_T_group = Eigen::Isometry3d::Identity();  // [m]
  double reproj_px = 0;                                              // RMS over all corners used
};

struct RelativeTagPose {
  int64_t frame = 0;
  double time_s = 0;
  std::string group;
  int tag_id = -1;
  Eigen::Isometry3d group_T_tag = Eigen::Isometry3d::Identity();  // [m]
};

struct GroupTrackResult {
  std::vector<GroupPose> group_poses;
  std::vector<RelativeTagPose> relative_poses;  // non-member tags with a pose, per frame and group
};

// Pose of one group in one frame from the frame's observations (corners of all
// visible members, tag sizes from tracker_options). NotFound when fewer than
// options.min_tags members are visible.
util::Expected<GroupPose> EstimateGroupPose(const CameraModel& camera,
                                            const TagTrackerOptions& tracker_options,
                                            const TagGroup& group,
                                            const std::vector<TagObservation>& frame_rows,
                                            const TagGroupOptions& options = {});

// All frames, all groups (layouts must be set). Rows must be sorted by frame
// (as TrackVideo returns them) and have poses.
util::Expected<GroupTrackResult> ComputeGroupPoses(const std::vector<TagObservation>& rows,
                                                   const CameraModel& camera,
                                                   const TagTrackerOptions& tracker_options,
                                                   const std::vector<TagGroup>& groups,
                                                   const TagGroupOptions& options = {});

// groups.csv: frame, time_s, group, kind, tag_id, n_tags, tx_mm, ty_mm, tz_mm,
// rx_rad, ry_rad, rz_rad, reproj_px; kind = camera_T_group (tag_id -1) or
// group_T_tag (the tag relative to the group; n_tags and reproj_px of the
// group pose). Rows sorted by frame. Atomic.
util::Status WriteGroupCsv(const std::string& path, const GroupTrackResult& result);

}  // namespace fgc::vision
