// Subcommands of the analysis module (placeholder until the module lands).
#include "cli/commands.h"

namespace fgc::cli {

void RegisterAnalysisCommands(CLI::App& app, Context& ctx) {}

}  // namespace fgc::cli
