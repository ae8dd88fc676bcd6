// Sag cases measured from video: a synthetic 640x480 scene (vision synth) with
// three static surface tags and three body tags moved by a known pose change
// between the reference and the loaded segment; tracked with the AprilTag
// tracker, measured by MeasureFromTracks; plus a missing-key error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "fgc/calib/experiment.h"
#include "fgc/calib/video_measurement.h"
#include "fgc/util/units.h"
#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/synth.h"

namespace fgc::calib {
namespace {

Eigen::Isometry3d Pose(double tx_mm, double ty_mm, double tz_mm, double rx = 0, double ry = 0,
                       double rz = 0) {
  return vision::PoseFromRvecTvec({rx, ry, rz}, {tx_mm * 1e-3, ty_mm * 1e-3, tz_mm * 1e-3});
}

// ZYX: R = Rz(yaw) Ry(pitch) Rx(roll) (model::SagResult::rpy_rad).
Eigen::Isometry3d PoseRpy(const Eigen::Vector3d& t_m, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = t_m;
  return T;
}

std::string CaseYaml(const std::string& video_extra) {
  return "format_version: 1\nname: sag video\ntype: sag\ncamera: camera.yaml\ncases:\n"
         "  - name: ceil\n    climbing_angle_deg: 180\n    stance_legs: [LF, RF, LH, RH]\n"
         "    payload_kg: 0.2\n"
         "    video: {tracks: tracks.csv, unloaded_frames: [0, 4], loaded_frames: [5, 9], "
         "surface_tags: [0, 1, 2], tag_size_mm: 30" +
         video_extra + "}\n";
}

TEST(SagVideo, MeasuresKnownPoseChangeFromSyntheticTracks) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "fgc_sag_video";
  std::filesystem::create_directories(dir);
  vision::CameraModel cam = vision::CameraModel::FromFov(640, 480, 60);
  ASSERT_TRUE(vision::SaveCamera((dir / "camera.yaml").string(), cam).ok());
  vision::SynthRenderOptions ro;  // noise 2 grey levels, supersample 4
  vision::TagRenderer renderer(cam, "tag36h11", ro);
  const double size = 0.03;
  const Eigen::Isometry3d camera_T_surface = Pose(-150, -60, 420, 0.15, -0.1, 0.02);
  const std::vector<std::pair<int, Eigen::Isometry3d>> surface_tags = {
      {0, Pose(0, 0, 0)}, {1, Pose(0, 120, 0)}, {2, Pose(60, 60, 0)}};
  const std::vector<std::pair<int, Eigen::Isometry3d>> body_tags = {
      {3, Pose(0, 0, 0)}, {4, Pose(0, 120, 0)}, {5, Pose(70, 60, 0)}};
  const Eigen::Vector3d t_ref(0.170, 0.002, -0.010), rpy_ref(0.01, -0.02, 0.03);
  const Eigen::Vector3d dt_m(0.5e-3, -0.3e-3, 1.2e-3),
      drpy(0.3 * util::kRadPerDeg, -0.2 * util::kRadPerDeg, 0.4 * util::kRadPerDeg);
  vision::TagTrackerOptions to;
  to.tag_size_m = size;
  to.camera = cam;
  vision::AprilTagTracker tracker(to);
  std::vector<vision::TagObservation> rows;
  for (int f = 0; f < 10; ++f) {
    const bool loaded = f >= 5;
    const Eigen::Isometry3d surface_T_body =
        loaded ? PoseRpy(t_ref + dt_m, rpy_ref + drpy) : PoseRpy(t_ref, rpy_ref);
    std::vector<vision::TagPlacement> tags;
    for (const auto& [id, T] : surface_tags) tags.push_back({id, size, camera_T_surface * T});
    for (const auto& [id, T] : body_tags)
      tags.push_back({id, size, camera_T_surface * surface_T_body * T});
    auto obs = tracker.Process(renderer.Render(tags, static_cast<uint64_t>(f)), f, f / 30.0);
    ASSERT_EQ(obs.size(), 6u) << "frame " << f;
    rows.insert(rows.end(), obs.begin(), obs.end());
  }
  ASSERT_TRUE(vision::WriteTracksCsv((dir / "tracks.csv").string(), rows, true).ok());

  auto ex = ParseExperimentYaml(CaseYaml(", body_tags: [3, 4, 5]"), (dir / "sag.yaml").string(),
                                dir.string());
  ASSERT_TRUE(ex.ok()) << ex.status().message();
  ASSERT_TRUE(NeedsVideoMeasurement(*ex));
  ASSERT_TRUE(MeasureFromTracks(VideoMeasurementOptions{}, &ex.value()).ok());
  const SagCase& c = ex->sag_cases.at(0);
  ASSERT_TRUE(c.has_measurement);
  ASSERT_TRUE(c.sigma_translation_m && c.sigma_rotation_rad);
  const Eigen::Vector3d et = c.measured_pose_change.head<3>() - dt_m;
  const Eigen::Vector3d er = c.measured_pose_change.tail<3>() - drpy;
  std::printf("error translation [mm] %.4f %.4f %.4f  sigma %.4f %.4f %.4f\n", et.x() * 1e3,
              et.y() * 1e3, et.z() * 1e3, c.sigma_translation_m->x() * 1e3,
              c.sigma_translation_m->y() * 1e3, c.sigma_translation_m->z() * 1e3);
  std::printf("error rotation [deg] %.4f %.4f %.4f  sigma %.4f %.4f %.4f\n",
              er.x() / util::kRadPerDeg, er.y() / util::kRadPerDeg, er.z() / util::kRadPerDeg,
              c.sigma_rotation_rad->x() / util::kRadPerDeg,
              c.sigma_rotation_rad->y() / util::kRadPerDeg,
              c.sigma_rotation_rad->z() / util::kRadPerDeg);
  // Tolerances: in the surface plane a group pose is good to ~0.02 mm here
  // (30 mm tags ~45 px wide, corner noise ~0.05 px); along the surface normal
  // (~ the camera axis) depth is ~10x weaker (measured 0.14 mm error with
  // 0.16 mm reported sigma), hence 0.3 mm; rotations measured <= 0.013 deg.
  // Every error must also lie within 3 of the reported sigmas.
  const Eigen::Vector3d tol_t(0.1e-3, 0.1e-3, 0.3e-3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(et[k]), tol_t[k]) << "translation axis " << k;
    EXPECT_LT(std::abs(er[k]), 0.05 * util::kRadPerDeg) << "rotation axis " << k;
    EXPECT_LT(std::abs(et[k]), 3 * (*c.sigma_translation_m)[k]) << "translation axis " << k;
    EXPECT_LT(std::abs(er[k]), 3 * (*c.sigma_rotation_rad)[k]) << "rotation axis " << k;
  }
  // The round trip keeps the video block.
  auto again = ParseExperimentYaml(ExperimentToYaml(*ex, dir.string()), "again.yaml", dir.string());
  ASSERT_TRUE(again.ok()) << again.status().message();
  ASSERT_TRUE(again->sag_cases.at(0).video.has_value());
  EXPECT_EQ(again->sag_cases.at(0).video->body_tag_ids, (std::vector<int>{3, 4, 5}));
}

TEST(SagVideo, MissingKeyNamesFileAndKey) {
  auto ex = ParseExperimentYaml(CaseYaml(""), "sagv.yaml", ".");
  ASSERT_FALSE(ex.ok());
  const std::string m = ex.status().message();
  EXPECT_NE(m.find("sagv.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("cases[0].video.body_tags"), std::string::npos) << m;
}

}  // namespace
}  // namespace fgc::calib
