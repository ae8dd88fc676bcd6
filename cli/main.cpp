// fgc: stiffness calibration and feedforward gravity compensation toolkit.
// Exit codes: 0 ok, 1 runtime failure (bad file, no convergence, ...), 2 bad
// command-line usage.

#include <cstdlib>
#include <iostream>

#include "cli/commands.h"
#include "model/util/status.h"

int main(int argc, char** argv) {
  // FFmpeg's own decoder chatter ("[mjpeg @ 0x..] overread 8") would precede our one-line
  // errors, which already name the file and frame; the user can still ask for it.
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);  // AV_LOG_QUIET
  CLI::App app{"fgc -- stiffness calibration and feedforward gravity compensation (FGC) for "
               "small legged climbing robots.\nSI units (m, N, rad, s) unless a flag says mm/deg."};
  app.set_version_flag("--version", FGC_VERSION);
  app.require_subcommand(1);
  fgc::cli::Context ctx;
  fgc::cli::RegisterModelCommands(app, ctx);
  fgc::cli::RegisterFgcCommands(app, ctx);
  fgc::cli::RegisterVisionCommands(app, ctx);
  fgc::cli::RegisterPointsCommands(app, ctx);
  fgc::cli::RegisterAnalysisCommands(app, ctx);
  fgc::cli::RegisterCalibCommands(app, ctx);
  fgc::cli::RegisterDemoCommands(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "fgc: error: " << e.what() << "\nRun with --help for usage.\n";
    return 2;
  } catch (const fgc::cli::UsageError& e) {
    std::cerr << "fgc: error: " << e.what() << "\nRun with --help for usage.\n";
    return 2;
  }
  if (!ctx.run) {
    std::cerr << "fgc: error: no command given\n";
    return 2;
  }
  try {
    return ctx.run();
  } catch (const fgc::cli::UsageError& e) {
    std::cerr << "fgc: error: " << e.what() << "\nRun with --help for usage.\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fgc: error: " << e.what() << "\n";
    return 1;
  }
}
