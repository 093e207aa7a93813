#pragma once
// The graspsim command line: each group of subcommands lives in its own file and registers
// itself on the top-level app. A command reports a user error by throwing CliError; main
// prints it on one line and exits non-zero.
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace graspsim::cli {

struct CliError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void add_hand_commands(CLI::App& app);     // cli_hand.cpp
void add_devices_commands(CLI::App& app);  // cli_devices.cpp

}  // namespace graspsim::cli
