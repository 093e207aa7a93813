// graspsim devices ...: the haptic devices' command line (issue 5). Filled in with haptics/.
#include <CLI/CLI.hpp>

#include "scenes/cli.hpp"

namespace graspsim::cli {
void add_devices_commands(CLI::App& app) { app.add_subcommand("devices", "haptic devices"); }
}  // namespace graspsim::cli
