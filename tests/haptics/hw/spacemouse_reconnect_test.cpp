// A SpaceMouse unplugged mid-session ended it; now it holds its pose, is looked for off the
// tick, and comes back when plugged in again (under a new node name too: the factory
// enumerates again).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "haptics/hw/spacemouse_device.hpp"
#include "tests/haptics/hw/spacemouse_emulator.hpp"

namespace graspsim::haptics::hw {
namespace {

class NotedTransport final : public HidTransport {
 public:
  NotedTransport(std::uint16_t pid, std::atomic<std::thread::id>* closed_on) : inner_(0x046d, pid), closed_on_(closed_on) {}
  ~NotedTransport() override { closed_on_->store(std::this_thread::get_id()); }
  IoResult read_report(std::uint8_t* d, std::size_t c, int t) override { return inner_.read_report(d, c, t); }
  std::uint16_t vendor_id() const override { return inner_.vendor_id(); }
  std::uint16_t product_id() const override { return inner_.product_id(); }
  test::ScriptedHidTransport inner_;

 private:
  std::atomic<std::thread::id>* closed_on_;
};

// The USB bus as the device's factory sees it: a SpaceMouse plugged in or not; each open gives
// a new node, whose destructor notes the thread it ran on.
struct Bus {
  std::atomic<bool> plugged{true};
  std::atomic<int> opens{0};
  std::atomic<std::uint16_t> pid{0xc626};
  std::atomic<std::thread::id> closed_on{};
  std::atomic<NotedTransport*> current{nullptr};
  HidTransportFactory factory() {
    return [this]() -> std::unique_ptr<HidTransport> {
      if (!plugged.load()) throw DeviceError("spacemouse:0: no such SpaceMouse (0 connected)");
      auto t = std::make_unique<NotedTransport>(pid.load(), &closed_on);
      // the node first, then the count the test waits on: counted first, a test that saw the
      // count could still load the old node, which the finder has freed (ASan: use after free)
      current.store(t.get());
      ++opens;
      return t;
    };
  }
};

TEST(SpaceMouseReconnect, AnUnpluggedSpaceMouseHoldsItsPoseAndIsFoundAgain) {
  Bus bus;
  std::atomic<std::thread::id>& closed_on = bus.closed_on;
  std::atomic<NotedTransport*>& current = bus.current;
  SpaceMouseOptions opt;
  opt.mapping.control = SpaceMouseControl::position;
  opt.mapping.range_m = 0.035;
  opt.reconnect_poll_s = 0.005;
  SpaceMouseDevice dev("spacemouse:0", bus.factory(), opt);
  dev.open();
  DeviceSample s;
  current.load()->inner_.push(test::spacemouse_axes_report(1, 350, 0, 0));
  current.load()->inner_.push(test::spacemouse_button_report(0x1));
  ASSERT_EQ(dev.read(s), DeviceStatus::ok);
  EXPECT_DOUBLE_EQ(s.position_m[0], 0.035);
  EXPECT_EQ(s.buttons, 1u);

  bus.plugged.store(false);
  current.load()->inner_.vanish();
  ASSERT_EQ(dev.read(s), DeviceStatus::ok);  // the session goes on
  EXPECT_TRUE(dev.searching());
  EXPECT_DOUBLE_EQ(s.position_m[0], 0.0);  // the puck as released
  EXPECT_EQ(s.buttons, 0u);
  // the dead node is closed by the finder, not in the tick
  for (int i = 0; i < 2000 && closed_on.load() == std::thread::id{}; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_NE(closed_on.load(), std::thread::id{});
  EXPECT_NE(closed_on.load(), std::this_thread::get_id());
  for (int k = 0; k < 20; ++k) EXPECT_EQ(dev.read(s), DeviceStatus::ok);
  EXPECT_TRUE(dev.searching());
  EXPECT_EQ(bus.opens.load(), 1);

  bus.plugged.store(true);  // plugged back in
  // (the new node may reuse the dead one's address: count the opens)
  for (int i = 0; i < 4000 && bus.opens.load() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(bus.opens.load(), 2) << "the finder never opened it again";
  current.load()->inner_.push(test::spacemouse_axes_report(1, -175, 0, 0));
  for (int i = 0; i < 4000 && dev.searching(); ++i) {
    dev.read(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_FALSE(dev.searching());
  EXPECT_EQ(dev.reconnections(), 1u);
  dev.read(s);
  EXPECT_EQ(s.status, DeviceStatus::ok);
  EXPECT_DOUBLE_EQ(s.position_m[0], -0.0175);  // the new node's reports arrive
  EXPECT_EQ(bus.opens.load(), 2);
  dev.close();
}

TEST(SpaceMouseReconnect, AnotherModelAtTheSameIndexIsNotTakenForIt) {
  Bus bus;
  SpaceMouseOptions opt;
  opt.reconnect_poll_s = 0.002;
  SpaceMouseDevice dev("spacemouse:0", bus.factory(), opt);
  dev.open();
  bus.pid.store(0xc62b);  // a SpaceMouse Pro now answers at index 0
  bus.current.load()->inner_.vanish();
  DeviceSample s;
  ASSERT_EQ(dev.read(s), DeviceStatus::ok);
  for (int i = 0; i < 2000 && bus.opens.load() < 4; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_GE(bus.opens.load(), 4);  // looked at it several times
  for (int k = 0; k < 10; ++k) dev.read(s);
  EXPECT_TRUE(dev.searching());  // and never took it
  EXPECT_EQ(dev.reconnections(), 0u);
  dev.close();
}

}  // namespace
}  // namespace graspsim::haptics::hw
