// graspsim hand ...: the avatar's command line (issue 2). Filled in with avatar/.
#include <CLI/CLI.hpp>

#include "scenes/cli.hpp"

namespace graspsim::cli {
void add_hand_commands(CLI::App& app) { app.add_subcommand("hand", "the synergy-driven hand")->require_subcommand(1); }
}  // namespace graspsim::cli
