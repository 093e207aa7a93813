// SpaceMouse: report parsing tables, the Y/Z convention, the model table, position and rate
// control, and the device against a scripted HID transport.
#include <gtest/gtest.h>

#include <cmath>

#include "haptics/hw/spacemouse_device.hpp"
#include "haptics/hw/spacemouse_mapping.hpp"
#include "haptics/hw/spacemouse_report.hpp"
#include "tests/haptics/hw/device_checks.hpp"
#include "tests/haptics/hw/spacemouse_emulator.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::haptics::hw {
namespace {

using test::spacemouse_axes_report;
using test::spacemouse_button_report;
using test::spacemouse_six_axis_report;

TEST(SpaceMouseReport, ParsesEachReportKind) {
  SpaceMouseRaw s;
  // report 1, three axes: X = 100, Y = -200, Z = 350 (bytes 64 00 38 ff 5e 01)
  const std::uint8_t r1[] = {1, 0x64, 0x00, 0x38, 0xff, 0x5e, 0x01};
  EXPECT_EQ(apply_spacemouse_report(r1, sizeof r1, s), SpaceMouseReport::translation);
  EXPECT_EQ(s.translation, (std::array<std::int16_t, 3>{100, -200, 350}));
  // report 2: Rx, Ry, Rz
  const std::uint8_t r2[] = {2, 0xff, 0xff, 0x01, 0x00, 0x9c, 0xff};
  EXPECT_EQ(apply_spacemouse_report(r2, sizeof r2, s), SpaceMouseReport::rotation);
  EXPECT_EQ(s.rotation, (std::array<std::int16_t, 3>{-1, 1, -100}));
  EXPECT_EQ(s.translation, (std::array<std::int16_t, 3>{100, -200, 350}));  // untouched
  // report 1, six axes (13 bytes)
  const auto r6 = spacemouse_six_axis_report({1, 2, 3, -4, -5, -6});
  ASSERT_EQ(r6.size(), 13u);
  EXPECT_EQ(apply_spacemouse_report(r6.data(), r6.size(), s), SpaceMouseReport::translation_rotation);
  EXPECT_EQ(s.translation, (std::array<std::int16_t, 3>{1, 2, 3}));
  EXPECT_EQ(s.rotation, (std::array<std::int16_t, 3>{-4, -5, -6}));
  // report 3: buttons bitmask
  const std::uint8_t r3[] = {3, 0x05, 0x80};
  EXPECT_EQ(apply_spacemouse_report(r3, sizeof r3, s), SpaceMouseReport::buttons);
  EXPECT_EQ(s.buttons, 0x8005u);
  // others
  const std::uint8_t led[] = {4, 1};
  EXPECT_EQ(apply_spacemouse_report(led, sizeof led, s), SpaceMouseReport::ignored);
  EXPECT_EQ(apply_spacemouse_report(r1, 4, s), SpaceMouseReport::malformed);
  EXPECT_EQ(apply_spacemouse_report(r3, 1, s), SpaceMouseReport::malformed);
}

// Report 0x1c names the Button usages held, up to six; a later one replaces the list.
TEST(SpaceMouseReport, Report0x1cListsTheUsagesHeld) {
  SpaceMouseRaw s;
  const std::uint8_t held[] = {0x1c, 0x05, 0x00, 0x24, 0x01, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(apply_spacemouse_report(held, sizeof held, s), SpaceMouseReport::button_codes);
  EXPECT_EQ(s.held_usages, (std::array<std::uint16_t, 6>{5, 0x124, 0, 0, 0, 0}));
  const std::uint8_t three[] = {0x1c, 7, 0};  // a short list: the rest are released
  apply_spacemouse_report(three, sizeof three, s);
  EXPECT_EQ(s.held_usages, (std::array<std::uint16_t, 6>{7, 0, 0, 0, 0, 0}));
  EXPECT_EQ(apply_spacemouse_report(held, 2, s), SpaceMouseReport::malformed);
}

TEST(SpaceMouseReport, TheAxisMapIsTheModelsAsSpacenavdHasIt) {
  // spacenavd (src/dev.c) swaps and negates y and z for every model but these three
  for (std::uint16_t pid : {0xc603, 0xc606, 0xc640}) {
    ASSERT_NE(find_spacemouse_model(0x046d, pid), nullptr);
    EXPECT_FALSE(find_spacemouse_model(0x046d, pid)->swap_negate_yz) << std::hex << pid;
  }
  for (std::uint16_t pid : {0xc626, 0xc62b, 0xc623})
    EXPECT_TRUE(find_spacemouse_model(0x046d, pid)->swap_negate_yz) << std::hex << pid;
  EXPECT_TRUE(find_spacemouse_model(0x256f, 0xc633)->swap_negate_yz);
  // an unknown 3Dconnexion id: the generic layout, said; another vendor's: nothing
  const auto newer = identify_spacemouse(0x256f, 0xc6ff);
  ASSERT_TRUE(newer.has_value());
  EXPECT_TRUE(newer->generic);
  EXPECT_TRUE(newer->swap_negate_yz);
  EXPECT_EQ(newer->name, "3Dconnexion device 256f:c6ff");
  EXPECT_FALSE(identify_spacemouse(0x046d, 0xc52b).has_value());
  EXPECT_EQ(identify_spacemouse(0x046d, 0xc603)->name, "SpaceMouse Plus XT");
}

TEST(SpaceMouseReport, SwapsAndNegatesYAndZ) {
  SpaceMouseRaw raw;
  raw.translation = {175, 35, -350};
  raw.rotation = {-70, 0, 350};
  const SpaceMouseAxes a = normalise_spacemouse(raw);
  EXPECT_DOUBLE_EQ(a.translation[0], 0.5);
  EXPECT_DOUBLE_EQ(a.translation[1], 1.0);   // -Z
  EXPECT_DOUBLE_EQ(a.translation[2], -0.1);  // -Y
  EXPECT_DOUBLE_EQ(a.rotation[0], -0.2);
  EXPECT_DOUBLE_EQ(a.rotation[1], -1.0);
  EXPECT_DOUBLE_EQ(a.rotation[2], 0.0);
  const SpaceMouseAxes plain = normalise_spacemouse(raw, false);
  EXPECT_DOUBLE_EQ(plain.translation[1], 0.1);
  EXPECT_DOUBLE_EQ(plain.translation[2], -1.0);
  // dead band and clamping
  raw.translation = {8, -8, 9};
  raw.rotation = {700, -700, 0};
  const SpaceMouseAxes d = normalise_spacemouse(raw, false, 8);
  EXPECT_EQ(d.translation[0], 0.0);
  EXPECT_EQ(d.translation[1], 0.0);
  EXPECT_DOUBLE_EQ(d.translation[2], 9.0 / 350.0);
  EXPECT_EQ(d.rotation[0], 1.0);
  EXPECT_EQ(d.rotation[1], -1.0);
}

TEST(SpaceMouseReport, KnowsTheModelTable) {
  EXPECT_EQ(spacemouse_model_count(), 22u);
  ASSERT_NE(find_spacemouse_model(0x046d, 0xc626), nullptr);
  EXPECT_EQ(find_spacemouse_model(0x046d, 0xc626)->name, "SpaceNavigator");
  ASSERT_NE(find_spacemouse_model(0x256f, 0xc652), nullptr);
  EXPECT_EQ(find_spacemouse_model(0x046d, 0xc52b), nullptr);  // a Logitech receiver, not a SpaceMouse
  EXPECT_EQ(find_spacemouse_model(0x256f, 0xc626), nullptr);  // right product, wrong vendor
  for (std::size_t i = 0; i < spacemouse_model_count(); ++i) {
    const auto& m = spacemouse_model(i);
    EXPECT_TRUE(m.vendor_id == 0x046d || m.vendor_id == 0x256f);
    EXPECT_EQ(find_spacemouse_model(m.vendor_id, m.product_id), &m);
  }
}

TEST(SpaceMouseMapping, PositionControlIsAnOffsetFromTheCentre) {
  SpaceMouseMapping m;
  m.control = SpaceMouseControl::position;
  m.center_m = {0.1, 0.2, 0.3};
  m.range_m = 0.04;
  SpaceMousePose p = spacemouse_rest_pose(m);
  SpaceMouseAxes a;
  a.translation = {0.5, -1.0, 0.25};
  a.rotation = {1.0, 0.0, -0.5};
  advance_spacemouse_pose(m, a, 0.001, p);
  EXPECT_DOUBLE_EQ(p.position_m[0], 0.1 + 0.02);
  EXPECT_DOUBLE_EQ(p.position_m[1], 0.2 - 0.04);
  EXPECT_DOUBLE_EQ(p.position_m[2], 0.3 + 0.01);
  EXPECT_DOUBLE_EQ(p.rotation_rad[0], 0.5);
  EXPECT_DOUBLE_EQ(p.rotation_rad[2], -0.25);
  EXPECT_NEAR(p.velocity_m_per_s[0], 0.02 / 0.001, 1e-9);
}

TEST(SpaceMouseMapping, RateControlIntegratesAndStaysInTheWorkspace) {
  SpaceMouseMapping m;
  m.control = SpaceMouseControl::rate;
  m.speed_m_per_s = 0.1;
  m.workspace_radius_m = 0.05;
  SpaceMousePose p = spacemouse_rest_pose(m);
  SpaceMouseAxes a;
  a.translation = {1.0, 0.0, -0.5};
  for (int k = 0; k < 100; ++k) advance_spacemouse_pose(m, a, 0.001, p);  // 0.1 s
  EXPECT_NEAR(p.position_m[0], 0.01, 1e-12);
  EXPECT_NEAR(p.position_m[2], -0.005, 1e-12);
  EXPECT_NEAR(p.velocity_m_per_s[0], 0.1, 1e-9);
  for (int k = 0; k < 5000; ++k) advance_spacemouse_pose(m, a, 0.001, p);  // pushed for 5 s
  const double r = std::sqrt(p.position_m[0] * p.position_m[0] + p.position_m[1] * p.position_m[1] +
                             p.position_m[2] * p.position_m[2]);
  EXPECT_NEAR(r, 0.05, 1e-12);
  // released: it stays where it is
  const glm::dvec3 held = p.position_m;
  advance_spacemouse_pose(m, SpaceMouseAxes{}, 0.001, p);
  EXPECT_EQ(p.position_m, held);
}

SpaceMouseDevice make_device(test::ScriptedHidTransport*& handle, SpaceMouseOptions opt) {
  return SpaceMouseDevice("spacemouse:0", [&handle] {
    auto t = std::make_unique<test::ScriptedHidTransport>();
    handle = t.get();
    return t;
  }, opt);
}

TEST(SpaceMouseDevice, ScriptedReportsBecomeThePositionsAndButtons) {
  test::ScriptedHidTransport* hid = nullptr;
  SpaceMouseOptions opt;
  opt.mapping.control = SpaceMouseControl::position;
  opt.mapping.center_m = {0, 0, 0.1};
  opt.mapping.range_m = 0.035;
  SpaceMouseDevice dev = make_device(hid, opt);
  dev.open();
  ASSERT_NE(hid, nullptr);
  EXPECT_FALSE(dev.limits().has_force_output);

  const std::vector<test::SpaceMouseStep> steps = {
      {{}, {0, 0, 0.1}, {0, 0, 0}, 0},
      {{spacemouse_axes_report(1, 350, 0, 0)}, {0.035, 0, 0.1}, {0, 0, 0}, 0},
      // older model: translation and rotation in reports 1 and 2, Y/Z swapped and negated
      {{spacemouse_axes_report(1, 0, 175, -350), spacemouse_axes_report(2, 35, 0, 0)},
       {0, 0.035, 0.1 - 0.0175}, {0.05, 0, 0}, 0},
      {{spacemouse_button_report(0x3)}, {0, 0.035, 0.1 - 0.0175}, {0.05, 0, 0}, 3},
      // newer model: six axes in report 1; several reports in one tick: the newest wins
      {{spacemouse_six_axis_report({10, 20, 30, 40, 50, 60}), spacemouse_six_axis_report({-175, 0, 0, 0, 0, -350}),
        spacemouse_button_report(0x0)},
       {-0.0175, 0, 0.1}, {0, 0.5, 0}, 0},
  };
  test::run_spacemouse_steps(dev, [hid](const std::vector<std::uint8_t>& r) { hid->push(r); }, steps);
}

SpaceMouseDevice make_model_device(test::ScriptedHidTransport*& handle, std::uint16_t vid, std::uint16_t pid,
                                   SpaceMouseOptions opt = {}) {
  opt.mapping.control = SpaceMouseControl::position;
  opt.mapping.range_m = 0.035;
  return SpaceMouseDevice("spacemouse:0", [&handle, vid, pid] {
    auto t = std::make_unique<test::ScriptedHidTransport>(vid, pid);
    handle = t.get();
    return t;
  }, opt);
}

TEST(SpaceMouseDevice, EachModelGetsItsOwnAxisMap) {
  // the same report: X 0, Y +175, Z -350
  const auto report = spacemouse_axes_report(1, 0, 175, -350);
  const auto position_for = [&](std::uint16_t vid, std::uint16_t pid, SpaceMouseOptions opt) {
    test::ScriptedHidTransport* hid = nullptr;
    SpaceMouseDevice dev = make_model_device(hid, vid, pid, opt);
    dev.open();
    hid->push(report);
    DeviceSample s;
    EXPECT_EQ(dev.read(s), DeviceStatus::ok);
    return s.position_m;
  };
  const glm::dvec3 swapped{0, 0.035, -0.0175}, plain{0, 0.0175, -0.035};
  EXPECT_EQ(position_for(0x046d, 0xc626, {}), swapped);  // SpaceNavigator
  EXPECT_EQ(position_for(0x046d, 0xc603, {}), plain);    // Plus XT
  EXPECT_EQ(position_for(0x046d, 0xc606, {}), plain);    // Classic
  EXPECT_EQ(position_for(0x046d, 0xc640, {}), plain);    // NuLOOQ
  EXPECT_EQ(position_for(0x256f, 0xc6ff, {}), swapped);  // unknown 3Dconnexion: the newer models'
  SpaceMouseOptions forced;
  forced.swap_negate_yz = true;
  EXPECT_EQ(position_for(0x046d, 0xc606, forced), swapped);  // the option wins
}

TEST(SpaceMouseDevice, EnterpriseButtonsReachTheSample) {
  test::ScriptedHidTransport* hid = nullptr;
  SpaceMouseDevice dev = make_model_device(hid, 0x256f, 0xc633);
  dev.open();
  hid->push(test::spacemouse_button_codes_report({36, 103}));  // ENTER and V1
  hid->push(spacemouse_button_report(0x2));                     // FIT
  DeviceSample s;
  ASSERT_EQ(dev.read(s), DeviceStatus::ok);
  EXPECT_EQ(s.buttons, (1u << 13) | (1u << 23) | (1u << 27));  // spacenavd's numbers
}

// One short report ended an input-only device's session for good: it is dropped and counted.
TEST(SpaceMouseDevice, AShortReportIsDroppedAndCountedNotFatal) {
  test::ScriptedHidTransport* hid = nullptr;
  SpaceMouseOptions no_reconnect;
  no_reconnect.reconnect = false;  // the unplug below faults
  SpaceMouseDevice dev = make_model_device(hid, 0x046d, 0xc626, no_reconnect);
  dev.open();
  hid->push({1, 0x64, 0x00});  // report 1 cut after one axis
  hid->push({2});
  hid->push(spacemouse_axes_report(1, 350, 0, 0));
  DeviceSample s;
  ASSERT_EQ(dev.read(s), DeviceStatus::ok);
  EXPECT_EQ(dev.malformed_reports(), 2u);
  EXPECT_DOUBLE_EQ(s.position_m[0], 0.035);
  EXPECT_TRUE(dev.error_message().empty());
  hid->push({3});
  EXPECT_EQ(dev.read(s), DeviceStatus::ok);
  EXPECT_EQ(dev.malformed_reports(), 3u);
  // and a device that did fault opens again
  hid->vanish();
  EXPECT_EQ(dev.read(s), DeviceStatus::disconnected);
  dev.open();
  EXPECT_EQ(dev.read(s), DeviceStatus::ok);
  EXPECT_EQ(dev.malformed_reports(), 0u);
}

TEST(SpaceMouseDevice, RateControlFollowsTheSampleClock) {
  test::ScriptedHidTransport* hid = nullptr;
  SpaceMouseOptions opt;
  opt.mapping.control = SpaceMouseControl::rate;
  opt.mapping.speed_m_per_s = 0.2;
  SpaceMouseDevice dev = make_device(hid, opt);
  dev.open();
  hid->push(spacemouse_axes_report(1, 0, 0, -350));  // full deflection: +Y after the swap
  DeviceSample s;
  dev.read(s);
  const double t0 = s.timestamp_s;
  const double y0 = s.position_m[1];
  for (int k = 0; k < 50; ++k) dev.read(s);
  EXPECT_NEAR(s.position_m[1] - y0, 0.2 * (s.timestamp_s - t0), 1e-12);
  EXPECT_NEAR(s.velocity_m_per_s[1], 0.2, 1e-9);
}

TEST(SpaceMouseDevice, UnplugWithoutReconnectIsAClearErrorAndNoCrash) {
  test::ScriptedHidTransport* hid = nullptr;
  SpaceMouseOptions no_reconnect;
  no_reconnect.reconnect = false;
  SpaceMouseDevice dev = make_device(hid, no_reconnect);
  dev.open();
  DeviceSample s;
  hid->push(spacemouse_axes_report(1, 100, 0, 0));
  EXPECT_EQ(dev.read(s), DeviceStatus::ok);
  hid->vanish();
  EXPECT_EQ(dev.read(s), DeviceStatus::disconnected);
  EXPECT_EQ(dev.read(s), DeviceStatus::disconnected);
  EXPECT_EQ(s.velocity_m_per_s, (glm::dvec3{0, 0, 0}));
  EXPECT_NE(dev.error_message().find("spacemouse:0: the SpaceMouse vanished"), std::string_view::npos);
  dev.close();
}

TEST(SpaceMouseDevice, ReadAllocatesNothingAfterWarmUp) {
  test::ScriptedHidTransport* hid = nullptr;
  SpaceMouseDevice dev = make_device(hid, {});
  dev.open();
  DeviceSample s;
  dev.read(s);
  graspsim::test::AllocationScope scope;
  for (int k = 0; k < 1000; ++k) dev.read(s);
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace graspsim::haptics::hw
