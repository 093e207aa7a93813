#pragma once
// External programs (gnuplot, ffmpeg) started without a shell: posix_spawnp with an argument
// vector, so that no path or title is ever parsed as shell or program syntax.
#include <string>
#include <string_view>
#include <vector>

namespace graspsim::cli {

/// True when `program` (no '/') is an executable file in a directory of $PATH.
bool program_on_path(std::string_view program);

/// Runs argv[0] (looked up in $PATH when it has no '/') with argv[1..], standard output and
/// error inherited, `stdin_bytes` written to its standard input and then closed (the null
/// device when empty). Waits for it. Throws std::runtime_error naming the program: not found
/// (with `install_hint`, e.g. "install gnuplot-nox"), could not start, stopped reading its
/// input, exited with a non-zero status, or was killed by a signal.
void run_program(const std::vector<std::string>& argv, std::string_view stdin_bytes = {},
                 std::string_view install_hint = {});

/// A table and the gnuplot script that plots it: writes both (errors name `option`, the
/// command's flag that chose the folder), then runs `gnuplot -c SCRIPT PNG TABLE` (the paths are
/// arguments, never gnuplot syntax). Without gnuplot it says on standard error that only the
/// table was written, and returns false. Throws std::runtime_error naming the file that could
/// not be written, or the script gnuplot failed on.
bool write_and_plot(const std::string& table_path, std::string_view table, const std::string& script_path,
                    std::string_view script, const std::string& png_path, std::string_view option);

}  // namespace graspsim::cli
