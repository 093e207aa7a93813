// End to end through umockdev (layer 3): the Falcon backend over the real libusb transport
// against URB-level emulated Falcons. Runs under umockdev-wrapper (LD_PRELOAD).
#include <gtest/gtest.h>

#include <cerrno>

#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>

#include "haptics/hw/backends.hpp"
#include "haptics/hw/falcon_device.hpp"
#include "haptics/hw/register.hpp"
#include "haptics/hw/spacemouse_device.hpp"
#include "haptics/registry.hpp"
#include "tests/haptics/hw/device_checks.hpp"
#include "tests/haptics/hw/falcon_reference.hpp"
#include "tests/haptics/hw/spacemouse_emulator.hpp"
#include "tests/haptics/hw/umockdev_falcon.hpp"
#include "tests/haptics/hw/umockdev_spacemouse.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::haptics::hw {
namespace {

using test::FalconEmulator;
using test::FalconEmulatorConfig;

class Umockdev : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::in_umockdev()) GTEST_SKIP() << "run under umockdev-wrapper (ctest does)";
  }
};

// An emulated Falcon with resident firmware on the testbed, opened and homed by name.
struct HomedFalcon {
  HomedFalcon(test::UmockdevTestbed& bed, const char* name, std::vector<test::FalconScriptEntry> script, int devnum,
              int port, std::uint64_t vanish_after = std::numeric_limits<std::uint64_t>::max())
      : emu(test::resident_falcon(std::move(script), vanish_after)), usb(bed, emu, devnum, port), dev(make_falcon(name)) {
    dev->open();
    dev->home();
  }
  FalconEmulator emu;
  test::UmockdevFalcon usb;
  std::unique_ptr<Device> dev;
};

TEST_F(Umockdev, EnumeratesFalconsWithStableNames) {
  test::UmockdevTestbed bed;
  FalconEmulator a({}), b({});
  EXPECT_TRUE(enumerate_falcons().empty());
  test::UmockdevFalcon fb(bed, b, 9, 4);  // added first, but on a later port
  test::UmockdevFalcon fa(bed, a, 5, 2);
  const auto found = describe_falcons();
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].name, "falcon:0");
  EXPECT_EQ(found[1].name, "falcon:1");
  std::printf("%s: %s\n%s: %s\n", found[0].name.c_str(), found[0].description.c_str(), found[1].name.c_str(),
              found[1].description.c_str());
  EXPECT_NE(found[0].description.find("address 5"), std::string::npos);
  EXPECT_NE(found[1].description.find("address 9"), std::string::npos);
}

std::string write_firmware_file(const std::vector<std::uint8_t>& fw) {
  const auto path = std::filesystem::temp_directory_path() / "graspsim_falcon_fw_umockdev.bin";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(fw.data()), static_cast<long>(fw.size()));
  return path.string();
}

TEST_F(Umockdev, FalconLoadsFirmwareHomesAndStreamsTenThousandPacketsOverLibusb) {
  test::UmockdevTestbed bed;
  const auto fw = test::dummy_falcon_firmware(3000, 7);
  const auto traj = test::lissajous_trajectory(10000);
  FalconEmulatorConfig cfg;
  cfg.firmware = fw;
  cfg.script = traj.script;
  FalconEmulator emu(cfg);
  test::UmockdevFalcon usb(bed, emu, 3, 1);

  FalconOptions opt;
  opt.firmware_path = write_firmware_file(fw);
  auto dev = make_falcon("falcon:0", opt);
  dev->open();
  EXPECT_EQ(emu.firmware_bytes_received(), fw.size());
  EXPECT_TRUE(emu.running());
  dev->home();
  EXPECT_TRUE(emu.homed());

  const test::FalconStreamStats st = test::stream_and_check(*dev, emu, traj, 10000);
  std::printf("umockdev/libusb, 10000 packets: worst position error %.3g m, worst motor difference %d counts, "
              "%d saturated, %llu URBs\n",
              st.worst_position_m, st.worst_motor_counts, st.saturated,
              static_cast<unsigned long long>(usb.urbs_submitted()));
  EXPECT_EQ(st.ticks_ok, 10000);
  EXPECT_LT(st.worst_position_m, 1e-6);
  EXPECT_LE(st.worst_motor_counts, 1);
  EXPECT_GT(st.saturated, 50);
  dev->close();
  EXPECT_EQ(emu.last_accepted_command().values, (std::array<std::int16_t, 3>{0, 0, 0}));
}

TEST_F(Umockdev, FalconVanishingMidStreamGivesNoDeviceZeroForceAndNoCrash) {
  test::UmockdevTestbed bed;
  HomedFalcon f(bed, "falcon:0", test::lissajous_trajectory(1000).script, 4, 1, 400);
  DeviceSample s;
  DeviceStatus last = DeviceStatus::ok;
  int ok_ticks = 0;
  for (int k = 0; k < 1000; ++k) {
    f.dev->read(s);
    last = f.dev->write({{1.0, 2.0, -1.5}});
    ok_ticks += last == DeviceStatus::ok ? 1 : 0;
  }
  EXPECT_TRUE(f.emu.gone());
  EXPECT_EQ(last, DeviceStatus::disconnected);
  EXPECT_EQ(s.status, DeviceStatus::disconnected);
  EXPECT_GT(ok_ticks, 300);
  EXPECT_EQ(f.emu.last_attempted_command().values, (std::array<std::int16_t, 3>{0, 0, 0}));
  EXPECT_NE(f.emu.last_accepted_command().values, (std::array<std::int16_t, 3>{0, 0, 0}));
  auto* falcon = dynamic_cast<FalconDevice*>(f.dev.get());
  ASSERT_NE(falcon, nullptr);
  std::printf("after the unplug: %.*s\n", static_cast<int>(falcon->error_message().size()), falcon->error_message().data());
  EXPECT_NE(falcon->error_message().find("LIBUSB_ERROR_NO_DEVICE"), std::string_view::npos);
  f.dev->close();
}

// The claim's failure through libusb: the errno of the usbfs ioctl reaches the message as
// libusb names it, with its own fix (every one said "another program holds it"). libusb maps
// the other errnos of its claim path to LIBUSB_ERROR_OTHER; their texts are open_errors_test's.
TEST_F(Umockdev, FalconClaimFailuresSayWhatLibusbSaid) {
  test::UmockdevTestbed bed;
  FalconEmulator emu(test::resident_falcon());
  test::UmockdevFalcon usb(bed, emu, 3, 1);
  const std::pair<int, const char*> cases[] = {
      {EBUSY, "(LIBUSB_ERROR_BUSY: Resource busy): another program holds its interface"},
      {EIO, "(LIBUSB_ERROR_OTHER: Other error): replug it and retry"}};
  for (const auto& [error, said] : cases) {
    usb.refuse_claim(error);
    auto dev = make_falcon("falcon:0");
    try {
      dev->open();
      ADD_FAILURE() << "opened with the claim refused (" << error << ")";
    } catch (const DeviceError& e) {
      EXPECT_NE(std::string(e.what()).find("falcon:0: cannot claim the Falcon at bus 1 port 1"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(said), std::string::npos) << error << ": " << e.what();
    }
  }
  usb.refuse_claim(0);
  EXPECT_NO_THROW(make_falcon("falcon:0")->open());
}

TEST_F(Umockdev, FalconUnpluggedFromTheTestbedMidStream) {
  test::UmockdevTestbed bed;
  HomedFalcon f(bed, "falcon:0", test::lissajous_trajectory(500).script, 8, 5);
  DeviceSample s;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(f.dev->read(s), DeviceStatus::ok);
    ASSERT_EQ(f.dev->write({{0.5, 0.5, 0.5}}), DeviceStatus::ok);
  }
  f.usb.unplug();  // between two ticks, as a pulled cable
  const DeviceStatus r = f.dev->read(s);
  const DeviceStatus w = f.dev->write({{0.5, 0.5, 0.5}});
  EXPECT_EQ(r, DeviceStatus::disconnected);
  EXPECT_EQ(w, DeviceStatus::disconnected);
  for (int k = 0; k < 100; ++k) {  // the loop keeps ticking: no crash, status stays
    EXPECT_EQ(f.dev->read(s), DeviceStatus::disconnected);
    EXPECT_EQ(f.dev->write({{0.5, 0.5, 0.5}}), DeviceStatus::disconnected);
  }
  EXPECT_EQ(f.emu.last_attempted_command().values, (std::array<std::int16_t, 3>{0, 0, 0}));
  f.dev->close();
  EXPECT_TRUE(enumerate_falcons().empty());
}

TEST_F(Umockdev, FalconTickOverLibusbAllocatesNothingAfterWarmUp) {
  test::UmockdevTestbed bed;
  HomedFalcon f(bed, "falcon:0", test::lissajous_trajectory(300).script, 10, 6);
  DeviceSample s;
  for (int k = 0; k < 50; ++k) {
    f.dev->read(s);
    f.dev->write({{1, 2, 3}});
  }
  // counts operator new in this process: ours and the emulator's (libusb itself uses malloc)
  graspsim::test::AllocationScope scope;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(f.dev->read(s), DeviceStatus::ok);
    ASSERT_EQ(f.dev->write({{1, 2, 3}}), DeviceStatus::ok);
  }
  EXPECT_EQ(scope.count(), 0u);
}

TEST_F(Umockdev, TwoFalconsAtOnce) {
  test::UmockdevTestbed bed;
  const auto ta = test::lissajous_trajectory(100), tb = test::lissajous_trajectory(77);
  HomedFalcon a(bed, "falcon:0", ta.script, 2, 1);
  HomedFalcon b(bed, "falcon:1", tb.script, 7, 3);
  DeviceSample sa, sb;
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(a.dev->read(sa), DeviceStatus::ok);
    ASSERT_EQ(b.dev->read(sb), DeviceStatus::ok);
    worst = std::max(worst, test::distance(sa.position_m, ta.reference_m[static_cast<std::size_t>(a.emu.last_delivered_script_index())]));
    worst = std::max(worst, test::distance(sb.position_m, tb.reference_m[static_cast<std::size_t>(b.emu.last_delivered_script_index())]));
    a.dev->write({{1, 0, 0}});
    b.dev->write({{0, 0, -1}});
  }
  EXPECT_GT(a.emu.commands_received(), 300u);
  EXPECT_GT(b.emu.commands_received(), 300u);
  EXPECT_LT(worst, 1e-6);  // each device reads its own Falcon
}

TEST_F(Umockdev, EnumeratesSpaceMiceOfTheModelTableOnly) {
  test::UmockdevTestbed bed;
  EXPECT_TRUE(enumerate_spacemice().empty());
  test::UmockdevSpaceMouse pro(bed, 0x256f, 0xc631, 1);
  test::UmockdevSpaceMouse receiver(bed, 0x046d, 0xc52b, 2);  // a Logitech Unifying receiver
  test::UmockdevSpaceMouse nav(bed, 0x046d, 0xc626, 0);
  const auto found = describe_spacemice();
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].name, "spacemouse:0");
  EXPECT_EQ(found[1].name, "spacemouse:1");
  std::printf("%s: %s\n%s: %s\n", found[0].name.c_str(), found[0].description.c_str(), found[1].name.c_str(),
              found[1].description.c_str());
  EXPECT_NE(found[0].description.find("SpaceNavigator at /dev/hidraw0"), std::string::npos);
  EXPECT_NE(found[1].description.find("SpaceMouse Pro Wireless (cable) at /dev/hidraw1"), std::string::npos);
}

TEST_F(Umockdev, TheRegistryListsEmulatedHardware) {
  test::UmockdevTestbed bed;
  FalconEmulator emu({});
  test::UmockdevFalcon falcon(bed, emu, 6, 2);
  test::UmockdevSpaceMouse mouse(bed, 0x256f, 0xc635, 0);
  std::vector<std::string> errors;
  std::vector<std::string> names;
  Registry registry = default_registry();
  register_backends(registry);
  for (const DeviceInfo& d : registry.enumerate({}, &errors))
    if (d.backend == "falcon" || d.backend == "spacemouse") names.push_back(d.name);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(names, (std::vector<std::string>{"falcon:0", "spacemouse:0"}));
}

SpaceMouseOptions umockdev_spacemouse_options(SpaceMouseControl control) {
  SpaceMouseOptions opt;
  opt.mapping.control = control;
  opt.mapping.center_m = {0.0, 0.0, 0.1};
  opt.mapping.range_m = 0.035;
  opt.read_timeout_ms = -1;  // the emulated node answers read() but never signals POLLIN
  opt.reconnect = false;     // a vanished node stays listed in the testbed: the unplug faults
  return opt;
}

TEST_F(Umockdev, SpaceMouseScriptedReportsBecomePositionsAndButtonsOverHidapi) {
  test::UmockdevTestbed bed;
  test::UmockdevSpaceMouse hid(bed, 0x046d, 0xc626, 0);
  auto dev = make_spacemouse("spacemouse:0", umockdev_spacemouse_options(SpaceMouseControl::position));
  dev->open();
  const std::vector<test::SpaceMouseStep> steps = {
      {{}, {0, 0, 0.1}, {0, 0, 0}, 0},
      {{test::spacemouse_axes_report(1, 350, 0, 0)}, {0.035, 0, 0.1}, {0, 0, 0}, 0},
      {{test::spacemouse_axes_report(1, -70, 175, -350), test::spacemouse_axes_report(2, 0, 0, 175)},
       {-0.007, 0.035, 0.1 - 0.0175}, {0, -0.25, 0}, 0},
      {{test::spacemouse_button_report(0x2)}, {-0.007, 0.035, 0.1 - 0.0175}, {0, -0.25, 0}, 2},
      {{test::spacemouse_six_axis_report({0, 0, 0, 0, 0, 0}), test::spacemouse_button_report(0x1)}, {0, 0, 0.1}, {0, 0, 0}, 1},
  };
  test::run_spacemouse_steps(*dev, [&hid](const std::vector<std::uint8_t>& r) { hid.push(r); }, steps);
  EXPECT_EQ(hid.pending(), 0u);
  DeviceSample s;
  hid.vanish();
  EXPECT_EQ(dev->read(s), DeviceStatus::disconnected);
  dev->close();
}

TEST_F(Umockdev, AnUnknown3DconnexionProductIsListedWithTheGenericLayout) {
  test::UmockdevTestbed bed;
  test::UmockdevSpaceMouse newer(bed, 0x256f, 0xc6ff, 0);
  const auto found = describe_spacemice();
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].description,
            "3Dconnexion device 256f:c6ff (not in the model table: the generic layout) at /dev/hidraw0");
  auto dev = make_spacemouse("spacemouse:0", umockdev_spacemouse_options(SpaceMouseControl::position));
  dev->open();
  EXPECT_TRUE(static_cast<SpaceMouseDevice&>(*dev).swaps_yz());
  newer.push(test::spacemouse_axes_report(1, 0, 0, -350));
  DeviceSample s;
  ASSERT_EQ(dev->read(s), DeviceStatus::ok);
  EXPECT_NEAR(s.position_m[1], 0.035, 1e-15);  // -Z: the newer models' map
}

TEST_F(Umockdev, SpaceMouseEnterpriseButtonsAndAShortReportOverHidapi) {
  test::UmockdevTestbed bed;
  test::UmockdevSpaceMouse hid(bed, 0x256f, 0xc633, 0);
  auto dev = make_spacemouse("spacemouse:0", umockdev_spacemouse_options(SpaceMouseControl::position));
  dev->open();
  hid.push(test::spacemouse_button_codes_report({176, 78}));  // SPACE and 12: usages above 32
  hid.push({1, 0x10});  // short: dropped and counted
  hid.push(test::spacemouse_axes_report(1, 350, 0, 0));
  DeviceSample s;
  ASSERT_EQ(dev->read(s), DeviceStatus::ok);
  EXPECT_EQ(s.buttons, (1u << 26) | (1u << 11));  // spacenavd's numbers
  EXPECT_NEAR(s.position_m[0], 0.035, 1e-15);
  EXPECT_EQ(static_cast<SpaceMouseDevice&>(*dev).malformed_reports(), 1u);
  dev->close();
}

TEST_F(Umockdev, FalconHandshakeReplyWithALeadingZeroOverLibusb) {
  test::UmockdevTestbed bed;
  const auto fw = test::dummy_falcon_firmware(500, 3);
  FalconEmulatorConfig cfg;
  cfg.firmware = fw;
  cfg.boot_reply_leading_zero = true;
  FalconEmulator emu(cfg);
  test::UmockdevFalcon usb(bed, emu, 3, 1);
  FalconOptions opt;
  opt.firmware_path = write_firmware_file(fw);
  auto dev = make_falcon("falcon:0", opt);
  ASSERT_NO_THROW(dev->open());
  EXPECT_EQ(emu.firmware_bytes_received(), fw.size());
  EXPECT_TRUE(emu.running());
  dev->close();
}

}  // namespace
}  // namespace graspsim::haptics::hw
