// fgc: stiffness calibration and feedforward gravity compensation toolkit.
// Exit codes: 0 ok, 1 runtime failure (bad file, no convergence, ...), 2 bad
// command-line usage.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/util/heap_tuning.h"
#include "fgc/util/status.h"
#include "fgc/util/version.h"

namespace {

// Examples shown under each subcommand's --help. They run as written from the
// repository root, in this order (later ones use earlier outputs; `<...>` marks
// a file of your own); tests/cli/test_help_examples.cpp runs every one of them.
const std::vector<std::pair<std::string, std::vector<std::string>>>& Examples() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> kExamples = {
      {"leg-solve",
       {"fgc leg-solve --leg RF --target 0.115,-0.090,-0.030 --force 0,0,-2.3608 --json"}},
      {"sag", {"fgc sag --nominal --stance RF,LH,RH --json"}},
      {"import-urdf",
       {"fgc import-urdf data/robots/ef1.urdf --stiffness data/robots/ef1_urdf_side.yaml --out "
        "ef1_from_urdf.yaml"}},
      {"distribute", {"fgc distribute --stance RF,LH,RH --nominal --json"}},
      {"compensate",
       {"fgc compensate --gait ambling --period 8 --format c-header --out fgc_table.h",
        "fgc compensate --gait trot --period 4 --samples-per-phase 2 --out fgc_table.csv"}},
      {"simulate", {"fgc simulate --gait ambling --period 8 --out simulate"}},
      {"sweep", {"fgc sweep --s-values 1,100,500 --out sweep"}},
      {"tag-sheet",
       {"fgc tag-sheet --ids 0,1,10 --tag-size-mm 20 --tag-size 10=12 --out tags.svg --png "
        "tags.png",
        "fgc tag-sheet --grid 6x6 --tag-size-mm 24 --out board.svg --board-out board.yaml"}},
      {"synth",
       {"fgc synth --scene data/scenes/two_tags.yaml --out clip.mp4",
        "fgc synth --scene data/scenes/board_views.yaml --out board_views.mkv"}},
      {"track", {"fgc track clip.mp4 --tag-size-mm 30 --out tracks.csv --plot tracks.png"}},
      {"scale", {"fgc scale clip.mp4 --tag-id 0 --tag-size-mm 30 --tracks-out planar.csv"}},
      {"calibrate-camera",
       {"fgc calibrate-camera board_views.mkv --board data/scenes/board_6x6_24mm.yaml --out "
        "camera.yaml"}},
      {"track-points",
       {"fgc track-points data/samples/video/ef1_fgc_underside.mp4 --seed 72:366:178 --out "
        "xypts.csv --plot xypts.png"}},
      {"analyse",
       {"fgc analyse attitude --fgc data/samples/imu/XYZ_forwardNew_2.csv --no-fgc "
        "data/samples/imu/XYZ_no_1.csv --out attitude",
        "fgc analyse track --fgc data/samples/dltdv/data_10xypts.csv --no-fgc "
        "data/samples/dltdv/data_03_1xypts.csv --fps 60 --out track",
        "fgc analyse trials --manifest data/samples/trials.yaml --out trials"}},
      {"plan-experiment", {"fgc plan-experiment --leg LF --cases 12 --out plan.yaml"}},
      {"calibrate",
       {"fgc calibrate --experiment data/experiments/ef1_lf_bench_virtual.yaml --out fitted.yaml "
        "--report report"}},
      {"calibrate-walk",
       {"fgc calibrate-walk --imu data/samples/imu/XYZ_no_1.csv --no-fgc --gait ambling --period "
        "8.04 --fit-mount-yaw --out walk_fitted.yaml --report walk_report"}},
      {"validate",
       {"fgc validate --robot walk_fitted.yaml --table-robot data/robots/ef1.yaml --imu "
        "data/samples/imu/XYZ_forwardNew_2.csv --fgc --period 8.04 --walk-report "
        "walk_report/report.json --json"}},
      {"demo", {"fgc demo --out demo"}},
      {"find-segments",
       {"fgc find-segments --experiment demo/plan.yaml --tracks demo/tracks.csv --foot-tag 10 "
        "--body-tags 0,1 --foot-tag-size-mm 12 --body-tag-size-mm 20 --body-rpy-deg -90,0,155 "
        "--camera demo/camera.yaml --out experiment.yaml --plot segments.png"}},
  };
  return kExamples;
}

void AddHelpFooters(CLI::App& app) {
  for (const auto& [name, lines] : Examples()) {
    std::string text =
        "\nExample" + std::string(lines.size() > 1 ? "s" : "") + " (from the repository root):\n";
    for (const std::string& l : lines) text += "  " + l + "\n";
    CLI::App* sub = app.get_subcommand(name);
    sub->footer(text);
    // Nested subcommands (analyse attitude|track|trials) show their own lines.
    for (CLI::App* nested : sub->get_subcommands({})) {
      const std::string prefix = "fgc " + name + " " + nested->get_name() + " ";
      std::string own;
      for (const std::string& l : lines)
        if (l.rfind(prefix, 0) == 0) own += "  " + l + "\n";
      if (!own.empty()) nested->footer("\nExample (from the repository root):\n" + own);
    }
  }
  app.footer(
      "\nStart with `fgc demo --out demo` (the whole chain on bundled data, ~20 s).\n"
      "Your own robot, step by step (docs/tutorial.md): describe it (robot YAML, "
      "docs/robot-format.md) -> tag-sheet -> calibrate-camera -> plan-experiment -> film the "
      "load test -> track -> find-segments -> calibrate -> compensate --format c-header / "
      "simulate.\n"
      "Every subcommand: fgc <subcommand> --help (flags with units, defaults, an example).\n"
      "Exit codes: 0 ok; 1 bad input or failed run, including a figure that could not be made "
      "(the message names the file, line, frame or key and what was expected; no "
      "complete-looking output is left); 2 bad command line; 130 / 143 interrupted by SIGINT "
      "(Ctrl-C) / SIGTERM (unfinished outputs removed).\n"
      "Bundled data: $FGC_DATA_DIR, default share/fgc beside the program (../share/fgc; in the "
      "build tree build/share/fgc, links to data/ and scripts/plots/).");
}

// --verbose: what ran, on which inputs (SHA-256, as the reports record them) and how long it took.
void ReportRun(const CLI::App& app, double seconds, int code) {
  if (fgc::cli::CurrentOutputLevel() != fgc::cli::OutputLevel::kVerbose) return;
  std::string command = "fgc";
  for (const CLI::App* a = &app; !a->get_subcommands().empty();) {
    a = a->get_subcommands().front();
    command += " " + a->get_name();
  }
  std::ostream& out = fgc::cli::Verbose();
  for (const fgc::util::InputRecord& in : fgc::cli::RunProvenance().inputs)
    out << command << ": input " << in.path << " sha256 " << in.sha256 << " (" << in.size_bytes
        << " bytes)\n";
  char took[64];
  std::snprintf(took, sizeof took, "%.3f", seconds);
  out << command << ": exit " << code << " after " << took << " s (fgc " << fgc::util::ToolVersion()
      << ", git " << fgc::util::GitRevision() << ")\n";
}

}  // namespace

using fgc::cli::PrintError;
using fgc::cli::RejectEmptyValues;

int main(int argc, char** argv) {
  // Every line on stderr (errors, warnings, reports quoting file contents) is terminal-safe.
  const fgc::cli::TerminalSafeStderr safe_stderr;
  // Ctrl-C / SIGTERM: stop a running child, remove unfinished outputs, exit 130 / 143.
  fgc::cli::InstallInterruptHandling();
  // FFmpeg's own decoder chatter ("[mjpeg @ 0x..] overread 8") would precede our one-line
  // errors, which already name the file and frame; the user can still ask for it.
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);  // AV_LOG_QUIET
  CLI::App app{
      "fgc -- stiffness calibration and feedforward gravity compensation (FGC) for "
      "small legged climbing robots.\nSI units (m, N, rad, s) unless a flag says mm/deg."};
  app.set_version_flag(
      "--version", "fgc " + fgc::util::ToolVersion() + " (git " + fgc::util::GitRevision() + ")");
  fgc::cli::RecordCommandLine(argc, argv);
  fgc::util::RetainFreedHeapMemory();  // tracking: no page faults per detection
  app.require_subcommand(1);
  fgc::cli::Context ctx;
  fgc::cli::RegisterAllCommands(app, ctx);
  fgc::cli::AddOutputLevelFlags(app);  // --quiet / --verbose on every (nested) subcommand
  AddHelpFooters(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return PrintError(e.what(), /*usage=*/true);
  } catch (const fgc::cli::UsageError& e) {
    return PrintError(e.what(), /*usage=*/true);
  }
  if (!ctx.run) {
    std::cerr << "fgc: error: no command given\n";
    return 2;
  }
  try {
    RejectEmptyValues(app);
    const auto start = std::chrono::steady_clock::now();
    const int code = ctx.run();
    ReportRun(app, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              code);
    return code;
  } catch (const fgc::cli::Interrupted& e) {  // a child got the signal (staged outputs removed)
    if (!fgc::cli::ClaimInterruptReport()) fgc::cli::AwaitInterruptExit();
    std::cerr << "fgc: " << e.what() << "; unfinished outputs removed\n";
    return 128 + e.signal();
  } catch (const fgc::cli::UsageError& e) {
    return PrintError(e.what(), /*usage=*/true);
  } catch (const std::exception& e) {
    return PrintError(e.what(), /*usage=*/false);
  }
}
