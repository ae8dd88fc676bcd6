#pragma once
// Registration of the `fgc` subcommands. Each module's file adds its
// subcommands to the app and, from the chosen subcommand's callback, stores
// the work to do in Context::run. main() parses, then calls run().

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

namespace fgc::cli {

struct Context {
  std::function<int()> run;  // set by the selected subcommand
};

// Bad flag *values* found after CLI11 parsing (e.g. "--target 1,2"): exit code 2
// like CLI11's own parse errors. The message must name the flag.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void RegisterModelCommands(CLI::App& app, Context& ctx);  // leg-solve, sag
void RegisterFgcCommands(CLI::App& app, Context& ctx);    // distribute, compensate, simulate, sweep
void RegisterVisionCommands(CLI::App& app, Context& ctx);  // track, calibrate-camera, synth, scale
void RegisterPointsCommands(CLI::App& app, Context& ctx);  // track-points (markerless)
void RegisterAnalysisCommands(CLI::App& app, Context& ctx);  // analyse ...
void RegisterCalibCommands(CLI::App& app, Context& ctx);     // calibrate, plan-experiment
void RegisterDemoCommands(CLI::App& app, Context& ctx);      // demo, bench
void RegisterTagCommands(CLI::App& app, Context& ctx);       // tag-sheet
void RegisterSegmentCommands(CLI::App& app, Context& ctx);   // find-segments
void RegisterWalkCommands(CLI::App& app, Context& ctx);      // calibrate-walk, validate
// Every subcommand above, in --help order (main() and the demo's in-process steps).
void RegisterAllCommands(CLI::App& app, Context& ctx);

// The one error line of a failed command, "fgc: error: <what>" (terminal-safe) and, for a bad
// command line, "Run with --help for usage."; returns the exit code, 2 (usage) or 1.
int PrintError(const std::string& what, bool usage);
// An empty value (`--out ""`, `--robot "$UNSET"`) is never what was meant: a UsageError naming
// the flag, before anything runs.
void RejectEmptyValues(const CLI::App& app);

}  // namespace fgc::cli
