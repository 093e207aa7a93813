#pragma once
// The graspsim command line: each group of subcommands lives in its own file and registers
// itself on the top-level app. A command reports a user error by throwing CliError (exit 2), a
// command that ran and failed by throwing CommandFailed (exit 1); main prints it on one line.
#include <stdexcept>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
class Validator;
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

/// `text` as one printable line: control characters written as \n, \t, \r or \xNN (a label or
/// file name with a newline cannot forge a line of output), and past `max_bytes` cut, saying how
/// much was left out (an error must not echo a 16 MB data URI).
std::string printable(std::string_view text, std::size_t max_bytes = 4096);

/// Refuses an empty value: `--record ""` is a mistake (an unset variable in a script), not
/// "not given", and must not quietly mean the default.
CLI::Validator non_empty();

/// --allow-outside-paths on `command` (run, check, bench): the files a scene names may be
/// absolute or outside its folder (scenes/README.md, "Files a scene names").
void add_allow_outside_paths(CLI::App& command, bool& allow);

/// A file the command line names, by the option that names it ("--record", "the scene").
struct NamedPath {
  std::string option;
  std::string path;
};
/// Throws CliError, before anything is written, when an output is one of the inputs: the same
/// file by any spelling, hard link or symbolic link (`--record scene.json` erased the scene).
void refuse_outputs_onto_inputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

void add_hand_commands(CLI::App& app);     // cli_hand.cpp
void add_devices_commands(CLI::App& app);  // cli_devices.cpp
void add_run_commands(CLI::App& app);      // cli_run.cpp: run
void add_check_command(CLI::App& app);     // cli_check.cpp: check
void add_sweep_command(CLI::App& app);     // cli_sweep.cpp: sweep (listed; main hands it to exec_sweep)
/// Replaces the process with `python3 -m graspsim.sweep_cli` and the words after `sweep`; returns
/// (exit status 2) only when the interpreter cannot be started.
int exec_sweep(int argc, char** argv);

}  // namespace graspsim::cli
