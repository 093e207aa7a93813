#pragma once
// Prints a measured value next to the test's verdict ("[ measured ] name = value"), and
// records it in the XML report, so the numbers behind each acceptance item can be read off.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace graspsim::sim {

inline void print_measured(const std::string& name, double value) {
  std::printf("[ measured ] %s = %.6g\n", name.c_str(), value);
  testing::Test::RecordProperty(name, std::to_string(value));
}

}  // namespace graspsim::sim
