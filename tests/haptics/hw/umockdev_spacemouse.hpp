#pragma once
// A scripted SpaceMouse hidraw node in a umockdev testbed (docs/references.md section 7, layer 3):
// the sysfs chain usb_device -> usb_interface -> hid -> hidraw that hidapi's hidraw backend
// enumerates, an ioctl handler answering the report-descriptor and raw-info ioctls (without
// them hid_open_path fails), and read() calls served from a queue of scripted reports.
#include <cstdint>
#include <deque>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "tests/haptics/hw/umockdev_falcon.hpp"

namespace graspsim::haptics::hw::test {

class UmockdevSpaceMouse {
 public:
  UmockdevSpaceMouse(UmockdevTestbed& testbed, std::uint16_t vendor_id, std::uint16_t product_id, int index);
  ~UmockdevSpaceMouse();
  UmockdevSpaceMouse(const UmockdevSpaceMouse&) = delete;
  UmockdevSpaceMouse& operator=(const UmockdevSpaceMouse&) = delete;

  void push(std::vector<std::uint8_t> report);
  void vanish();
  std::size_t pending() const;
  const std::string& devnode() const { return devnode_; }

 private:
  static int on_ioctl(UMockdevIoctlBase* handler, UMockdevIoctlClient* client, void* self);
  static int on_read(UMockdevIoctlBase* handler, UMockdevIoctlClient* client, void* self);

  UmockdevTestbed& testbed_;
  UMockdevIoctlBase* handler_;
  std::string devnode_;
  std::uint16_t vendor_id_, product_id_;
  std::span<const std::uint8_t> descriptor_;  ///< served by HIDIOCGRDESC and sysfs
  mutable std::mutex mutex_;
  std::deque<std::vector<std::uint8_t>> reports_;
  bool gone_ = false;
};

}  // namespace graspsim::haptics::hw::test
