#include "haptics/hw/hidapi_transport.hpp"

#include <hidapi.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "haptics/device.hpp"
#include "haptics/hw/spacemouse_report.hpp"

namespace graspsim::haptics::hw {
namespace {

constexpr unsigned short kUsagePageGenericDesktop = 0x01;
constexpr unsigned short kUsageMultiAxis = 0x08;

class HidapiTransport final : public HidTransport {
 public:
  HidapiTransport(hid_device* d, std::uint16_t vid, std::uint16_t pid) : dev_(d), vid_(vid), pid_(pid) {}
  std::uint16_t vendor_id() const override { return vid_; }
  std::uint16_t product_id() const override { return pid_; }
  ~HidapiTransport() override { hid_close(dev_); }
  IoResult read_report(std::uint8_t* data, std::size_t capacity, int timeout_ms) override {
    const int n = hid_read_timeout(dev_, data, capacity, timeout_ms);
    if (n > 0) return {IoStatus::ok, static_cast<std::size_t>(n)};
    if (n == 0) return {IoStatus::timeout, 0};
    // hidraw reads fail only when the node goes away (ENODEV, POLLHUP)
    return {IoStatus::no_device, 0};
  }

 private:
  hid_device* dev_;
  std::uint16_t vid_, pid_;
};

// hidapi speaks wchar_t; its messages are ASCII
std::string narrow(const wchar_t* w) {
  std::string out;
  for (; w != nullptr && *w != L'\0' && out.size() < 200; ++w) out.push_back(*w < 0x80 ? static_cast<char>(*w) : '?');
  return out;
}

}  // namespace

std::string describe_hid_open_failure(std::string_view name, const std::string& path, int e, std::string_view said) {
  std::string out = std::string(name) + ": cannot open " + path + " (";
  if (e == 0) return out + "hidapi: " + (said.empty() ? std::string("no reason given") : std::string(said)) +
                     "): replug the SpaceMouse and retry";
  out += std::strerror(e);
  out += "): ";
  switch (e) {
    case EACCES:
    case EPERM:
      return out + "no permission on the hidraw node: add a udev rule for 3Dconnexion devices "
                   "(KERNEL==\"hidraw*\", ATTRS{idVendor}==\"256f\", MODE=\"0660\", GROUP=\"plugdev\"; 046d for the "
                   "older models), be a member of that group, and replug it";
    case ENOENT:
    case ENODEV:
    case ENXIO:
      return out + "the node went away (unplugged) after it was listed: plug it back in and retry";
    case EBUSY:
      return out + "another program holds the node: close it and retry";
    default:
      return out + "replug the SpaceMouse and retry";
  }
}

std::vector<HidDeviceInfo> list_spacemice() {
  std::vector<HidDeviceInfo> out;
  if (hid_init() != 0) throw DeviceError("spacemouse: hidapi could not start (hid_init failed)");
  for (unsigned short vendor : {0x046d, 0x256f}) {
    hid_device_info* all = hid_enumerate(vendor, 0);
    for (hid_device_info* d = all; d; d = d->next) {
      const auto id = identify_spacemouse(d->vendor_id, d->product_id);
      if (!id || !d->path) continue;
      // a receiver exposes several interfaces: keep the multi-axis one (usage 0 = unknown)
      const bool multi_axis = d->usage_page == 0 || (d->usage_page == kUsagePageGenericDesktop && d->usage == kUsageMultiAxis);
      if (!multi_axis) continue;
      out.push_back({d->path, d->vendor_id, d->product_id, id->name, id->generic});
    }
    hid_free_enumeration(all);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
  out.erase(std::unique(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path == b.path; }), out.end());
  return out;
}

std::unique_ptr<HidTransport> open_hid_path(const std::string& path, std::string_view name, std::uint16_t vid,
                                            std::uint16_t pid) {
  if (hid_init() != 0) throw DeviceError(std::string(name) + ": hidapi could not start");
  // hidapi's hidraw backend opens the node read-write; doing so first tells errno, which its
  // own error text (hid_error) does not always keep
  const int probe = ::open(path.c_str(), O_RDWR | O_CLOEXEC | O_NONBLOCK);
  if (probe < 0) throw DeviceError(describe_hid_open_failure(name, path, errno, ""));
  ::close(probe);
  hid_device* d = hid_open_path(path.c_str());
  if (!d) throw DeviceError(describe_hid_open_failure(name, path, 0, narrow(hid_error(nullptr))));
  return std::make_unique<HidapiTransport>(d, vid, pid);
}

}  // namespace graspsim::haptics::hw
