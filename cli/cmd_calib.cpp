// Subcommands of the calib module (placeholder until the module lands).
#include "cli/commands.h"

namespace fgc::cli {

void RegisterCalibCommands(CLI::App& app, Context& ctx) {}

}  // namespace fgc::cli
