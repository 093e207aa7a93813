// The registry-facing functions: names, and what happens on a machine with no devices.
#include <gtest/gtest.h>

#include "haptics/hw/backends.hpp"

namespace graspsim::haptics::hw {
namespace {

TEST(HardwareBackends, ParsesStableNames) {
  EXPECT_EQ(parse_device_index("falcon:0", "falcon"), 0u);
  EXPECT_EQ(parse_device_index("falcon:12", "falcon"), 12u);
  EXPECT_EQ(parse_device_index("spacemouse:1", "spacemouse"), 1u);
  for (const char* bad : {"falcon", "falcon:", "falcon:x", "falcon:1x", "falcon0", "spacemouse:0", "falcon:-1"})
    EXPECT_THROW(parse_device_index(bad, "falcon"), std::invalid_argument) << bad;
  try {
    parse_device_index("falcon:one", "falcon");
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "device name 'falcon:one': expected 'falcon:N' with N a number, e.g. 'falcon:0'");
  }
  EXPECT_THROW(make_falcon("spacemouse:0"), std::invalid_argument);
  EXPECT_THROW(make_spacemouse("falcon:0"), std::invalid_argument);
}

TEST(HardwareBackends, FactoriesNameTheDeviceAndOpenLazily) {
  auto f = make_falcon("falcon:3");
  EXPECT_EQ(f->name(), "falcon:3");
  EXPECT_DOUBLE_EQ(f->limits().peak_force_n, 8.0);
  auto s = make_spacemouse("spacemouse:0");
  EXPECT_EQ(s->name(), "spacemouse:0");
  EXPECT_FALSE(s->limits().has_force_output);
}

// These machines have no USB (no /dev/bus/usb): enumeration is empty, opening says so.
TEST(HardwareBackends, NoHardwareMeansEmptyListsAndAClearOpenError) {
  if (!enumerate_falcons().empty() || !enumerate_spacemice().empty()) GTEST_SKIP() << "devices are connected";
  auto f = make_falcon("falcon:0");
  try {
    f->open();
    FAIL() << "open() must throw without a Falcon";
  } catch (const DeviceError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("falcon:0: ", 0), 0u) << e.what();
  }
  DeviceSample sample;
  EXPECT_EQ(f->read(sample), DeviceStatus::not_open);
  auto s = make_spacemouse("spacemouse:0");
  EXPECT_THROW(s->open(), DeviceError);
}

}  // namespace
}  // namespace graspsim::haptics::hw
