#include "tests/haptics/hw/umockdev_falcon.hpp"

#include <errno.h>
#include <linux/ioctl.h>
#include <linux/usbdevice_fs.h>
#include <umockdev.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace graspsim::haptics::hw::test {
namespace {

// Falcon descriptors: device (FTDI 0403:cb48, EP0 8 bytes), one configuration, interface 0
// (vendor class) with bulk IN 0x81 and bulk OUT 0x02 of 64 bytes.
constexpr const char* kFalconDescriptors =
    "12010002000000080304" "48cb0006010203" "01"
    "09022000010100802d"
    "090400000002ffffff02"
    "07058102400000"
    "07050202400000";

}  // namespace

bool in_umockdev() {
  // umockdev_in_mock_environment() looks for "libumockdev-preload.so" exactly, while
  // umockdev-wrapper preloads "libumockdev-preload.so.0"
  const char* preload = std::getenv("LD_PRELOAD");
  return preload && std::strstr(preload, "libumockdev-preload") != nullptr;
}

UmockdevTestbed::UmockdevTestbed() : testbed_(umockdev_testbed_new()) {}
UmockdevTestbed::~UmockdevTestbed() { g_object_unref(testbed_); }

UmockdevFalcon::UmockdevFalcon(UmockdevTestbed& testbed, FalconEmulator& emulator, int devnum, int port)
    : testbed_(testbed), emulator_(emulator), handler_(umockdev_ioctl_base_new()) {
  char node[64];
  std::snprintf(node, sizeof node, "/dev/bus/usb/001/%03d", devnum);
  devnode_ = node;
  g_signal_connect_after(handler_, "handle-ioctl", G_CALLBACK(&UmockdevFalcon::on_ioctl), this);
  // the handler first, so that libusb can open the node as soon as the device appears
  umockdev_testbed_attach_ioctl(testbed_.get(), devnode_.c_str(), handler_, nullptr);
  char text[1024];
  std::snprintf(text, sizeof text,
                "P: /devices/pci0000:00/usb1/1-%d\n"
                "N: bus/usb/001/%03d\n"
                "E: SUBSYSTEM=usb\n"
                "E: DEVTYPE=usb_device\n"
                "E: DRIVER=usb\n"
                "E: BUSNUM=001\n"
                "E: DEVNUM=%03d\n"
                "E: DEVNAME=%s\n"
                "E: PRODUCT=403/cb48/600\n"
                "A: busnum=1\\n\n"
                "A: devnum=%d\\n\n"
                "A: bConfigurationValue=1\\n\n"
                "A: speed=12\\n\n"
                "H: descriptors=%s\n",
                port, devnum, devnum, devnode_.c_str(), devnum, kFalconDescriptors);
  umockdev_testbed_add_from_string(testbed_.get(), text, nullptr);
  std::snprintf(text, sizeof text, "/sys/devices/pci0000:00/usb1/1-%d", port);
  syspath_ = text;
}

void UmockdevFalcon::unplug() {
  emulator_.vanish();
  umockdev_testbed_uevent(testbed_.get(), syspath_.c_str(), "remove");
  umockdev_testbed_remove_device(testbed_.get(), syspath_.c_str());
}

UmockdevFalcon::~UmockdevFalcon() {
  umockdev_testbed_detach_ioctl(testbed_.get(), devnode_.c_str(), nullptr);
  g_object_unref(handler_);
  for (std::size_t i = 0; i < completed_size_; ++i)
    umockdev_ioctl_data_unref(completed_[(completed_head_ + i) % completed_.size()]);
}

std::uint64_t UmockdevFalcon::urbs_submitted() const {
  std::lock_guard lock(mutex_);
  return submitted_;
}

int UmockdevFalcon::on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, void* self) {
  return static_cast<UmockdevFalcon*>(self)->handle(client) ? TRUE : FALSE;
}

bool UmockdevFalcon::handle(UMockdevIoctlClient* client) {
  const unsigned long request = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  switch (request) {
    case USBDEVFS_GET_CAPABILITIES: {
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(std::uint32_t), nullptr);
      const std::uint32_t caps = USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
                                 USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET;
      std::memcpy(d->data, &caps, sizeof caps);
      umockdev_ioctl_data_unref(d);
      umockdev_ioctl_client_complete(client, 0, 0);
      return true;
    }
    case USBDEVFS_CLAIMINTERFACE:
    case USBDEVFS_DISCONNECT_CLAIM:  // libusb's claim with the kernel driver auto-detached
      if (const int e = claim_errno_.load(); e != 0) {
        umockdev_ioctl_client_complete(client, -1, e);
        return true;
      }
      [[fallthrough]];
    case USBDEVFS_RELEASEINTERFACE:
    case USBDEVFS_SETINTERFACE:
    case USBDEVFS_CLEAR_HALT:
    case USBDEVFS_RESET:
    case USBDEVFS_RESETEP:
      umockdev_ioctl_client_complete(client, emulator_.gone() ? -1 : 0, emulator_.gone() ? ENODEV : 0);
      return true;
    case USBDEVFS_GETDRIVER:  // no kernel driver bound
    case USBDEVFS_IOCTL:
      umockdev_ioctl_client_complete(client, -1, ENODATA);
      return true;
    case USBDEVFS_SUBMITURB: {
      UMockdevIoctlData* urb_data = umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_urb), nullptr);
      auto* urb = reinterpret_cast<usbdevfs_urb*>(urb_data->data);
      UMockdevIoctlData* buf = umockdev_ioctl_data_resolve(urb_data, offsetof(usbdevfs_urb, buffer),
                                                           static_cast<std::size_t>(urb->buffer_length), nullptr);
      auto* bytes = reinterpret_cast<std::uint8_t*>(buf->data);
      if (emulator_.gone()) {
        // what the kernel says once the device has left; the emulator still sees what the host
        // tried to send, so that the test can check it was zero force
        if (urb->type == USBDEVFS_URB_TYPE_BULK && !(urb->endpoint & 0x80))
          emulator_.bulk_out(bytes, static_cast<std::size_t>(urb->buffer_length));
        umockdev_ioctl_data_unref(buf);
        umockdev_ioctl_data_unref(urb_data);
        umockdev_ioctl_client_complete(client, -1, ENODEV);
        return true;
      }
      // same address space: the client's buffer is also written directly, as libusb's tests do
      auto* client_bytes = static_cast<std::uint8_t*>(urb->buffer);
      IoStatus status = IoStatus::ok;
      urb->actual_length = 0;
      if (urb->type == USBDEVFS_URB_TYPE_CONTROL) {
        const std::uint8_t type = bytes[0], req = bytes[1];
        const std::uint16_t value = static_cast<std::uint16_t>(bytes[2] | (bytes[3] << 8));
        const std::uint16_t index = static_cast<std::uint16_t>(bytes[4] | (bytes[5] << 8));
        status = type == 0x40 ? emulator_.control(req, value, index) : IoStatus::error;
      } else if (urb->type == USBDEVFS_URB_TYPE_BULK && (urb->endpoint & 0x80)) {
        const IoResult r = emulator_.bulk_in(bytes, static_cast<std::size_t>(urb->buffer_length));
        std::memcpy(client_bytes, bytes, r.bytes);
        urb->actual_length = static_cast<int>(r.bytes);
        status = r.status;
      } else if (urb->type == USBDEVFS_URB_TYPE_BULK) {
        const IoResult r = emulator_.bulk_out(bytes, static_cast<std::size_t>(urb->buffer_length));
        urb->actual_length = static_cast<int>(r.bytes);
        status = r.status;
      } else {
        status = IoStatus::error;
      }
      urb->status = status == IoStatus::ok ? 0 : status == IoStatus::no_device ? -ENODEV : -EPIPE;
      umockdev_ioctl_data_unref(buf);
      bool queued = false;
      {
        std::lock_guard lock(mutex_);
        if (completed_size_ < completed_.size()) {  // reaped by the next REAPURB
          completed_[(completed_head_ + completed_size_++) % completed_.size()] = urb_data;
          queued = true;
        }
        ++submitted_;
      }
      if (!queued) {  // libusb never has this many in flight; refuse rather than lose one
        umockdev_ioctl_data_unref(urb_data);
        umockdev_ioctl_client_complete(client, -1, ENOMEM);
        return true;
      }
      umockdev_ioctl_client_complete(client, 0, 0);
      return true;
    }
    case USBDEVFS_REAPURB:
    case USBDEVFS_REAPURBNDELAY: {
      UMockdevIoctlData* urb_data = nullptr;
      {
        std::lock_guard lock(mutex_);
        if (completed_size_ > 0) {
          urb_data = completed_[completed_head_];
          completed_head_ = (completed_head_ + 1) % completed_.size();
          --completed_size_;
        }
      }
      if (!urb_data) {
        umockdev_ioctl_client_complete(client, -1, emulator_.gone() ? ENODEV : EAGAIN);
        return true;
      }
      UMockdevIoctlData* ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(void*), nullptr);
      umockdev_ioctl_data_set_ptr(ptr, 0, urb_data);
      umockdev_ioctl_data_unref(ptr);
      umockdev_ioctl_client_complete(client, 0, 0);
      umockdev_ioctl_data_unref(urb_data);
      return true;
    }
    case USBDEVFS_DISCARDURB:  // every URB completes at once: nothing is in flight
      umockdev_ioctl_client_complete(client, -1, EINVAL);
      return true;
    default:
      return false;
  }
}

}  // namespace graspsim::haptics::hw::test
