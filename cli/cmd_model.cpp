// Subcommands of the model module (placeholder until the module lands).
#include "cli/commands.h"

namespace fgc::cli {

void RegisterModelCommands(CLI::App& app, Context& ctx) {}

}  // namespace fgc::cli
