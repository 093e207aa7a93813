#pragma once
// Emulated Falcons for libusb through umockdev (docs/references.md section 7, layer 3): each is a
// USB device 0403:cb48 in a umockdev testbed whose usbfs node is served by an ioctl handler
// that turns URBs into calls on a FalconEmulator (control requests, bulk OUT, bulk IN with the
// FTDI status bytes), in the way libusb's own tests/umockdev.c emulates URBs. The process must
// run with libumockdev-preload (umockdev-wrapper).
#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tests/haptics/hw/falcon_emulator.hpp"

typedef struct _UMockdevTestbed UMockdevTestbed;
typedef struct _UMockdevIoctlBase UMockdevIoctlBase;
typedef struct _UMockdevIoctlClient UMockdevIoctlClient;
typedef struct _UMockdevIoctlData UMockdevIoctlData;

namespace graspsim::haptics::hw::test {

// True when the process runs under libumockdev-preload.
bool in_umockdev();

class UmockdevTestbed {
 public:
  UmockdevTestbed();
  ~UmockdevTestbed();
  UmockdevTestbed(const UmockdevTestbed&) = delete;
  UmockdevTestbed& operator=(const UmockdevTestbed&) = delete;
  UMockdevTestbed* get() const { return testbed_; }

 private:
  UMockdevTestbed* testbed_;
};

// One emulated Falcon on bus 1 at the given device number.
class UmockdevFalcon {
 public:
  UmockdevFalcon(UmockdevTestbed& testbed, FalconEmulator& emulator, int devnum, int port);
  ~UmockdevFalcon();
  UmockdevFalcon(const UmockdevFalcon&) = delete;
  UmockdevFalcon& operator=(const UmockdevFalcon&) = delete;

  std::uint64_t urbs_submitted() const;
  // The cable is pulled: the emulator vanishes (URBs fail with ENODEV) and the device leaves
  // the testbed (udev "remove", which libusb's hotplug thread sees).
  void unplug();
  // USBDEVFS_CLAIMINTERFACE fails with this errno from now on (EBUSY: another program holds
  // the interface), 0 to let it succeed again.
  void refuse_claim(int error) { claim_errno_.store(error); }

 private:
  static int on_ioctl(UMockdevIoctlBase* handler, UMockdevIoctlClient* client, void* self);
  bool handle(UMockdevIoctlClient* client);

  UmockdevTestbed& testbed_;
  FalconEmulator& emulator_;
  UMockdevIoctlBase* handler_;
  std::string devnode_;
  std::string syspath_;
  mutable std::mutex mutex_;
  // URBs waiting to be reaped, a fixed ring (a deque would allocate as it cycles, which the
  // allocation test would count)
  std::array<UMockdevIoctlData*, 64> completed_{};
  std::size_t completed_head_ = 0, completed_size_ = 0;
  std::uint64_t submitted_ = 0;
  std::atomic<int> claim_errno_{0};
};

}  // namespace graspsim::haptics::hw::test
