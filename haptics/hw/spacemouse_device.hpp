#pragma once
// The 3Dconnexion SpaceMouse as a graspsim Device (issue 5 backend 5; docs/references.md section
// 6): a 6-DoF input, no force output. read() drains every pending HID report without waiting
// and maps the newest axes to a pose; write() takes no force.
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <thread>

#include "haptics/device.hpp"
#include "haptics/hw/spacemouse_mapping.hpp"
#include "haptics/hw/transport.hpp"

namespace graspsim::haptics::hw {

struct SpaceMouseOptions {
  SpaceMouseMapping mapping{};
  /// Empty: the model's axis map (spacenavd's table); true or false overrides it.
  std::optional<bool> swap_negate_yz;
  int dead_band_counts = 8;
  int max_reports_per_read = 64;  ///< bounds the work of one tick
  /// Passed to HidTransport::read_report: 0 = take what is pending, never wait (the tick).
  /// -1 = hidapi's blocking read() without poll(): only for nodes that never block, i.e. the
  /// umockdev testbed, whose emulated hidraw node answers read() but never signals POLLIN.
  int read_timeout_ms = 0;
  /// After an unplug the device holds its pose (puck released: zero deflection, no buttons)
  /// with status ok while a helper thread looks for it again every reconnect_poll_s (by its
  /// name's index, the same USB ids), and the tick takes it back once found: an input-only
  /// device can wait. false: the unplug faults it (disconnected), as every other HID error does.
  bool reconnect = true;
  double reconnect_poll_s = 0.2;
};

using HidTransportFactory = std::function<std::unique_ptr<HidTransport>()>;

DeviceLimits spacemouse_limits(const SpaceMouseMapping& m);

class SpaceMouseDevice final : public Device {
 public:
  SpaceMouseDevice(std::string name, HidTransportFactory factory, SpaceMouseOptions options = {});
  ~SpaceMouseDevice() override;
  SpaceMouseDevice(const SpaceMouseDevice&) = delete;
  SpaceMouseDevice& operator=(const SpaceMouseDevice&) = delete;

  const std::string& name() const override { return name_; }
  DeviceLimits limits() const override { return spacemouse_limits(options_.mapping); }
  /// Opens the HID device (again, after a fault); resolves the axis map from its USB ids.
  void open() override;
  void close() override;
  void home() override;  ///< back to the centre, rotation zero
  DeviceStatus read(DeviceSample& out) override;
  DeviceStatus write(const DeviceCommand& command) override;

  std::string_view error_message() const { return error_; }
  /// error_message() without the name, for the loop's report (it names the device).
  std::string fault_message() const override;
  /// Reports dropped since open() for being too short for their id (an input-only device
  /// goes on without them rather than stopping the session).
  std::uint64_t malformed_reports() const { return malformed_reports_; }
  /// Whether Y and Z are swapped and negated, as open() resolved it from the model.
  bool swaps_yz() const { return swap_negate_yz_; }
  const SpaceMouseRaw& raw() const { return raw_; }
  /// Unplugged now, and looked for (SpaceMouseOptions::reconnect).
  bool searching() const { return searching_.load(std::memory_order_acquire); }
  /// Times the device came back after an unplug since open().
  std::uint64_t reconnections() const { return reconnections_; }

 private:
  void fault(DeviceStatus s, const char* what);
  void lose_transport();  ///< tick: hand the dead node to the finder, start looking
  void adopt_found();     ///< tick: take the node the finder opened, if any
  void finder_main();
  void stop_finder();

  std::string name_;
  HidTransportFactory factory_;
  SpaceMouseOptions options_;
  std::unique_ptr<HidTransport> transport_;
  std::array<std::uint8_t, 64> report_{};
  SpaceMouseRaw raw_{};
  SpaceMousePose pose_{};
  DeviceSample sample_{};
  DeviceStatus status_ = DeviceStatus::not_open;
  std::uint64_t malformed_reports_ = 0;
  bool swap_negate_yz_ = true;
  std::span<const SpaceMouseKey> keys_;  ///< the model's key map, from its USB ids
  bool generic_said_ = false;
  char error_[256] = {};
  // the reconnection: the tick and the finder thread trade transports through these, so that
  // the tick neither opens (enumerates, allocates) nor closes a node
  std::uint16_t vendor_id_ = 0, product_id_ = 0;  ///< of the device opened; a found one must match
  std::atomic<HidTransport*> found_{nullptr};     ///< finder -> tick
  std::atomic<HidTransport*> lost_{nullptr};      ///< tick -> finder, which closes it
  std::atomic<bool> searching_{false};
  std::atomic<bool> stop_{false};
  std::uint64_t reconnections_ = 0;
  std::thread finder_;
};

}  // namespace graspsim::haptics::hw
