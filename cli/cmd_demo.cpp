// Subcommands of the demo module (placeholder until the module lands).
#include "cli/commands.h"

namespace fgc::cli {

void RegisterDemoCommands(CLI::App& app, Context& ctx) {}

}  // namespace fgc::cli
