#pragma once
// The graspsim command line: each group of subcommands lives in its own file and registers
// itself on the top-level app. A command reports a user error by throwing CliError (exit 2), a
// command that ran and failed by throwing CommandFailed (exit 1); main prints it on one line.
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace graspsim::cli {

struct CliError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The command ran but did not succeed (a check failed, a run stopped early): exit status 1.
struct CommandFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The project's data folder (the hand's synergies and meshes): $GRASPSIM_DATA_DIR where set,
/// else the source tree's data/ as built in.
std::string data_dir();

void add_hand_commands(CLI::App& app);     // cli_hand.cpp
void add_devices_commands(CLI::App& app);  // cli_devices.cpp
void add_run_commands(CLI::App& app);      // cli_run.cpp: run, check

}  // namespace graspsim::cli
