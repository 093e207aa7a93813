// One failed IN transfer ended a Falcon session for good. A few in a row are ridden out with
// zero force (inside the watchdog's bound), then the device faults.
#include <gtest/gtest.h>

#include <array>

#include "haptics/hw/falcon_device.hpp"
#include "haptics/loop.hpp"
#include "tests/haptics/hw/falcon_emulator.hpp"
#include "tests/haptics/hw/falcon_reference.hpp"
#include "tests/haptics/loop_config.hpp"

namespace graspsim::haptics::hw {
namespace {

// The emulator behind a transport whose next `fail` IN transfers fail once armed, as libusb
// reports LIBUSB_TRANSFER_ERROR for a transfer lost on the bus.
class FlakyTransport final : public UsbTransport {
 public:
  FlakyTransport(test::FalconEmulator& emu, int* fail) : inner_(emu), fail_(fail) {}
  IoResult bulk_write(const std::uint8_t* d, std::size_t n, unsigned t) override { return inner_.bulk_write(d, n, t); }
  IoResult bulk_read(std::uint8_t* d, std::size_t cap, unsigned t) override {
    if (*fail_ > 0) {
      --*fail_;
      return {IoStatus::error, 0};
    }
    return inner_.bulk_read(d, cap, t);
  }
  IoStatus ftdi_control(std::uint8_t r, std::uint16_t v, std::uint16_t i) override { return inner_.ftdi_control(r, v, i); }

 private:
  test::FalconEmulatorTransport inner_;
  int* fail_;
};

constexpr std::array<std::int16_t, 3> kZero{0, 0, 0};

struct FlakyFalcon {
  test::FalconEmulator emu{test::resident_falcon(test::lissajous_trajectory(1000).script)};
  int fail = 0;
  FalconDevice dev{"falcon:0", [this] { return std::make_unique<FlakyTransport>(emu, &fail); }, {}};
  DeviceSample s;
  FlakyFalcon() {
    dev.open();
    dev.home();
  }
  DeviceStatus tick() {
    dev.read(s);
    return dev.write({{2.0, -1.0, 3.0}});  // a force that is never zero
  }
};

TEST(FalconTransientErrors, AFewFailedReadsInARowAreRiddenOutWithZeroForce) {
  FlakyFalcon f;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(f.tick(), DeviceStatus::ok);
  EXPECT_NE(f.emu.last_accepted_command().values, kZero);
  f.fail = 3;  // the bound
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(f.tick(), DeviceStatus::ok) << "failed read " << k + 1;
    EXPECT_EQ(f.s.status, DeviceStatus::ok);
    EXPECT_EQ(f.emu.last_accepted_command().values, kZero) << "failed read " << k + 1;
  }
  EXPECT_EQ(f.dev.transient_errors(), 3u);
  EXPECT_EQ(f.tick(), DeviceStatus::ok);  // a reply: the force is back
  EXPECT_NE(f.emu.last_accepted_command().values, kZero);
  // the count starts again after a reply
  f.fail = 3;
  for (int k = 0; k < 4; ++k) EXPECT_EQ(f.tick(), DeviceStatus::ok);
  EXPECT_EQ(f.dev.transient_errors(), 6u);
  EXPECT_TRUE(f.dev.error_message().empty());
}

TEST(FalconTransientErrors, OneMoreThanTheBoundFaultsWithZeroForce) {
  FlakyFalcon f;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(f.tick(), DeviceStatus::ok);
  f.fail = 4;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(f.tick(), DeviceStatus::ok);
  EXPECT_EQ(f.tick(), DeviceStatus::io_error);
  EXPECT_EQ(f.s.status, DeviceStatus::io_error);
  EXPECT_EQ(f.emu.last_attempted_command().values, kZero);
  EXPECT_EQ(f.dev.error_message(),
            "falcon:0: 4 USB reads in a row failed, more than the 3 a session rides out: zero force sent; replug "
            "the Falcon and open it again");
  EXPECT_EQ(f.tick(), DeviceStatus::io_error);  // for good, until opened again
}

// In a session the loop's report says what the Falcon said, not a generic "check its cable".
TEST(FalconTransientErrors, TheLoopReportsWhatTheFalconSaid) {
  FlakyFalcon f;
  HapticLoop loop({&f.dev}, graspsim::haptics::test::quiet_loop_config());
  f.fail = 4;
  const LoopReport r = loop.run_offline(100, [](const TickInput&, std::span<DeviceCommand> out) {
    out[0].force_n = {2.0, -1.0, 3.0};
  });
  EXPECT_EQ(r.reason, StopReason::device_fault);
  EXPECT_EQ(r.ticks, 3u);  // three ridden out, the fourth faulted
  EXPECT_NE(r.message.find("device 'falcon:0' reported io_error after 3 ticks; zero force was sent to every device; 4 "
                           "USB reads in a row failed, more than the 3 a session rides out"),
            std::string::npos)
      << r.message;
}

}  // namespace
}  // namespace graspsim::haptics::hw
