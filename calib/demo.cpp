#include "fgc/calib/demo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "fgc/calib/bench_prediction.h"
#include "fgc/calib/report.h"
#include "fgc/calib/video_measurement.h"
#include "fgc/compensation_table.h"
#include "fgc/gait.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"
#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/video_source.h"

namespace fgc::calib {
namespace {

Eigen::Vector3d NominalFoot(const model::RobotModel& robot, int leg) {
  const model::LegModel& l = robot.legs[leg];
  Eigen::VectorXd q = l.q_nominal_rad.size() == l.num_joints()
                          ? l.q_nominal_rad
                          : Eigen::VectorXd::Zero(l.num_joints());
  return model::BodyFootPosition<double>(l, robot.bending, q.data(), nullptr);
}

std::string Join(const std::string& dir, const std::string& f) {
  return (std::filesystem::path(dir) / f).string();
}

}  // namespace

util::Expected<BenchRig> BenchRig::SideView(const model::RobotModel& robot,
                                            const std::string& leg_name, int width, int height,
                                            double hfov_deg, double foot_tag_size_m,
                                            double foot_tag_turn_deg) {
  BenchRig rig;
  rig.foot_tag_size_m = foot_tag_size_m;
  FGC_ASSIGN_OR_RETURN(const int li, robot.RequireLeg(leg_name));
  const Eigen::Vector3d foot = NominalFoot(robot, li);
  const double s = foot.y() >= 0 ? 1.0 : -1.0;  // camera on the leg's side
  rig.camera = vision::CameraModel::FromFov(width, height, hfov_deg);
  // Mild lens distortion, known to the tracker (as after fgc calibrate-camera).
  rig.camera.distortion = {-0.05, 0.01, 0.0, 0.0, 0.0};
  // Camera looks along -s*y (body) at the foot's nominal height, image "down" = -z.
  Eigen::Matrix3d body_R_camera;
  const Eigen::Vector3d z_cam(0, -s, 0), y_cam(0, 0, -1);
  body_R_camera.col(0) = y_cam.cross(z_cam);
  body_R_camera.col(1) = y_cam;
  body_R_camera.col(2) = z_cam;
  rig.body_T_camera.linear() = body_R_camera;
  rig.body_T_camera.translation() =
      Eigen::Vector3d(foot.x() - 0.03, foot.y() + s * 0.22, foot.z() + 0.005);
  // Two body tags on the body's side face, turned 25 deg about the vertical so
  // their orientation is well determined (fronto-parallel tags are ambiguous).
  const double half_width = robot.body_size_m.y() > 0
                                ? 0.5 * robot.body_size_m.y()
                                : std::abs(robot.legs[li].body_p_shoulder_m.y());
  const Eigen::Matrix3d body_R_tag =
      body_R_camera *
      Eigen::AngleAxisd(25.0 * util::kRadPerDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double x0 = robot.legs[li].body_p_shoulder_m.x();
  for (int k = 0; k < 2; ++k) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = body_R_tag;
    t.translation() = Eigen::Vector3d(x0 - 0.085 + 0.032 * k, s * (half_width + 0.001), 0.004);
    rig.body_T_body_tag.push_back(t);
    rig.body_tag_ids.push_back(k);
  }
  const model::LegModel& leg = robot.legs[li];
  const Eigen::VectorXd q0 = leg.q_nominal_rad.size() == leg.num_joints()
                                 ? leg.q_nominal_rad
                                 : Eigen::VectorXd::Zero(leg.num_joints());
  const Eigen::Matrix3d body_R_foot =
      model::BodyFootRotation<double>(leg, robot.bending, q0.data(), nullptr);
  const Eigen::Matrix3d body_R_foot_tag =
      body_R_camera *
      Eigen::AngleAxisd(foot_tag_turn_deg * util::kRadPerDeg, Eigen::Vector3d::UnitY())
          .toRotationMatrix();
  rig.foot_R_tag = body_R_foot.transpose() * body_R_foot_tag;
  return rig;
}

std::vector<vision::TagPlacement> BenchRig::Placements(const Eigen::Vector3d& body_p_foot_m,
                                                       const Eigen::Matrix3d& body_R_foot) const {
  std::vector<vision::TagPlacement> out;
  const Eigen::Isometry3d camera_T_body = body_T_camera.inverse();
  for (std::size_t k = 0; k < body_tag_ids.size(); ++k)
    out.push_back({body_tag_ids[k], body_tag_size_m, camera_T_body * body_T_body_tag[k]});
  Eigen::Isometry3d body_T_foot_tag = Eigen::Isometry3d::Identity();
  body_T_foot_tag.linear() = body_R_foot * foot_R_tag;  // rigid on the last link
  body_T_foot_tag.translation() = body_p_foot_m;
  out.push_back({foot_tag_id, foot_tag_size_m, camera_T_body * body_T_foot_tag});
  return out;
}

bool BenchRig::InView(const Eigen::Vector3d& body_p_foot_m,
                      const Eigen::Matrix3d& body_R_foot) const {
  for (const vision::TagPlacement& p : Placements(body_p_foot_m, body_R_foot)) {
    if (!vision::ComputeTagTruth(camera, p).in_view) return false;
    // Facing the camera (tag z away from it, as at identity) within 55 deg, so
    // the foot tag turning with the link stays detectable.
    const Eigen::Vector3d ray = p.camera_T_tag.translation().normalized();
    if (p.camera_T_tag.linear().col(2).dot(ray) < std::cos(55.0 * util::kRadPerDeg)) return false;
  }
  return true;
}

util::Status BenchVideoOptions::Validate() const {
  return util::OptionsCheck()
      .AtLeast("frames_per_segment", frames_per_segment, 1)
      .AtLeast("transition_frames", transition_frames, 0)
      .Positive("fps", fps, "frames/s")
      .Nested("render", render.Validate())
      .That(!video_file.empty(), "video_file", "a file name", "\"\"");
}

util::Status DemoOptions::Validate() const {
  return util::OptionsCheck()
      .NonNegative("plan_joint_stiffness_Nm_per_rad", plan_joint_stiffness_Nm_per_rad,
                   "N m/rad (0 = rigid guess)")
      .Positive("foot_tag_size_m", foot_tag_size_m, "m")
      .That(!out_dir.empty(), "out_dir", "a folder", "\"\"")
      .That(!leg.empty(), "leg", "a leg name", "\"\"")
      .AtLeast("num_cases", num_cases, 1)
      .Positive("mass_kg", mass_kg, "kg")
      .Positive("start_link_k_N_per_m", start_link_k_N_per_m, "N/m")
      .AtLeast("width", width, 16)
      .AtLeast("height", height, 16)
      .That(hfov_deg > 0 && hfov_deg < 180, "hfov_deg", "a field of view in (0, 180) deg",
            util::FormatNumber(hfov_deg))
      .NonNegative("rig_jitter_mm", rig_jitter_mm, "mm")
      .NonNegative("rig_jitter_deg", rig_jitter_deg, "deg")
      .Positive("joint_range_rad", joint_range_rad, "rad")
      .AtLeast("grid_points", grid_points, 1)
      .Nested("video", video.Validate())
      .Nested("identify", identify.Validate())
      .Positive("gait_period_s", gait_period_s, "s")
      .AtLeast("samples_per_phase", samples_per_phase, 1)
      .Finite("climbing_angle_deg", climbing_angle_deg, "deg");
}

util::Status RenderBenchVideo(const model::RobotModel& truth, const BenchRig& rig,
                              const BenchVideoOptions& opt, const std::string& dir,
                              Experiment* ex) {
  FGC_RETURN_IF_ERROR(opt.Validate());
  vision::SynthScene scene;
  scene.camera = rig.camera;
  scene.fps = opt.fps;
  const int F = opt.frames_per_segment, T = opt.transition_frames;
  for (BenchCase& c : ex->cases) {
    util::Expected<BenchPrediction> p = PredictBenchCase(truth, c);
    FGC_RETURN_IF_ERROR(p);
    const Eigen::Vector3d mid = 0.5 * (p->body_p_foot_reference_m + p->body_p_foot_loaded_m);
    const Eigen::Matrix3d R_mid = Eigen::Quaterniond(p->body_R_foot_reference)
                                      .slerp(0.5, Eigen::Quaterniond(p->body_R_foot_loaded))
                                      .toRotationMatrix();
    if (!rig.InView(p->body_p_foot_reference_m, p->body_R_foot_reference) ||
        !rig.InView(p->body_p_foot_loaded_m, p->body_R_foot_loaded))
      return util::InvalidArgument("case '" + c.name + "': the foot tag leaves the camera view");
    CaseVideo v;
    v.tracks_path = Join(dir, "tracks.csv");
    const int start = static_cast<int>(scene.frames.size());
    v.unloaded = {start, start + F - 1};
    v.loaded = {start + F + T, start + 2 * F + T - 1};
    const auto ref = rig.Placements(p->body_p_foot_reference_m, p->body_R_foot_reference);
    const auto half = rig.Placements(mid, R_mid);
    const auto loaded = rig.Placements(p->body_p_foot_loaded_m, p->body_R_foot_loaded);
    for (int f = 0; f < F; ++f) scene.frames.push_back(ref);
    for (int f = 0; f < T; ++f) scene.frames.push_back(half);
    for (int f = 0; f < F; ++f) scene.frames.push_back(loaded);
    for (int f = 0; f < T; ++f) scene.frames.push_back(half);
    c.video = v;
    c.has_measurement = false;
  }
  vision::SynthVideoOptions so;
  so.render = opt.render;
  so.progress = opt.progress;
  util::Expected<vision::SynthSummary> s =
      vision::WriteSynthVideo(scene, so, Join(dir, opt.video_file), Join(dir, "bench_truth.csv"));
  FGC_RETURN_IF_ERROR(s);
  FGC_RETURN_IF_ERROR(vision::SaveCamera(Join(dir, "camera.yaml"), rig.camera));
  TagSetup tags;
  tags.family = scene.family;
  tags.tag_size_m = rig.foot_tag_size_m;
  tags.foot_tag_id = rig.foot_tag_id;
  tags.body_tag_ids = rig.body_tag_ids;
  tags.body_tag_size_m = rig.body_tag_size_m;
  tags.body_R_group = rig.body_T_body_tag.at(0).linear();
  ex->tags = tags;
  ex->camera_path = Join(dir, "camera.yaml");
  return util::Status::Ok();
}

util::Status TrackBenchVideo(const BenchRig& rig, const std::string& video_path,
                             const std::string& tracks_csv, bool progress, std::string* brief) {
  vision::VideoSourceOptions vo;
  vo.grey = true;
  util::Expected<vision::VideoSource> src = vision::VideoSource::Open(video_path, vo);
  FGC_RETURN_IF_ERROR(src);
  vision::TagTrackerOptions to;
  to.camera = rig.camera;
  to.tag_size_m = rig.body_tag_size_m;
  to.tag_size_by_id_m[rig.foot_tag_id] = rig.foot_tag_size_m;
  std::vector<vision::TagObservation> rows;
  util::Expected<vision::TrackSummary> ts = vision::TrackVideo(&src.value(), to, &rows, progress);
  FGC_RETURN_IF_ERROR(ts);
  if (brief) *brief = ts->BriefReport();
  return vision::WriteTracksCsv(tracks_csv, rows, true);
}

DemoOptions SoftServoDemoOptions(const std::string& data_dir) {
  DemoOptions o;
  o.truth_robot_path = Join(data_dir, "robots/soft_servo_example.yaml");
  o.start_robot_path = Join(data_dir, "robots/ef1.yaml");
  o.plan_joint_stiffness_Nm_per_rad = 5.0;
  o.mass_kg = 0.05;
  o.foot_tag_size_m = 0.020;
  o.video.frames_per_segment = 10;
  o.require_all_identifiable = true;
  return o;
}

namespace {

// The uninformed start robot: the truth's geometry with either one link stiffness everywhere or
// the stiffness values of another robot file.
util::Expected<model::RobotModel> StartRobot(const model::RobotModel& truth,
                                             const DemoOptions& opt) {
  model::RobotModel start = truth;
  if (opt.start_robot_path.empty()) {
    for (model::LegModel& leg : start.legs)
      for (model::Link& l : leg.links) l.k_x_N_per_m = l.k_z_N_per_m = opt.start_link_k_N_per_m;
    return start;
  }
  FGC_ASSIGN_OR_RETURN(const model::RobotModel other, model::LoadRobot(opt.start_robot_path));
  if (other.num_legs() != truth.num_legs())
    return util::InvalidArgument(opt.start_robot_path + ": start robot has " +
                                 std::to_string(other.num_legs()) + " legs, the truth " +
                                 std::to_string(truth.num_legs()));
  for (int l = 0; l < truth.num_legs(); ++l) {
    model::LegModel& leg = start.legs[l];
    const model::LegModel& o = other.legs[l];
    if (o.num_links() != leg.num_links() || o.num_joints() != leg.num_joints())
      return util::InvalidArgument(opt.start_robot_path + ": leg " + o.name +
                                   " differs in links/joints from the truth's");
    for (int i = 0; i < leg.num_links(); ++i) {
      leg.links[i].k_x_N_per_m = o.links[i].k_x_N_per_m;
      leg.links[i].k_z_N_per_m = o.links[i].k_z_N_per_m;
    }
    for (int j = 0; j < leg.num_joints(); ++j)
      leg.joints[j].stiffness_Nm_per_rad = o.joints[j].stiffness_Nm_per_rad;
  }
  return start;
}

// Moves the camera by N(0, rig_jitter_mm) / N(0, rig_jitter_deg) (a fresh static tag bias per
// Monte Carlo repeat); seed 0 leaves the rig alone.
void JitterRig(const DemoOptions& opt, BenchRig* rig) {
  if (opt.rig_jitter_seed == 0) return;
  std::mt19937_64 rng(opt.rig_jitter_seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::Vector3d dt, dr;
  for (int a = 0; a < 3; ++a) dt[a] = nd(rng) * opt.rig_jitter_mm * 1e-3;
  for (int a = 0; a < 3; ++a) dr[a] = nd(rng) * opt.rig_jitter_deg * util::kRadPerDeg;
  rig->body_T_camera.translation() += dt;
  rig->body_T_camera.linear() =
      Eigen::Matrix3d(Eigen::AngleAxisd(
          dr.norm(), dr.norm() > 0 ? Eigen::Vector3d(dr.normalized()) : Eigen::Vector3d::UnitX())) *
      rig->body_T_camera.linear();
}

// The planned experiment, from the start robot (the user does not know the truth), with the foot
// tag kept in view with a margin for the deflection (15 mm each way).
util::Expected<ExperimentPlan> PlanDemo(const DemoOptions& opt, const model::RobotModel& truth,
                                        const model::RobotModel& start, const BenchRig& rig) {
  PlanOptions po;
  po.leg = opt.leg;
  po.num_cases = opt.num_cases;
  po.mass_kg = opt.mass_kg;
  po.grid_points = opt.grid_points;
  po.joint_range_rad = opt.joint_range_rad;
  po.progress = opt.video.progress;  // (the demo's one progress switch)
  FGC_ASSIGN_OR_RETURN(const int li, truth.RequireLeg(opt.leg));
  po.accept = [&](const BenchCase& c) {
    const Eigen::Vector3d f =
        model::BodyFootPosition<double>(truth.legs[li], truth.bending, c.q_cmd_rad.data(), nullptr);
    const Eigen::Matrix3d R =
        model::BodyFootRotation<double>(truth.legs[li], truth.bending, c.q_cmd_rad.data(), nullptr);
    for (int a = 0; a < 3; ++a)
      for (double d : {-0.015, 0.015})
        if (!rig.InView(f + d * Eigen::Vector3d::Unit(a), R)) return false;
    return true;
  };
  model::RobotModel plan_robot = start;
  if (opt.plan_joint_stiffness_Nm_per_rad > 0)
    for (model::LegModel& leg : plan_robot.legs)
      for (model::Joint& j : leg.joints)
        j.stiffness_Nm_per_rad = opt.plan_joint_stiffness_Nm_per_rad;
  return PlanExperiment(plan_robot, po);
}

// Parameter errors against the truth (sum->parameter_errors_pct, truth_in_ci95,
// max_abs_error_pct); true when every identifiable one is within 5 %.
bool CheckParameters(const DemoOptions& opt, DemoSummary* sum) {
  bool params_ok = true;
  for (const ParameterEstimate& p : sum->fit.parameters) {
    if (opt.require_all_identifiable && !p.identifiable) params_ok = false;
    if (!p.identifiable || !p.truth) continue;
    const double e = 100.0 * (p.value - *p.truth) / *p.truth;
    sum->parameter_errors_pct[p.name] = e;
    sum->truth_in_ci95[p.name] = *p.truth >= p.ci95_low && *p.truth <= p.ci95_high;
    sum->max_abs_error_pct = std::max(sum->max_abs_error_pct, std::abs(e));
    if (std::abs(e) > 5.0) params_ok = false;
  }
  if (sum->parameter_errors_pct.empty()) params_ok = false;
  return params_ok;
}

// FGC compensation tables (ambling) of the fitted and the true robot, written with their
// comparison; returns the largest difference of the commanded foot positions (mm).
util::Expected<double> CompareCompensation(const DemoOptions& opt, const model::RobotModel& truth,
                                           const model::RobotModel& fitted,
                                           const std::string& dir) {
  GaitOptions go;
  go.type = GaitType::kAmbling;
  go.period_s = opt.gait_period_s;
  std::vector<Eigen::Vector3d> nominal;
  std::vector<std::string> names;
  for (int l = 0; l < truth.num_legs(); ++l) {
    nominal.push_back(NominalFoot(truth, l));
    names.push_back(truth.legs[l].name);
  }
  FGC_ASSIGN_OR_RETURN(const Gait gait, Gait::Create(go, names, nominal));
  CompensationTableOptions to;
  to.samples_per_phase = opt.samples_per_phase;
  to.progress = opt.video.progress;
  to.compensator.forces.climbing_angle_rad = opt.climbing_angle_deg * util::kRadPerDeg;
  FGC_ASSIGN_OR_RETURN(const CompensationTable tab_fit, BuildCompensationTable(fitted, gait, to));
  FGC_ASSIGN_OR_RETURN(const CompensationTable tab_true, BuildCompensationTable(truth, gait, to));
  FGC_RETURN_IF_ERROR(
      util::WriteFileAtomic(Join(dir, "compensation_fitted.csv"), CompensationTableCsv(tab_fit)));
  FGC_RETURN_IF_ERROR(
      util::WriteFileAtomic(Join(dir, "compensation_true.csv"), CompensationTableCsv(tab_true)));
  std::ostringstream cmp;
  cmp << "sample,t_s,leg,stance,cmd_true_x_mm,cmd_true_y_mm,cmd_true_z_mm,cmd_fitted_x_mm,cmd_"
         "fitted_y_mm,"
         "cmd_fitted_z_mm,comp_true_z_mm,comp_fitted_z_mm,diff_mm\n";
  double worst = 0.0;
  FGC_CHECK(tab_fit.samples.size() == tab_true.samples.size(), "tables of different sizes");
  for (std::size_t s = 0; s < tab_true.samples.size(); ++s) {
    const TableSample& a = tab_true.samples[s];
    const TableSample& b = tab_fit.samples[s];
    for (std::size_t l = 0; l < a.legs.size(); ++l) {
      const TableLegEntry& ea = a.legs[l];
      const TableLegEntry& eb = b.legs[l];
      const double d = (ea.foot_cmd_m - eb.foot_cmd_m).norm() * 1e3;
      worst = std::max(worst, d);
      cmp << s << "," << util::FormatDouble(a.t_s) << "," << tab_true.leg_names[l] << ","
          << (ea.stance ? 1 : 0);
      for (const Eigen::Vector3d* v : {&ea.foot_cmd_m, &eb.foot_cmd_m})
        for (int k = 0; k < 3; ++k) cmp << "," << util::FormatDouble((*v)[k] * 1e3);
      cmp << "," << util::FormatDouble((ea.foot_cmd_m.z() - ea.foot_rigid_m.z()) * 1e3) << ","
          << util::FormatDouble((eb.foot_cmd_m.z() - eb.foot_rigid_m.z()) * 1e3) << ","
          << util::FormatDouble(d) << "\n";
    }
  }
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(Join(dir, "compensation_compare.csv"), cmp.str()));
  return worst;
}

// demo/summary.json (the keys README and the tests read).
nlohmann::json DemoSummaryJson(const DemoOptions& opt, const DemoSummary& sum, bool params_ok,
                               const VideoMeasurementDiagnostics& diag) {
  const Experiment& ex = sum.experiment;
  nlohmann::json j;
  j["parameter_errors_pct"] = sum.parameter_errors_pct;
  j["compensation_max_diff_mm"] = sum.compensation_max_diff_mm;
  j["truth_in_ci95"] = sum.truth_in_ci95;
  j["max_abs_parameter_error_pct"] = sum.max_abs_error_pct;
  j["acceptance"] = {{"parameters_within_5_pct", params_ok},
                     {"compensation_within_0_2_mm", sum.compensation_max_diff_mm <= 0.2},
                     {"passed", sum.passed}};
  nlohmann::json unident = nlohmann::json::array();
  for (const ParameterEstimate& p : sum.fit.parameters)
    if (!p.identifiable) unident.push_back(p.name);
  j["unidentifiable_parameters"] = unident;
  j["cases"] = ex.cases.size();
  j["fit"] = {
      {"converged", sum.fit.summary.converged},
      {"iterations", sum.fit.summary.iterations},
      {"time_s", sum.fit.summary.solve_time_s},
      {"rms_residual_mm", sum.fit.summary.rms_residual_mm},
      {"chi2_per_dof", sum.fit.summary.dof > 0 ? sum.fit.summary.chi2 / sum.fit.summary.dof : 0.0}};
  j["rotation_noise_deg_per_frame"] = sum.rotation_noise_deg_per_frame;
  j["fit_quality"] = {{"chi2_per_dof", sum.fit.fit_quality.chi2_per_dof},
                      {"p_value", sum.fit.fit_quality.p_value},
                      {"ok", sum.fit.fit_quality.ok}};
  j["truth_robot"] = opt.truth_robot_path;
  j["start_robot"] =
      opt.start_robot_path.empty()
          ? "truth with link k = " + std::to_string(opt.start_link_k_N_per_m) + " N/m"
          : opt.start_robot_path;
  double max_body = 0.0;
  for (double m : diag.body_motion_m) max_body = std::max(max_body, m);
  j["max_body_tag_motion_between_segments_mm"] = max_body * 1e3;
  j["video"] = {{"width", opt.width},
                {"height", opt.height},
                {"frames_per_segment", opt.video.frames_per_segment},
                {"noise_sigma", opt.video.render.noise_sigma},
                {"foot_tag_size_mm", opt.foot_tag_size_m * 1e3},
                {"file", opt.video.video_file}};
  j["stage_seconds"] = sum.stage_seconds;
  j["compensation_table"] = {
      {"gait", "ambling"},
      {"period_s", opt.gait_period_s},
      {"samples_per_phase", opt.samples_per_phase},
      {"climbing_angle_deg", opt.climbing_angle_deg},
      {"compared", "rigid commanded foot positions (foot_cmd) of every entry"}};
  return j;
}

}  // namespace

util::Expected<DemoSummary> RunDemo(const DemoOptions& opt) {
  FGC_RETURN_IF_ERROR(opt.Validate());
  using Clock = std::chrono::steady_clock;
  DemoSummary sum;
  auto log = [&](const std::string& m) {
    if (opt.log) opt.log(m);
  };
  auto stage_time = [&](const char* name, Clock::time_point t0) {
    sum.stage_seconds[name] = std::chrono::duration<double>(Clock::now() - t0).count();
  };
  FGC_RETURN_IF_ERROR(util::EnsureDirectory(opt.out_dir));
  const std::string dir = opt.out_dir;
  FGC_ASSIGN_OR_RETURN(const model::RobotModel truth, model::LoadRobot(opt.truth_robot_path));
  FGC_ASSIGN_OR_RETURN(model::RobotModel start, StartRobot(truth, opt));
  start.source_path = Join(dir, "start_robot.yaml");
  FGC_RETURN_IF_ERROR(model::SaveRobot(start, start.source_path));

  // 1. Plan from the start robot.
  auto t0 = Clock::now();
  FGC_ASSIGN_OR_RETURN(BenchRig rig, BenchRig::SideView(truth, opt.leg, opt.width, opt.height,
                                                        opt.hfov_deg, opt.foot_tag_size_m));
  JitterRig(opt, &rig);
  log("plan: selecting " + std::to_string(opt.num_cases) + " cases for leg " + opt.leg);
  FGC_ASSIGN_OR_RETURN(const ExperimentPlan plan, PlanDemo(opt, truth, start, rig));
  Experiment ex = plan.experiment;
  ex.name = "virtual bench test (demo)";
  ex.robot_path = start.source_path;
  ex.truth_robot_path = opt.truth_robot_path;
  FGC_RETURN_IF_ERROR(SaveExperiment(ex, Join(dir, "plan.yaml")));
  log("plan: " + plan.summary.BriefReport());
  stage_time("plan", t0);

  // 2-3. Simulate with the truth and render; 4. track.
  t0 = Clock::now();
  log("synth: rendering " +
      std::to_string(ex.cases.size() * 2 *
                     (opt.video.frames_per_segment + opt.video.transition_frames)) +
      " frames " + std::to_string(opt.width) + "x" + std::to_string(opt.height));
  FGC_RETURN_IF_ERROR(RenderBenchVideo(truth, rig, opt.video, dir, &ex));
  stage_time("render", t0);
  t0 = Clock::now();
  std::string brief;
  log("track: AprilTag tracking of " + opt.video.video_file);
  FGC_RETURN_IF_ERROR(TrackBenchVideo(rig, Join(dir, opt.video.video_file), Join(dir, "tracks.csv"),
                                      opt.video.progress, &brief));
  log("track: " + brief);
  stage_time("track", t0);

  // 5. Displacements from the tracks (body clamped: per-case body pose); 6. fit.
  t0 = Clock::now();
  VideoMeasurementOptions vm;
  vm.body_pose = VideoMeasurementOptions::BodyPose::kPerCase;
  vm.measure_rotation = opt.measure_rotation;
  VideoMeasurementDiagnostics diag;
  ex.source_path = Join(dir, "experiment.yaml");
  FGC_RETURN_IF_ERROR(MeasureFromTracks(vm, &ex, &diag));
  FGC_RETURN_IF_ERROR(SaveExperiment(ex, Join(dir, "experiment.yaml")));
  log("calibrate: fitting " + std::to_string(ex.cases.size()) + " cases");
  FGC_ASSIGN_OR_RETURN(sum.fit, Identify(start, ex, opt.identify, &truth));
  log("calibrate: " + sum.fit.summary.BriefReport());
  FGC_RETURN_IF_ERROR(
      model::SaveRobot(sum.fit.fitted, Join(dir, "fitted_robot.yaml"), opt.provenance));
  Experiment recorded = ex;  // the report names the file where it will be, not the staging copy
  recorded.source_path =
      Join(opt.recorded_out_dir.empty() ? dir : opt.recorded_out_dir, "experiment.yaml");
  FGC_RETURN_IF_ERROR(
      WriteReport(sum.fit, recorded, opt.identify, Join(dir, "report"), opt.provenance));
  stage_time("fit", t0);
  const bool params_ok = CheckParameters(opt, &sum);

  // 7. FGC compensation tables: fitted vs true robot.
  t0 = Clock::now();
  log("compensate: ambling tables with the fitted and the true robot");
  FGC_ASSIGN_OR_RETURN(sum.compensation_max_diff_mm,
                       CompareCompensation(opt, truth, sum.fit.fitted, dir));
  sum.compensation_compared = true;
  stage_time("compensate", t0);

  sum.passed = params_ok && sum.compensation_max_diff_mm <= 0.2;
  sum.experiment = ex;
  if (!diag.rotation_noise_rad.empty()) {
    std::vector<double> v = diag.rotation_noise_rad;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    sum.rotation_noise_deg_per_frame = v[v.size() / 2] * util::kDegPerRad;
  }
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(
      Join(dir, "summary.json"), DemoSummaryJson(opt, sum, params_ok, diag).dump(2) + "\n"));
  return sum;
}

}  // namespace fgc::calib
