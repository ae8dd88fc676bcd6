// Rigid tag groups: layout estimation, one pose per group from all corners,
// and relative poses of a foot tag to the body group, on rendered frames with
// a known geometry.
#include <gtest/gtest.h>

#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"
#include "fgc/vision/tag_groups.h"

namespace fgc::vision {
namespace {

Eigen::Isometry3d Pose(double tx_mm, double ty_mm, double tz_mm, double rx = 0, double ry = 0,
                       double rz = 0) {
  return PoseFromRvecTvec({rx, ry, rz}, {tx_mm * 1e-3, ty_mm * 1e-3, tz_mm * 1e-3});
}

TEST(TagGroups, ParseSpec) {
  auto g = ParseTagGroup("body=0,1, 2");
  ASSERT_TRUE(g.ok()) << g.status().message();
  EXPECT_EQ(g->name, "body");
  EXPECT_EQ(g->tag_ids, (std::vector<int>{0, 1, 2}));
  EXPECT_FALSE(ParseTagGroup("body").ok());
  EXPECT_FALSE(ParseTagGroup("body=1,x").ok());
  EXPECT_FALSE(ParseTagGroup("body=1,1").ok());
}

TEST(TagGroups, BodyGroupAndFootRelativePose) {
  CameraModel cam = CameraModel::FromFov(640, 480, 60);
  cam.distortion = {-0.05, 0.01, 0, 0, 0};
  SynthRenderOptions ro;
  TagRenderer renderer(cam, "tag36h11", ro);
  // Body: three 30 mm tags on a plate (layout by hand, in the frame of tag 0).
  const std::map<int, Eigen::Isometry3d> body_T_tag = {
      {0, Eigen::Isometry3d::Identity()}, {1, Pose(60, 0, 0)}, {2, Pose(0, 50, 0, 0, 0, 0.5)}};
  // Foot tag 4 relative to the body, moving 2 mm per frame along body y.
  std::vector<std::vector<TagPlacement>> frames;
  std::vector<Eigen::Isometry3d> truth_body_T_foot;
  for (int f = 0; f < 6; ++f) {
    Eigen::Isometry3d camera_T_body = Pose(-70 + 3 * f, -40, 380, 0.25, -0.15, 0.05 * f);
    Eigen::Isometry3d body_T_foot = Pose(110, 80 + 2.0 * f, 10, 0, 0.3, 0);
    std::vector<TagPlacement> tags;
    for (const auto& [id, T] : body_T_tag) tags.push_back({id, 0.03, camera_T_body * T});
    tags.push_back({4, 0.03, camera_T_body * body_T_foot});
    frames.push_back(tags);
    truth_body_T_foot.push_back(body_T_foot);
  }
  TagTrackerOptions to;
  to.tag_size_m = 0.03;
  to.camera = cam;
  AprilTagTracker tracker(to);
  std::vector<TagObservation> rows;
  for (int f = 0; f < 6; ++f) {
    auto obs = tracker.Process(
        renderer.Render(frames[static_cast<size_t>(f)], static_cast<uint64_t>(f)), f, f / 30.0);
    ASSERT_EQ(obs.size(), 4u) << "frame " << f;
    rows.insert(rows.end(), obs.begin(), obs.end());
  }
  TagGroup body{"body", {0, 1, 2}, {}};
  ASSERT_TRUE(EstimateGroupLayout(rows, {}, &body).ok());
  for (const auto& [id, T] : body_T_tag) {
    EXPECT_LT((body.group_T_tag[id].translation() - T.translation()).norm(), 1.5e-3)
        << "tag " << id;
    EXPECT_LT(Eigen::AngleAxisd(body.group_T_tag[id].rotation().transpose() * T.rotation()).angle(),
              0.02);
  }
  // With the true layout the group pose and relative pose are tighter than single tags.
  TagGroup known{"body", {0, 1, 2}, body_T_tag};
  auto res = ComputeGroupPoses(rows, cam, to, {known});
  ASSERT_TRUE(res.ok()) << res.status().message();
  ASSERT_EQ(res->group_poses.size(), 6u);
  ASSERT_EQ(res->relative_poses.size(), 6u);
  for (int f = 0; f < 6; ++f) {
    const auto& gp = res->group_poses[static_cast<size_t>(f)];
    EXPECT_EQ(gp.n_tags, 3);
    EXPECT_LT(gp.reproj_px, 0.2);
    const auto& rp = res->relative_poses[static_cast<size_t>(f)];
    EXPECT_EQ(rp.tag_id, 4);
    EXPECT_LT(
        (rp.group_T_tag.translation() - truth_body_T_foot[static_cast<size_t>(f)].translation())
            .norm(),
        2.0e-3)
        << "frame " << f;
  }
  // The foot's known motion along body y is recovered (frames 5 - 0: 10 mm).
  const double dy_mm = 1e3 * (res->relative_poses[5].group_T_tag.translation().y() -
                              res->relative_poses[0].group_T_tag.translation().y());
  EXPECT_NEAR(dy_mm, 10.0, 0.6);
  // Missing a member: a group still gets a pose from the others.
  std::vector<TagObservation> two;
  for (const auto& r : rows)
    if (r.frame == 0 && r.detection.id != 1) two.push_back(r);
  auto gp = EstimateGroupPose(cam, to, known, two);
  ASSERT_TRUE(gp.ok());
  EXPECT_EQ(gp->n_tags, 2);
}

}  // namespace
}  // namespace fgc::vision
