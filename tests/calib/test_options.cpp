// Every Options struct of the toolkit validates itself (issue 15 item 5): the defaults pass, and
// one broken field per row fails with "<field>: expected <rule>, got <value>" naming that field.
// Then each solver is checked to call Validate() first: the broken options come back as its error
// (or, for constructors, as a programmer-error exception) before any work.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "fgc/analysis/attitude.h"
#include "fgc/analysis/displacement.h"
#include "fgc/analysis/phase_attitude.h"
#include "fgc/analysis/track.h"
#include "fgc/box_qp.h"
#include "fgc/calib/demo.h"
#include "fgc/calib/identify.h"
#include "fgc/calib/plan.h"
#include "fgc/calib/segments.h"
#include "fgc/calib/video_measurement.h"
#include "fgc/calib/walk_fit.h"
#include "fgc/compensation_table.h"
#include "fgc/compensator.h"
#include "fgc/force_distribution.h"
#include "fgc/gait.h"
#include "fgc/model/leg_ik.h"
#include "fgc/model/leg_statics.h"
#include "fgc/model/robot_model.h"
#include "fgc/model/robot_sag.h"
#include "fgc/simulate.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/vision/apriltag_detector.h"
#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/calibration.h"
#include "fgc/vision/point_overlay.h"
#include "fgc/vision/point_synth.h"
#include "fgc/vision/point_tracker.h"
#include "fgc/vision/synth.h"
#include "fgc/vision/tag_groups.h"
#include "fgc/vision/tag_sheet.h"
#include "fgc/vision/video_source.h"

namespace fgc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct OptionsCase {
  std::string name;
  std::function<util::Status()> defaults;  // Validate() of default options
  std::function<util::Status()> broken;    // Validate() with one field broken
  std::string message;                     // expected start of the error message
};

// Default-constructs T, applies `mutate`, returns its Validate().
template <typename T>
std::function<util::Status()> With(std::function<void(T&)> mutate) {
  return [mutate] {
    T o;
    mutate(o);
    return o.Validate();
  };
}
template <typename T>
std::function<util::Status()> Defaults() {
  return [] { return T().Validate(); };
}
template <typename T>
OptionsCase Case(std::string name, std::function<void(T&)> mutate, std::string message) {
  return {std::move(name), Defaults<T>(), With<T>(std::move(mutate)), std::move(message)};
}

void PrintTo(const OptionsCase& c, std::ostream* os) { *os << c.name; }

class OptionsValidate : public ::testing::TestWithParam<OptionsCase> {};

TEST_P(OptionsValidate, DefaultsPassBrokenFieldIsNamed) {
  const OptionsCase& c = GetParam();
  const util::Status ok = c.defaults();
  EXPECT_TRUE(ok.ok()) << ok.message();
  const util::Status bad = c.broken();
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.code(), util::StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.message().rfind(c.message, 0), 0u)
      << "message: " << bad.message() << "\nexpected to start with: " << c.message;
  EXPECT_NE(bad.message().find(", got "), std::string::npos) << bad.message();
}

std::vector<OptionsCase> AllCases() {
  using calib::BenchVideoOptions;
  using calib::DemoOptions;
  using calib::IdentifyOptions;
  using calib::PlanOptions;
  using calib::SegmentOptions;
  using calib::SyntheticWalkOptions;
  using calib::VideoMeasurementOptions;
  using calib::WalkFitOptions;
  using calib::WalkModelOptions;
  return {
      // model/
      Case<model::IkOptions>(
          "Ik", [](auto& o) { o.tolerance_m = 0; },
          "tolerance_m: expected a finite value > 0 m, got 0"),
      Case<model::LegStaticsOptions>(
          "LegStatics", [](auto& o) { o.max_deflection_ratio = kNaN; },
          "max_deflection_ratio: expected a value > 0 (inf = off), got nan"),
      Case<model::SagOptions>(
          "Sag", [](auto& o) { o.max_iterations = 0; },
          "max_iterations: expected an integer >= 1, got 0"),
      Case<util::CsvReadOptions>(
          "CsvRead", [](auto& o) { o.delimiter = '"'; }, "delimiter: expected a separator"),
      // fgc/
      Case<BoxQpOptions>(
          "BoxQp", [](auto& o) { o.pivot_tolerance = -1e-14; },
          "pivot_tolerance: expected a finite value > 0, got -1e-14"),
      Case<ForceDistributionOptions>(
          "ForceDistribution", [](auto& o) { o.alpha = -0.5; },
          "alpha: expected a finite value >= 0, got -0.5"),
      Case<ForceDistributionOptions>(
          "ForceDistributionBounds", [](auto& o) { o.lower_N.y() = 6.0; },
          "lower_N, upper_N: expected finite bounds"),
      Case<ForceDistributionOptions>(
          "ForceDistributionNestedQp", [](auto& o) { o.qp.max_iterations = -3; },
          "qp.max_iterations: expected an integer >= 1, got -3"),
      Case<CompensatorOptions>(
          "Compensator", [](auto& o) { o.statics.tolerance_N = kInf; },
          "statics.tolerance_N: expected a finite value > 0 N, got inf"),
      Case<CompensationTableOptions>(
          "CompensationTable", [](auto& o) { o.samples_per_phase = 0; },
          "samples_per_phase: expected an integer >= 1, got 0"),
      Case<CompensationTableOptions>(
          "CompensationTableNested", [](auto& o) { o.compensator.forces.payload_kg = -1; },
          "compensator.forces.payload_kg: expected a finite value >= 0 kg, got -1"),
      Case<GaitOptions>(
          "Gait", [](auto& o) { o.duty_factor = 1.0; },
          "duty_factor: expected a stance fraction < 1"),
      Case<SimulationOptions>(
          "Simulation", [](auto& o) { o.tick_s = 0; },
          "tick_s: expected a finite value > 0 s, got 0"),
      Case<SweepOptions>(
          "Sweep", [](auto& o) { o.dm_max_m = -0.05; }, "dm_min_m, dm_max_m: expected dm_min_m"),
      Case<analysis::AttitudeOptions>(
          "Attitude", [](auto& o) { o.period_max_s = 5.0; },
          "period_max_s: expected a finite period"),
      Case<analysis::DisplacementOptions>(
          "Displacement", [](auto& o) { o.spread_high_percent = 101; },
          "spread_high_percent: expected a value in [0, 100] %, got 101"),
      Case<analysis::PhaseFoldOptions>(
          "PhaseFold", [](auto& o) { o.bins = 3; },
          "bins: expected an integer in [4, 100000], got 3"),
      Case<analysis::TrackReadOptions>(
          "TrackRead", [](auto& o) { o.m_per_px = 0; }, "m_per_px: expected a finite value > 0"),
      // vision/
      Case<vision::AprilTagDetectorOptions>(
          "AprilTagDetector", [](auto& o) { o.quad_decimate = 0.5; },
          "quad_decimate: expected a value in [1, 64], got 0.5"),
      Case<vision::AprilTagDetectorOptions>(
          "AprilTagDetectorFamily", [](auto& o) { o.family = "tag99x"; },
          "family: expected a supported tag family, got 'tag99x'"),
      Case<vision::TagTrackerOptions>(
          "TagTracker", [](auto& o) { o.detector.threads = 0; },
          "detector.threads: expected an integer in [1, 256], got 0"),
      Case<vision::PointTrackerOptions>(
          "PointTracker", [](auto& o) { o.lk_window_px = 20; },
          "lk_window_px: expected an odd integer >= 5, got 20"),
      Case<vision::CameraCalibrationOptions>(
          "CameraCalibration", [](auto& o) { o.frame_step = 0; },
          "frame_step: expected an integer >= 1, got 0"),
      Case<vision::PointOverlayOptions>(
          "PointOverlay", [](auto& o) { o.thickness_px = 0; },
          "thickness_px: expected an integer in [1, 100], got 0"),
      Case<vision::TexturedTargetOptions>(
          "TexturedTarget", [](auto& o) { o.period_x_frames = 0; },
          "period_x_frames: expected a finite value > 0 frames, got 0"),
      Case<vision::SynthRenderOptions>(
          "SynthRender", [](auto& o) { o.supersample = 17; },
          "supersample: expected an integer in [1, 16], got 17"),
      Case<vision::SynthVideoOptions>(
          "SynthVideo", [](auto& o) { o.codec = "H264x"; },
          "codec: expected a FourCC of 4 characters"),
      Case<vision::TagGroupOptions>(
          "TagGroup", [](auto& o) { o.min_tags = 0; }, "min_tags: expected an integer >= 1, got 0"),
      Case<vision::TagSheetOptions>(
          "TagSheet", [](auto& o) { o.ruler_m = 0.3; }, "ruler_m: expected a ruler that fits"),
      Case<vision::VideoSourceOptions>(
          "VideoSource", [](auto& o) { o.last_frame = -2; },
          "last_frame: expected -1 (to the end) or a frame >= first_frame 0, got -2"),
      // calib/
      Case<IdentifyOptions>(
          "Identify", [](auto& o) { o.loss_scale_mm = 0; },
          "loss_scale_mm: expected a finite value > 0 mm, got 0"),
      Case<PlanOptions>(
          "Plan", [](auto& o) { o.directions = {Eigen::Vector3d::Zero()}; },
          "directions: expected non-zero finite directions, got (0, 0, 0)"),
      // The foot tag is required (no default): both sides set it.
      {"Segment", With<SegmentOptions>([](auto& o) { o.foot_tag_id = 3; }),
       With<SegmentOptions>([](auto& o) { o.foot_tag_id = 3, o.still_px = -0.3; }),
       "still_px: expected a finite value > 0 px, got -0.3"},
      Case<VideoMeasurementOptions>(
          "VideoMeasurement", [](auto& o) { o.outlier_sigmas = -1; },
          "outlier_sigmas: expected a finite value >= 0"),
      Case<WalkModelOptions>(
          "WalkModel", [](auto& o) { o.max_knot_spacing_s = 0; },
          "max_knot_spacing_s: expected a finite value > 0 s, got 0"),
      Case<WalkFitOptions>(
          "WalkFit", [](auto& o) { o.fd_log_step = 0.5; },
          "fd_log_step: expected a step in (0, 0.5), got 0.5"),
      Case<SyntheticWalkOptions>(
          "SyntheticWalk", [](auto& o) { o.rest_s = 0.5; }, "rest_s: expected a rest > 0.6 s"),
      Case<BenchVideoOptions>(
          "BenchVideo", [](auto& o) { o.render.noise_sigma = -2; },
          "render.noise_sigma: expected a finite value >= 0 grey levels, got -2"),
      Case<DemoOptions>(
          "Demo", [](auto& o) { o.identify.max_iterations = 0; },
          "identify.max_iterations: expected an integer >= 1, got 0"),
  };
}

INSTANTIATE_TEST_SUITE_P(AllOptions, OptionsValidate, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<OptionsCase>& p) {
                           return p.param.name;
                         });

// SegmentOptions has a required field: its default fails, naming it.
TEST(OptionsValidate, SegmentFootTagIsRequired) {
  const util::Status s = calib::SegmentOptions().Validate();
  EXPECT_EQ(s.message(), "foot_tag_id: expected the foot tag id (required, >= 0), got -1");
}

TEST(OptionsCheck, FormatNumberRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, 1e-14, -2.5e300, 490.0 / 1733.0}) {
    EXPECT_EQ(std::strtod(util::FormatNumber(v).c_str(), nullptr), v) << v;
  }
  EXPECT_EQ(util::FormatNumber(0.05), "0.05");
  EXPECT_EQ(util::FormatNumber(-kInf), "-inf");
}

TEST(OptionsCheck, FirstFailureWins) {
  const util::Status s =
      util::OptionsCheck().Positive("a", -1).Positive("b", -2).AtLeast("c", 0, 1).status();
  EXPECT_EQ(s.message(), "a: expected a finite value > 0, got -1");
}

// ---- every solver validates first -------------------------------------------------------------

model::RobotModel Ef1() {
  auto r = model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml");
  EXPECT_TRUE(r.ok()) << r.status().message();
  return std::move(r).value();
}

void ExpectNames(const util::Status& s, const std::string& field) {
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), util::StatusCode::kInvalidArgument) << s.message();
  EXPECT_NE(s.message().find(field + ": expected"), std::string::npos) << s.message();
}

TEST(SolversValidateFirst, ModelAndFgc) {
  const model::RobotModel robot = Ef1();
  model::IkOptions ik;
  ik.max_iterations = 0;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.legs[0].num_joints());
  ExpectNames(model::SolveRigidIk(robot.legs[0], Eigen::Vector3d(0.1, 0.1, -0.05), ik, &q, nullptr),
              "max_iterations");

  model::SagOptions sag;
  sag.tolerance = -1;
  ExpectNames(model::SolveSag(robot, model::SagProblem{}, sag).status(), "tolerance");

  GaitOptions go;
  go.period_s = kNaN;
  ExpectNames(Gait::Create(go, {"LF"}, {Eigen::Vector3d::Zero()}).status(), "period_s");

  std::vector<std::string> names;
  for (const auto& leg : robot.legs) names.push_back(leg.name);
  auto gait = Gait::Create(GaitOptions{}, names, NominalFeet(robot));
  ASSERT_TRUE(gait.ok()) << gait.status().message();
  CompensationTableOptions to;
  to.compensator.ik.tolerance_m = 0;
  ExpectNames(BuildCompensationTable(robot, *gait, to).status(), "compensator.ik.tolerance_m");
  SimulationOptions so;
  so.table.samples_per_phase = 0;
  ExpectNames(SimulateGait(robot, *gait, so).status(), "table.samples_per_phase");
  SweepOptions sw;
  sw.num_points = 1;
  ExpectNames(SweepCompensation(robot, sw).status(), "num_points");

  // Constructors: invalid options are a programmer error (the CLI validates flags first).
  BoxQpOptions qp;
  qp.dual_tolerance = 0;
  EXPECT_THROW(BoxQpSolver{qp}, std::logic_error);
  model::LegStaticsOptions lo;
  lo.max_iterations = 0;
  EXPECT_THROW(model::LegStaticsSolver(robot, 0, lo), std::logic_error);
  CompensatorOptions co;
  co.forces.wrench_tolerance = 0;
  EXPECT_THROW(OnlineCompensator(robot, co), std::logic_error);
}

TEST(SolversValidateFirst, VisionAndAnalysis) {
  util::CsvReadOptions ro;
  ro.delimiter = '\n';
  ExpectNames(util::CsvReader::FromString("a,b\n1,2\n", "mem.csv", ro).status(), "delimiter");

  analysis::TrackReadOptions tr;
  tr.point = 0;
  ExpectNames(analysis::ParseTrackText("frame,time_s\n", "mem.csv", tr).status(), "point");

  vision::VideoSourceOptions vo;
  vo.first_frame = -1;
  ExpectNames(vision::VideoSource::Open("/nonexistent.avi", vo).status(), "first_frame");

  vision::TagSheetOptions so;
  so.page_width_m = 0;
  ExpectNames(vision::LayoutTagSheet("tag36h11", {{0, 0.02}}, so).status(), "page_width_m");

  vision::CameraCalibrationOptions co;
  co.min_points_per_view = 3;
  ExpectNames(vision::CalibrateFromViews({}, {}, {}, cv::Size(640, 480), co).status(),
              "min_points_per_view");

  vision::TagGroupOptions go;
  go.layout_frames = -1;
  ExpectNames(
      vision::ComputeGroupPoses({}, vision::CameraModel{}, vision::TagTrackerOptions{}, {}, go)
          .status(),
      "layout_frames");

  vision::AprilTagDetectorOptions d;
  d.max_bits_corrected = 4;
  EXPECT_THROW(vision::AprilTagDetector{d}, std::logic_error);
  vision::TexturedTargetOptions t;
  t.target_side_px = 1000;
  EXPECT_THROW(vision::TexturedTargetClip{t}, std::logic_error);

  analysis::PhaseFoldOptions pf;
  pf.prior_dof = -1;
  EXPECT_FALSE(pf.Validate().ok());
}

TEST(SolversValidateFirst, Calib) {
  calib::SegmentOptions so;
  ExpectNames(calib::FindSteadySegments({}, so).status(), "foot_tag_id");

  calib::VideoMeasurementOptions vm;
  vm.min_frames = 0;
  calib::Experiment ex;
  ExpectNames(calib::MeasureFromTracks(vm, &ex, nullptr), "min_frames");

  calib::DemoOptions demo;
  demo.hfov_deg = 180;
  ExpectNames(calib::RunDemo(demo).status(), "hfov_deg");

  calib::PlanOptions plan;
  plan.num_cases = 0;
  ExpectNames(calib::PlanExperiment(Ef1(), plan).status(), "num_cases");
}

}  // namespace
}  // namespace fgc
