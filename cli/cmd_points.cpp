// Subcommands of the markerless point tracker (placeholder until the module lands).
#include "cli/commands.h"

namespace fgc::cli {

void RegisterPointsCommands(CLI::App& app, Context& ctx) {}

}  // namespace fgc::cli
