// Subcommands of the vision module (placeholder until the module lands).
#include "cli/commands.h"

namespace fgc::cli {

void RegisterVisionCommands(CLI::App& app, Context& ctx) {}

}  // namespace fgc::cli
