#pragma once
// End-to-end check with ground truth (`fgc demo`): a virtual bench test of a
// robot with known stiffness. Plan the experiment (from a deliberately wrong
// nominal robot), simulate the deflections with the TRUE robot, render them
// with the vision synthesiser (tags on the clamped body and on the foot;
// noise, codec compression), track the video with the AprilTag tracker, turn
// the tracks into measured displacements, fit, and compare the FGC
// compensation tables of the fitted and the true robot.

#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fgc/calib/experiment.h"
#include "fgc/calib/identify.h"
#include "fgc/calib/plan.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/provenance.h"
#include "fgc/util/status.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/synth.h"

namespace fgc::calib {

// Camera and tags of the virtual bench, in the body frame.
struct BenchRig {
  vision::CameraModel camera;
  Eigen::Isometry3d body_T_camera = Eigen::Isometry3d::Identity();
  int foot_tag_id = 10;
  double foot_tag_size_m = 0.012;  // black square edge; its centre on the foot point
  // Mounting of the foot tag, rigid on the last link: body_R_tag = body_R_foot *
  // foot_R_tag. SideView turns it to face the camera at the nominal pose, turned
  // by foot_tag_turn_deg about the vertical (a fronto-parallel tag's tilt is ambiguous).
  Eigen::Matrix3d foot_R_tag = Eigen::Matrix3d::Identity();
  std::vector<int> body_tag_ids;
  double body_tag_size_m = 0.02;
  std::vector<Eigen::Isometry3d> body_T_body_tag;
  // Side view of `leg` (camera beside it, looking across the leg at the body),
  // width x height px, horizontal field of view hfov_deg. InvalidArgument for an unknown leg.
  static util::Expected<BenchRig> SideView(const model::RobotModel& robot, const std::string& leg,
                                           int width, int height, double hfov_deg,
                                           double foot_tag_size_m = 0.012,
                                           double foot_tag_turn_deg = 20.0);
  // All tags of a frame for a foot pose (body frame): the foot tag turns with the link.
  std::vector<vision::TagPlacement> Placements(const Eigen::Vector3d& body_p_foot_m,
                                               const Eigen::Matrix3d& body_R_foot) const;
  // Every tag of the frame fully in view (with its white border).
  bool InView(const Eigen::Vector3d& body_p_foot_m, const Eigen::Matrix3d& body_R_foot) const;
};

struct BenchVideoOptions {
  int frames_per_segment = 6;  // frames of each steady segment (unloaded, loaded)
  int transition_frames = 1;   // frames between segments with the foot half-way (excluded)
  double fps = 10.0;
  vision::SynthRenderOptions render;     // noise, supersampling, seed
  std::string video_file = "bench.avi";  // extension picks the codec (.avi: MJPG compression)
  bool progress = true;           // progress bars: render, track, and RunDemo's plan and tables
  util::Status Validate() const;  // names the field, the allowed range and the value
};

// Simulates every case with `truth` (forward statics, loaded and reference),
// renders one video of all cases into dir/video_file (+ ground truth CSV),
// writes dir/camera.yaml, and fills the cases' video blocks and ex->tags.
util::Status RenderBenchVideo(const model::RobotModel& truth, const BenchRig& rig,
                              const BenchVideoOptions& options, const std::string& dir,
                              Experiment* ex);

// Tracks dir/video with the rig's camera and tag sizes into tracks_csv.
util::Status TrackBenchVideo(const BenchRig& rig, const std::string& video_path,
                             const std::string& tracks_csv, bool progress,
                             std::string* brief = nullptr);

struct DemoOptions {
  std::string truth_robot_path;  // robot with the true stiffness (default ef1.yaml)
  // Robot whose stiffness values the fit starts from (geometry: the truth's);
  // empty = the truth with every link's tip stiffness start_link_k_N_per_m.
  std::string start_robot_path;
  // The plan assumes this joint stiffness (N m/rad) when > 0: the user knows the
  // servos are soft hobby servos but not how soft (a rigid guess sees nothing).
  double plan_joint_stiffness_Nm_per_rad = 0.0;
  double foot_tag_size_m = 0.012;         // foot tag edge
  bool require_all_identifiable = false;  // acceptance: every parameter identifiable
  std::string out_dir = "demo";
  // The folder out_dir becomes when it is a staging folder renamed at the end (the CLI's
  // atomic output folder): report.json records its inputs under this name. Empty = out_dir.
  std::string recorded_out_dir;
  // Recorded in the fitted robot and report.json of the chain (the CLI's run record).
  util::Provenance provenance;
  std::string leg = "LF";
  int num_cases = 24;
  double mass_kg = 0.1;
  // The fit starts from (and the plan uses) the truth robot with every link's
  // tip stiffness replaced by this value -- an uninformed nominal guess.
  double start_link_k_N_per_m = 500.0;
  int width = 1280, height = 720;
  double hfov_deg = 60.0;
  // A repeat of the experiment does not put the camera at the same place to a
  // pixel, so the tags' sub-pixel phases -- and with them the static corner bias
  // of tag localisation -- differ between repeats. rig_jitter_seed != 0 moves
  // the camera by N(0, rig_jitter_mm) per axis and turns it by
  // N(0, rig_jitter_deg) per axis before planning (Monte Carlo over the whole
  // measurement error, not only the sensor noise); 0 = the nominal rig.
  uint64_t rig_jitter_seed = 0;
  double rig_jitter_mm = 1.0;
  double rig_jitter_deg = 0.3;
  double joint_range_rad = 0.45;  // planning grid around the nominal angles
  int grid_points = 5;
  BenchVideoOptions video;
  bool measure_rotation = true;  // use the foot tag's rotation (VideoMeasurementOptions)
  IdentifyOptions identify;
  // FGC tables of the fitted and the true robot (ambling gait).
  double gait_period_s = 8.0;
  int samples_per_phase = 2;
  double climbing_angle_deg = 180.0;
  std::function<void(const std::string&)> log;  // stage messages (may be empty)
  util::Status Validate() const;                // names the field, the allowed range and the value
};

struct DemoSummary {
  std::map<std::string, double> parameter_errors_pct;  // identifiable parameters
  std::map<std::string, bool> truth_in_ci95;
  double max_abs_error_pct = 0.0;
  double compensation_max_diff_mm = 0.0;
  bool compensation_compared = false;
  std::string compensation_note;
  bool passed = false;  // all identifiable within 5 %, compensation within 0.2 mm
  double rotation_noise_deg_per_frame = 0.0;  // median per-frame foot tag rotation scatter
  std::map<std::string, double> stage_seconds;
  IdentifyResult fit;
  Experiment experiment;
};

// The soft-servo chain: truth data_dir/robots/soft_servo_example.yaml, the fit
// starts from data_dir/robots/ef1.yaml (rigid 3e4 N m/rad servos), the plan
// assumes 5 N m/rad hobby servos, 50 g loads, a 20 mm foot tag and 10 frames
// per segment (foot rotation to a few hundredths of a degree), every
// parameter must be identifiable.
DemoOptions SoftServoDemoOptions(const std::string& data_dir);

// Runs the chain, writing into out_dir: plan.yaml, experiment.yaml (with
// measurements), bench.avi + ground truth, camera.yaml, tracks.csv,
// fitted_robot.yaml, report/ (calibrate report), compensation_fitted.csv,
// compensation_true.csv, compensation_compare.csv, summary.json.
util::Expected<DemoSummary> RunDemo(const DemoOptions& options);

}  // namespace fgc::calib
