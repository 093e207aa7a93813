// graspsim sweep: a scene over a grid of settings on Dask distributed. The sweep is the Python
// module's (python/graspsim/sweep_cli.py: Dask and pandas are Python libraries), so this command
// replaces the process with `python3 -m graspsim.sweep_cli ARGS...`: an argument vector, no shell,
// so no file name is ever parsed as shell syntax; the exit status and signals are Python's.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scenes/program/cli.hpp"

namespace graspsim::cli {

namespace {

// The build tree's package (build/python/graspsim) when it is there; else the interpreter finds the
// installed one (cmake --install puts it into its site-packages).
std::string module_dir() {
  if (const char* dir = std::getenv("GRASPSIM_PYTHONPATH"); dir != nullptr && *dir != '\0') return dir;
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::path(GRASPSIM_PYTHON_BUILD_DIR) / "graspsim" / "__init__.py", ec))
    return GRASPSIM_PYTHON_BUILD_DIR;
  return {};
}

}  // namespace

int exec_sweep(int argc, char** argv) {
  const char* python = GRASPSIM_PYTHON;
  if (const std::string dir = module_dir(); !dir.empty()) {
    const char* old = std::getenv("PYTHONPATH");
    const std::string path = old != nullptr && *old != '\0' ? dir + ":" + old : dir;
    ::setenv("PYTHONPATH", path.c_str(), 1);
  }
  std::vector<char*> args = {const_cast<char*>(python), const_cast<char*>("-m"), const_cast<char*>("graspsim.sweep_cli")};
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  std::fflush(stdout);
  ::execv(python, args.data());
  std::fprintf(stderr, "graspsim: error: sweep: cannot start %s: %s (install python3 with python3-distributed and "
               "python3-pandas, and build the Python module)\n", python, std::strerror(errno));
  return 2;
}

void add_sweep_command(CLI::App& app) {
  // listed in `graspsim --help`; main hands `graspsim sweep ...` to exec_sweep before CLI11 parses,
  // so that every option, --help included, is the Python command's
  app.add_subcommand("sweep", "run a scene over a grid of settings on Dask distributed: graspsim sweep SWEEP.json "
                              "[--scheduler ADDRESS] [--out DIR] [--jobs N] (see graspsim sweep --help)");
}

}  // namespace graspsim::cli
