#pragma once
// Load-test experiment files (format: docs/calibration.md). A bench test
// clamps the body and loads one foot with known forces in several leg
// configurations; each case holds the configuration, the load, and the
// measured foot displacement (loaded minus unloaded, body axes) -- either
// typed in (mm) or taken from a tag track of the case's video segments.
// SI inside; mm only in the file keys that say so.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc::calib {

// Inclusive frame range of a steady segment of a video/track.
struct FrameRange {
  int first = 0;
  int last = -1;
  int count() const { return last - first + 1; }
};

// Where a case's displacement comes from when it is measured on video.
struct CaseVideo {
  std::string tracks_path;  // `fgc track` CSV (resolved against the experiment file)
  FrameRange unloaded;      // frames with the reference load only
  FrameRange loaded;        // frames with the full load
};

struct BenchCase {
  std::string name;
  int source_line = 0;  // 1-based line of the case in the file (for messages)
  std::string leg;      // leg name in the robot file
  int leg_index = -1;   // resolved against a robot by ResolveExperiment
  // Configuration: commanded joint angles, or a rigid foot target (body frame)
  // that ResolveExperiment turns into q_cmd by rigid IK.
  Eigen::VectorXd q_cmd_rad;
  std::optional<Eigen::Vector3d> body_p_foot_target_m;
  // Load: force applied TO THE FOOT (body axes) in the loaded segment, and in
  // the unloaded/reference segment (usually zero, e.g. a hook's weight).
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d reference_force_N = Eigen::Vector3d::Zero();
  double mass_kg = 0.0;  // when given as a hung mass (provenance for the report)
  // Measurement: foot displacement loaded - unloaded, body axes.
  bool has_measurement = false;
  Eigen::Vector3d measured_displacement_m = Eigen::Vector3d::Zero();
  // Covariance of the measured displacement (m^2); zero = use the default sigma.
  Eigen::Matrix3d measurement_cov_m2 = Eigen::Matrix3d::Zero();
  // Optional: rotation of the last link's tip frame, the rotation vector (unit
  // axis * angle, rad) of dR = R_loaded R_unloaded^T in body axes. It does not
  // depend on how a tag is mounted on the link (only that it is rigid).
  bool has_rotation = false;
  Eigen::Vector3d measured_rotation_rad = Eigen::Vector3d::Zero();
  // Covariance of the measured rotation (rad^2); zero = default_sigma_deg.
  Eigen::Matrix3d rotation_cov_rad2 = Eigen::Matrix3d::Zero();
  // The static tag-bias parts of the two covariances above (included in them;
  // zero = none given). The fit may rescale them from its residuals
  // (IdentifyOptions::estimate_static_bias); video measurements fill them.
  Eigen::Matrix3d measurement_static_cov_m2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d rotation_static_cov_rad2 = Eigen::Matrix3d::Zero();
  std::optional<CaseVideo> video;
};

// Where a sag case's pose change comes from when it is measured on video:
// surface_T_body from two rigid tag groups (vision::ComputeGroupPoses), per
// frame, averaged over each segment. The groups' frames (= their first tags'
// frames) are taken as the surface frame and the body frame.
struct SagVideo {
  std::string tracks_path;  // `fgc track --camera` CSV (resolved against the experiment file)
  FrameRange unloaded;      // frames with the reference payload
  FrameRange loaded;        // frames with the full payload
  std::vector<int> surface_tag_ids;  // rigid group on the surface (first = surface frame)
  std::vector<int> body_tag_ids;     // rigid group on the body (first = body frame)
  double tag_size_m = 0.0;           // edge (black border) of the surface and body tags
};

// Whole-robot sag case (type: sag): stance feet anchored on a surface at
// climbing angle (0 floor, pi/2 wall, pi ceiling), legs at their command
// angles, payload on the body (at the CoM). Measured: body pose change
// loaded - reference in the surface frame (= nominal body frame).
struct SagCase {
  std::string name;
  int source_line = 0;
  double climbing_angle_rad = util::kPi;
  std::vector<std::string> stance_legs;  // names; resolved to stance_indices
  std::vector<int> stance_indices;
  // Per-leg command angles given in the file (leg name -> q); legs not listed
  // use the robot's q_nominal_rad. Resolved: q_cmd_rad for every leg.
  std::vector<std::pair<std::string, Eigen::VectorXd>> q_cmd_given_rad;
  int q_cmd_given_line = 0;
  std::vector<Eigen::VectorXd> q_cmd_rad;
  double payload_kg = 0.0;            // loaded segment
  double reference_payload_kg = 0.0;  // unloaded / lighter segment
  bool has_measurement = false;
  // [dx, dy, dz (m); droll, dpitch, dyaw (rad)], loaded - reference.
  Eigen::Matrix<double, 6, 1> measured_pose_change = Eigen::Matrix<double, 6, 1>::Zero();
  std::optional<Eigen::Vector3d> sigma_translation_m;  // default: default_sigma_mm
  std::optional<Eigen::Vector3d> sigma_rotation_rad;   // default: default_sigma_deg
  std::optional<SagVideo> video;  // measured from tag tracks (calib/video_measurement.h)
};

// Tags of a video bench test. The foot tag's centre must sit on the foot
// point; mounted rigidly on the last link, its orientation change is the
// link's rotation (measured: rotation_deg).
struct TagSetup {
  std::string family = "tag36h11";
  double tag_size_m = 0.0;        // foot tag edge (black border), m
  std::vector<int> body_tag_ids;  // rigid group on the clamped body (first = group frame)
  double body_tag_size_m =
      0.0;  // body tags' edge; with a camera file: one solvePnP pose per frame from all body tags
  std::string body_group_path;  // vision tag-group layout file (optional)
  int foot_tag_id = -1;
  // Orientation of the body tag group's frame (= its first tag's frame) in the body frame.
  Eigen::Matrix3d body_R_group = Eigen::Matrix3d::Identity();
  // The foot tag is rigid on the last link: its orientation change is measured
  // as the case's rotation (false: a tag on a passive foot pad, position only).
  bool foot_rotation = true;
};

struct Experiment {
  std::string name;
  std::string source_path;
  std::string type = "bench";       // default case type: bench or sag (a case may override)
  std::string robot_path;           // optional nominal robot (resolved path)
  std::string truth_robot_path;     // optional ground truth (synthetic experiments)
  std::string camera_path;          // optional camera intrinsics for the tracks
  double gravity_mps2 = 9.81;       // converts hung masses to forces
  double default_sigma_mm = 0.05;   // per-axis measurement sigma when a case gives none
  double default_sigma_deg = 0.02;  // per-axis rotation sigma (sag and bench rotation rows)
  std::optional<TagSetup> tags;
  std::vector<BenchCase> cases;    // type: bench
  std::vector<SagCase> sag_cases;  // type: sag
  // Optional priors from section geometry and material (see SectionPrior).
  struct SectionPrior {
    std::string link;           // link name
    double E_Pa = 2.3e9;        // Young's modulus (Formlabs Tough 2000: 2.0-2.6 GPa)
    double E_rel_sigma = 0.12;  // relative 1-sigma of E (and of the section)
    // Hollow rectangular section: outer extents along the deflection axes and wall.
    double extent_x_m = 0.0;  // section extent along the link-frame x deflection
    double extent_z_m = 0.0;  // along the z deflection
    double wall_m = 0.0;      // 0 = solid
    double I_x_m4() const;    // second moment for bending in x
    double I_z_m4() const;
  };
  std::vector<SectionPrior> priors;
  double prior_weight = 1.0;  // multiplies the prior residuals (0 = off)
};

// Parses and validates; errors name the file, the 1-based line and the key.
util::Expected<Experiment> LoadExperiment(const std::string& path);
util::Expected<Experiment> ParseExperimentYaml(const std::string& text, const std::string& source,
                                               const std::string& base_dir = ".");
// Resolves legs and foot targets against a robot (names, sizes, rigid IK).
util::Status ResolveExperiment(const model::RobotModel& robot, Experiment* experiment);
// Serialises (paths relative to `base_dir` when possible).
std::string ExperimentToYaml(const Experiment& experiment, const std::string& base_dir = "");
util::Status SaveExperiment(const Experiment& experiment, const std::string& path);

}  // namespace fgc::calib
