#pragma once
// A test's own empty folder: made fresh by mkdtemp under the test's temporary directory and
// removed with everything in it when the test ends. A folder named by the process id alone is
// not enough: process ids come back (pid_max 32768 wraps within one CI run) and a folder left
// by an earlier run, or by an older binary, makes a check of "no file was written" fail or,
// worse, pass on someone else's file.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace graspsim::test {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix) {
    std::string name = (std::filesystem::path(testing::TempDir()) / (prefix + "_XXXXXX")).string();
    if (::mkdtemp(name.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + name);
    path_ = name;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }
  /// A name inside the folder that does not exist yet (an --out the program must create).
  std::string sub(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace graspsim::test
