// The backend registry: names, enumeration and creation.
#include <gtest/gtest.h>

#include "haptics/haptics.hpp"  // the umbrella header compiles on its own
#include "haptics/registry.hpp"

using namespace graspsim::haptics;

TEST(Registry, ParsesStableNames) {
  const DeviceName n = parse_device_name("falcon:12");
  EXPECT_EQ(n.backend, "falcon");
  EXPECT_EQ(n.index, 12);
  for (const char* bad : {"falcon", "falcon:", ":0", "falcon:-1", "falcon:1x", "falcon:x"})
    EXPECT_THROW(parse_device_name(bad), std::invalid_argument) << bad;
}

TEST(Registry, DefaultHasTheBuiltInBackendsInOrder) {
  const Registry r = default_registry();
  // the hardware backends are the program's to register (haptics/hw/register.hpp)
  ASSERT_EQ(r.backends().size(), 4u);
  EXPECT_EQ(r.backends()[0].name, "scripted");
  EXPECT_EQ(r.backends()[1].name, "operator");
  EXPECT_EQ(r.backends()[2].name, "replay");
  EXPECT_EQ(r.backends()[3].name, "tracked_hand");
  std::vector<std::string> errors;
  const auto devices = r.enumerate({}, &errors);
  ASSERT_GE(devices.size(), 2u);
  EXPECT_EQ(devices[0].name, "scripted:0");
  EXPECT_EQ(devices[1].name, "operator:0");
}

TEST(Registry, CreatesByNameWithOptions) {
  const Registry r = default_registry();
  auto dev = r.create("scripted:3", {{"trajectory", "still"}});
  EXPECT_EQ(dev->name(), "scripted:3");
  dev->open();
  DeviceSample s;
  EXPECT_EQ(dev->read(s), DeviceStatus::ok);
  EXPECT_EQ(s.position_m, (glm::dvec3{0, 0, 0}));
  auto op = r.create("operator:0", {{"mass_kg", "0.1"}});
  EXPECT_EQ(op->name(), "operator:0");
}

TEST(Registry, ErrorsNameTheFix) {
  const Registry r = default_registry();
  const auto message = [&](std::string_view name, const DeviceOptions& o) {
    try {
      r.create(name, o);
    } catch (const DeviceError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("phantom:0", {}).find("registered backends: scripted, operator, replay"), std::string::npos);
  EXPECT_NE(message("replay:0", {}).find("option file=PATH"), std::string::npos);
  EXPECT_NE(message("operator:0", {{"mass_kg", "heavy"}}).find("mass_kg='heavy' is not a number"), std::string::npos);
  EXPECT_NE(message("operator:0", {{"mass_kg", "-1"}}).find("mass_kg must be a number from 0.001 to 10 kg"),
            std::string::npos);
  EXPECT_NE(message("scripted:0", {{"trajectory", "/no/such.csv"}}).find("cannot open"), std::string::npos);
  EXPECT_NE(message("scripted", {}).find("<backend>:<index>"), std::string::npos);
  Registry dup;
  register_builtin_backends(dup);
  EXPECT_THROW(register_builtin_backends(dup), std::invalid_argument);
}

TEST(Registry, ReplayEnumeratesTheDevicesOfALog) {
  const std::string path = ::testing::TempDir() + "enum.gslog";
  {
    SessionHeader h;
    h.device_names = {"falcon:0", "falcon:1"};
    h.device_limits = {DeviceLimits{}, DeviceLimits{}};
    SessionRecorder rec(path, h);
  }
  const Registry r = default_registry();
  const auto devices = r.find("replay")->enumerate({{"file", path}});
  ASSERT_EQ(devices.size(), 2u);
  EXPECT_EQ(devices[1].name, "replay:1");
  EXPECT_NE(devices[1].description.find("falcon:1"), std::string::npos);
  EXPECT_THROW(r.create("replay:2", {{"file", path}}), DeviceError);
}

TEST(Registry, EditDistanceIsLevenshtein) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("mass_kg", "mass_kg"), 0u);
  EXPECT_EQ(edit_distance("mass_gk", "mass_kg"), 2u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
}

TEST(Registry, UnknownOptionsComeWithTheNearestDeclaredKey) {
  const Registry r = default_registry();
  const Backend& op = *r.find("operator");
  ASSERT_EQ(op.options.size(), 4u);
  const auto unknown =
      unknown_options(op, {{"colour", "blue"}, {"mass_gk", "0.1"}, {"trajectory", "still"}, {"stifness_n_per_m", "9"}});
  ASSERT_EQ(unknown.size(), 3u);  // in key order
  EXPECT_EQ(unknown[0].key, "colour");
  EXPECT_EQ(unknown[1].key, "mass_gk");
  EXPECT_EQ(unknown[1].nearest, "mass_kg");
  EXPECT_EQ(unknown[1].distance, 2u);
  EXPECT_EQ(unknown[2].nearest, "stiffness_n_per_m");
  EXPECT_EQ(unknown[2].distance, 1u);
  EXPECT_EQ(describe_unknown_option(op, unknown[1]),
            "unknown option 'mass_gk' for backend operator (did you mean 'mass_kg'?); its options: trajectory, "
            "mass_kg, stiffness_n_per_m, damping_ns_per_m");
  // nothing near: no guess, only the list
  EXPECT_EQ(describe_unknown_option(op, unknown[0]).find("did you mean"), std::string::npos);
  EXPECT_TRUE(unknown_options(*r.find("replay"), {{"file", "x.gslog"}}).empty());
}

// scripted and operator read none of the keys they do not know, so anything passed
TEST(Registry, CreateRefusesAnOptionTheBackendDoesNotKnow) {
  const Registry r = default_registry();
  for (const char* name : {"scripted:0", "operator:0", "replay:0"}) {
    try {
      r.create(name, {{"colour", "blue"}});
      ADD_FAILURE() << name << ": created";
    } catch (const DeviceError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(name) + ": unknown option 'colour' for backend "), std::string::npos)
          << e.what();
    }
  }
  EXPECT_NE(r.create("operator:0", {{"trajectory", "still"}, {"mass_kg", "0.1"}}), nullptr);
}

TEST(Registry, RefusesAnOptionDeclaredTwice) {
  Registry r;
  const auto none = [](const DeviceOptions&) { return std::vector<DeviceInfo>{}; };
  const auto make = [](int, const DeviceOptions&) -> std::unique_ptr<Device> { return nullptr; };
  EXPECT_THROW(r.add({"x", "x", {{"a", "one"}, {"a", "two"}}, none, make}), std::invalid_argument);
  EXPECT_NO_THROW(r.add({"x", "x", {{"a", "one"}, {"b", "two"}}, none, make}));
}
