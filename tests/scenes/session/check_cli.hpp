#pragma once
// What the tests of `graspsim check`'s command line share: a scratch folder per test, whole-file
// reads and writes, the program run with an argument list.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/run_graspsim.hpp"

namespace graspsim::test::check_cli {

/// An empty folder of its own under the test's temporary folder.
inline std::string scratch(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(testing::TempDir()) / ("graspsim_check_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// graspsim with `args`, as a user runs it (no shell).
inline ProgramRun graspsim_with(std::vector<std::string> args) {
  args.insert(args.begin(), GRASPSIM_EXE);
  return run_program(args);
}

}  // namespace graspsim::test::check_cli
