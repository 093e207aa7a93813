#include "tests/haptics/hw/umockdev_spacemouse.hpp"

#include <errno.h>
#include <linux/hidraw.h>
#include <linux/ioctl.h>
#include <umockdev.h>

#include <cstdio>
#include <cstring>
#include <iterator>

#include "tests/haptics/hw/spacemouse_descriptors.hpp"

namespace graspsim::haptics::hw::test {
namespace {

// A SpaceNavigator-like report descriptor, shortened: Generic Desktop / Multi-axis Controller
// (usage page 1, usage 8), one application collection with input reports 1 (X Y Z), 2 (Rx Ry
// Rz) and 3 (buttons), each axis 16 bits, logical range -350..350.
constexpr std::uint8_t kDescriptor[] = {
    0x05, 0x01, 0x09, 0x08, 0xa1, 0x01,                          // usage page 1, usage 8, collection
    0xa1, 0x00, 0x85, 0x01, 0x16, 0xa2, 0xfe, 0x26, 0x5e, 0x01,  // report 1, -350..350
    0x09, 0x30, 0x09, 0x31, 0x09, 0x32, 0x75, 0x10, 0x95, 0x03, 0x81, 0x06, 0xc0,
    0xa1, 0x00, 0x85, 0x02, 0x09, 0x33, 0x09, 0x34, 0x09, 0x35, 0x75, 0x10, 0x95, 0x03, 0x81, 0x06, 0xc0,
    0xa1, 0x02, 0x85, 0x03, 0x05, 0x09, 0x19, 0x01, 0x29, 0x02, 0x15, 0x00, 0x25, 0x01,
    0x35, 0x00, 0x45, 0x01, 0x75, 0x01, 0x95, 0x02, 0x81, 0x02, 0x95, 0x0e, 0x81, 0x03, 0xc0,
    0xc0};

}  // namespace

UmockdevSpaceMouse::UmockdevSpaceMouse(UmockdevTestbed& testbed, std::uint16_t vid, std::uint16_t pid, int index)
    : testbed_(testbed), handler_(umockdev_ioctl_base_new()), vendor_id_(vid), product_id_(pid) {
  // the Enterprise's real descriptor; the short SpaceNavigator-like one for the others
  if (vid == 0x256f && pid == 0xc633) descriptor_ = kSpaceMouseEnterpriseDescriptor;
  else descriptor_ = kDescriptor;
  char buf[128];
  std::snprintf(buf, sizeof buf, "/dev/hidraw%d", index);
  devnode_ = buf;
  g_signal_connect_after(handler_, "handle-ioctl", G_CALLBACK(&UmockdevSpaceMouse::on_ioctl), this);
  g_signal_connect_after(handler_, "handle-read", G_CALLBACK(&UmockdevSpaceMouse::on_read), this);
  umockdev_testbed_attach_ioctl(testbed_.get(), devnode_.c_str(), handler_, nullptr);

  UMockdevTestbed* tb = testbed_.get();
  char name[64], vid_s[8], pid_s[8], hid_id[64], hid_name[64];
  std::snprintf(name, sizeof name, "usb-sm%d", index);
  std::snprintf(vid_s, sizeof vid_s, "%04x", vid);
  std::snprintf(pid_s, sizeof pid_s, "%04x", pid);
  gchar* usb = umockdev_testbed_add_device(tb, "usb", name, nullptr, "idVendor", vid_s, "idProduct", pid_s,
                                           "manufacturer", "3Dconnexion", "product", "SpaceMouse", "bcdDevice",
                                           "0435", nullptr, "DEVTYPE", "usb_device", nullptr);
  char intf_name[32];
  std::snprintf(intf_name, sizeof intf_name, "1-%d:1.0", index + 1);
  gchar* intf = umockdev_testbed_add_device(tb, "usb", intf_name, usb, "bInterfaceNumber", "00", nullptr, "DEVTYPE",
                                            "usb_interface", nullptr);
  std::snprintf(hid_id, sizeof hid_id, "0003:0000%04X:0000%04X", vid, pid);
  std::snprintf(hid_name, sizeof hid_name, "3Dconnexion SpaceMouse %d", index);
  std::snprintf(name, sizeof name, "0003:%04X:%04X.%04d", vid, pid, index + 1);
  gchar* hid = umockdev_testbed_add_device(tb, "hid", name, intf, nullptr, "HID_ID", hid_id, "HID_NAME", hid_name,
                                           "HID_UNIQ", "", nullptr);
  std::vector<guint8> desc(descriptor_.begin(), descriptor_.end());
  umockdev_testbed_set_attribute_binary(tb, hid, "report_descriptor", desc.data(), static_cast<int>(desc.size()));
  // the node itself needs add_from_string: add_device creates no file under /dev
  const std::string hid_path = std::string(hid).substr(std::strlen("/sys"));
  char text[512];
  std::snprintf(text, sizeof text,
                "P: %s/hidraw/hidraw%d\n"
                "N: hidraw%d\n"
                "E: SUBSYSTEM=hidraw\n"
                "E: DEVNAME=/dev/hidraw%d\n"
                "L: device=../../\n",
                hid_path.c_str(), index, index, index);
  umockdev_testbed_add_from_string(tb, text, nullptr);
  g_free(hid);
  g_free(intf);
  g_free(usb);
}

UmockdevSpaceMouse::~UmockdevSpaceMouse() {
  umockdev_testbed_detach_ioctl(testbed_.get(), devnode_.c_str(), nullptr);
  g_object_unref(handler_);
}

void UmockdevSpaceMouse::push(std::vector<std::uint8_t> report) {
  std::lock_guard lock(mutex_);
  reports_.push_back(std::move(report));
}

void UmockdevSpaceMouse::vanish() {
  std::lock_guard lock(mutex_);
  gone_ = true;
}

std::size_t UmockdevSpaceMouse::pending() const {
  std::lock_guard lock(mutex_);
  return reports_.size();
}

int UmockdevSpaceMouse::on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, void* p) {
  auto* self = static_cast<UmockdevSpaceMouse*>(p);
  const unsigned long request = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  if (request == HIDIOCGRDESCSIZE) {
    UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(int), nullptr);
    const int size = static_cast<int>(self->descriptor_.size());
    std::memcpy(d->data, &size, sizeof size);
    umockdev_ioctl_data_unref(d);
    umockdev_ioctl_client_complete(client, 0, 0);
    return TRUE;
  }
  if (request == HIDIOCGRDESC) {
    UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(hidraw_report_descriptor), nullptr);
    auto* desc = reinterpret_cast<hidraw_report_descriptor*>(d->data);
    desc->size = static_cast<__u32>(self->descriptor_.size());
    std::memcpy(desc->value, self->descriptor_.data(), self->descriptor_.size());
    umockdev_ioctl_data_unref(d);
    umockdev_ioctl_client_complete(client, 0, 0);
    return TRUE;
  }
  if (request == HIDIOCGRAWINFO) {
    UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(hidraw_devinfo), nullptr);
    auto* info = reinterpret_cast<hidraw_devinfo*>(d->data);
    info->bustype = 3;  // BUS_USB
    info->vendor = static_cast<__s16>(self->vendor_id_);
    info->product = static_cast<__s16>(self->product_id_);
    umockdev_ioctl_data_unref(d);
    umockdev_ioctl_client_complete(client, 0, 0);
    return TRUE;
  }
  return FALSE;
}

int UmockdevSpaceMouse::on_read(UMockdevIoctlBase*, UMockdevIoctlClient* client, void* p) {
  auto* self = static_cast<UmockdevSpaceMouse*>(p);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  std::vector<std::uint8_t> report;
  {
    std::lock_guard lock(self->mutex_);
    if (self->gone_) {
      umockdev_ioctl_client_complete(client, -1, ENODEV);
      return TRUE;
    }
    if (self->reports_.empty()) {  // hidraw with O_NONBLOCK semantics
      umockdev_ioctl_client_complete(client, -1, EAGAIN);
      return TRUE;
    }
    report = std::move(self->reports_.front());
    self->reports_.pop_front();
  }
  // hidraw delivers one whole report per read(), cut to the caller's length
  const std::size_t n = std::min(report.size(), static_cast<std::size_t>(arg->data_len));
  std::memcpy(arg->data, report.data(), n);
  umockdev_ioctl_client_complete(client, static_cast<long>(n), 0);
  return TRUE;
}

}  // namespace graspsim::haptics::hw::test
