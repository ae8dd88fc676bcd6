// `fgc demo`: the end-to-end check with ground truth (virtual bench test of
// EF-I -> synthetic video -> AprilTag tracking -> stiffness fit -> FGC tables
// of the fitted vs the true robot). See docs/calibration.md.
#include <iostream>
#include <memory>

#include "calib/demo.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "model/util/status.h"

namespace fgc::cli {
namespace {

struct DemoArgs {
  std::string out = "demo", robot;
  int cases = 24, frames = 6, width = 1280, height = 720, seed = 1, supersample = 3;
  double noise = 2.0, mass_kg = 0.1;
  std::string video = "bench.avi";
};

int RunDemoCommand(const DemoArgs& a) {
  if (a.cases < 6) throw UsageError("--cases: expected >= 6 (six link parameters)");
  if (a.frames < 3) throw UsageError("--frames: expected >= 3 frames per segment");
  if (a.width < 320 || a.height < 240)
    throw UsageError("--width/--height: expected at least 320x240 px");
  if (!(a.noise >= 0)) throw UsageError("--noise: expected >= 0 grey levels");
  if (!(a.mass_kg > 0)) throw UsageError("--mass-kg: expected > 0 kg");
  if (a.supersample < 1) throw UsageError("--supersample: expected >= 1");
  calib::DemoOptions opt;
  opt.truth_robot_path = a.robot.empty() ? DefaultRobotPath() : a.robot;
  opt.out_dir = a.out;
  opt.num_cases = a.cases;
  opt.mass_kg = a.mass_kg;
  opt.width = a.width;
  opt.height = a.height;
  opt.video.frames_per_segment = a.frames;
  opt.video.render.noise_sigma = a.noise;
  opt.video.render.seed = static_cast<uint64_t>(a.seed);
  opt.video.render.supersample = a.supersample;
  opt.video.video_file = a.video;
  opt.log = [](const std::string& m) { std::cerr << "demo: " << m << std::endl; };
  calib::DemoSummary s = util::ValueOrThrow(calib::RunDemo(opt));
  RunPython(ScriptsDir() + "/plots/calib_fit.py",
            {a.out + "/report/cases.csv", a.out + "/report/report.json",
             a.out + "/report/measured_vs_predicted.png"});
  RunPython(ScriptsDir() + "/plots/calib_compensation.py",
            {a.out + "/compensation_compare.csv", a.out + "/summary.json",
             a.out + "/compensation_compare.png"});
  std::cout << "demo: " << s.fit.summary.BriefReport() << "\n";
  for (const auto& [name, e] : s.parameter_errors_pct)
    std::cout << "  " << name << ": error " << e << " %"
              << (s.truth_in_ci95.at(name) ? "" : "  (truth outside 95% CI)") << "\n";
  for (const calib::ParameterEstimate& p : s.fit.parameters)
    if (!p.identifiable)
      std::cout << "  " << p.name << ": not identifiable (held at " << p.value << " " << p.unit
                << ")\n";
  std::cout << "  compensation max diff (fitted vs true table): " << s.compensation_max_diff_mm
            << " mm\n";
  std::cout << "demo: " << (s.passed ? "PASSED" : "FAILED")
            << " (identifiable parameters within 5 %, compensation within 0.2 mm); report in "
            << a.out << "/summary.json\n";
  return s.passed ? 0 : 1;
}

}  // namespace

void RegisterDemoCommands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* d = app.add_subcommand(
      "demo",
      "End-to-end check with ground truth: plan a bench test of EF-I, simulate it with the true "
      "stiffness, render it as a synthetic tag video (noise, MJPG compression), track it, fit the "
      "stiffness, and compare the FGC compensation table of the fitted robot with the true one. "
      "Writes DIR/summary.json (parameter_errors_pct, compensation_max_diff_mm), figures, tables, "
      "fitted YAML. Exit 0 when the acceptance holds.");
  d->add_option("--out", a->out, "Output folder (default demo)");
  d->add_option("--robot", a->robot,
                "Robot with the TRUE stiffness (default data/robots/ef1.yaml)");
  d->add_option("--cases", a->cases, "Bench cases to plan and film (default 24)");
  d->add_option("--frames", a->frames,
                "Frames per steady segment, unloaded and loaded (default 6)");
  d->add_option("--width", a->width, "Video width, px (default 1280)");
  d->add_option("--height", a->height, "Video height, px (default 720)");
  d->add_option("--noise", a->noise, "Sensor noise sigma, grey levels (default 2)");
  d->add_option("--supersample", a->supersample, "Render supersampling per axis (default 3)");
  d->add_option("--mass-kg", a->mass_kg, "Hung mass per case, kg (default 0.1)");
  d->add_option("--seed", a->seed, "Noise seed (default 1)");
  d->add_option("--video", a->video,
                "Video file name in DIR; extension picks the codec (default bench.avi = MJPG)");
  d->callback([a, &ctx] { ctx.run = [a] { return RunDemoCommand(*a); }; });
}

}  // namespace fgc::cli
