// Subcommands of the fgc module (placeholder until the module lands).
#include "cli/commands.h"

namespace fgc::cli {

void RegisterFgcCommands(CLI::App& app, Context& ctx) {}

}  // namespace fgc::cli
