#include "haptics/hw/libusb_transport.hpp"

#include <libusb.h>

#include <algorithm>
#include <mutex>

#include "haptics/device.hpp"

namespace graspsim::haptics::hw {
namespace {

constexpr unsigned char kEndpointOut = 0x02;
constexpr unsigned char kEndpointIn = 0x81;
constexpr int kInterface = 0;
constexpr std::size_t kMaxTransfer = 512;
constexpr std::uint8_t kFtdiRequestOut = 0x40;  // vendor request, to the device, no data

// One libusb context for all Falcons of the process, alive while any transport uses it.
// Throws DeviceError when libusb cannot start.
std::shared_ptr<libusb_context> shared_context(std::string_view who) {
  static std::mutex mutex;
  static std::weak_ptr<libusb_context> weak;
  std::lock_guard lock(mutex);
  if (auto ctx = weak.lock()) return ctx;
  libusb_context* raw = nullptr;
  const int rc = libusb_init(&raw);
  if (rc != 0)
    throw DeviceError(std::string(who) + ": libusb could not start (" + libusb_error_name(rc) +
                      "): is USB available here (/dev/bus/usb, /sys/bus/usb)?");
  std::shared_ptr<libusb_context> ctx(raw, [](libusb_context* c) { libusb_exit(c); });
  weak = ctx;
  return ctx;
}

IoStatus map_error(int rc) {
  if (rc >= 0) return IoStatus::ok;
  if (rc == LIBUSB_ERROR_NO_DEVICE) return IoStatus::no_device;
  if (rc == LIBUSB_ERROR_TIMEOUT) return IoStatus::timeout;
  return IoStatus::error;
}

UsbLocation locate(libusb_device* d) {
  UsbLocation loc;
  loc.bus = libusb_get_bus_number(d);
  loc.address = libusb_get_device_address(d);
  std::uint8_t ports[8];
  const int n = libusb_get_port_numbers(d, ports, 8);
  for (int i = 0; i < n; ++i) loc.ports.push_back(ports[i]);
  return loc;
}

bool before(const UsbLocation& a, const UsbLocation& b) {
  if (a.bus != b.bus) return a.bus < b.bus;
  if (a.ports != b.ports) return a.ports < b.ports;
  return a.address < b.address;
}

// The Falcons of one device list, sorted; the list keeps them referenced.
std::vector<std::pair<UsbLocation, libusb_device*>> falcons_in(libusb_device** list, ssize_t n) {
  std::vector<std::pair<UsbLocation, libusb_device*>> out;
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor desc{};
    if (libusb_get_device_descriptor(list[i], &desc) != 0) continue;
    if (desc.idVendor == kFalconVendorId && desc.idProduct == kFalconProductId) out.emplace_back(locate(list[i]), list[i]);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return before(a.first, b.first); });
  return out;
}

void LIBUSB_CALL mark_done(libusb_transfer* t) { *static_cast<int*>(t->user_data) = 1; }

class LibusbTransport final : public UsbTransport {
 public:
  LibusbTransport(std::shared_ptr<libusb_context> ctx, libusb_device_handle* h)
      : ctx_(std::move(ctx)), handle_(h), out_(libusb_alloc_transfer(0)), in_(libusb_alloc_transfer(0)) {
    libusb_fill_bulk_transfer(out_, handle_, kEndpointOut, nullptr, 0, mark_done, &out_done_, 0);
    libusb_fill_bulk_transfer(in_, handle_, kEndpointIn, nullptr, 0, mark_done, &in_done_, 0);
  }
  ~LibusbTransport() override {
    libusb_free_transfer(out_);
    libusb_free_transfer(in_);
    libusb_release_interface(handle_, kInterface);
    libusb_close(handle_);
  }

  IoResult bulk_write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) override {
    // libusb does not write to an OUT buffer; the cast only satisfies its C signature
    return run(out_, out_done_, const_cast<std::uint8_t*>(data), size, timeout_ms);
  }
  IoResult bulk_read(std::uint8_t* data, std::size_t capacity, unsigned timeout_ms) override {
    return run(in_, in_done_, data, std::min(capacity, kMaxTransfer), timeout_ms);
  }
  IoStatus ftdi_control(std::uint8_t request, std::uint16_t value, std::uint16_t index) override {
    const int rc = libusb_control_transfer(handle_, kFtdiRequestOut, request, value, index, nullptr, 0, 200);
    return map_error(rc);
  }

 private:
  IoResult run(libusb_transfer* t, int& done, std::uint8_t* data, std::size_t size, unsigned timeout_ms) {
    t->buffer = data;
    t->length = static_cast<int>(size);
    t->timeout = std::max(1u, timeout_ms);  // 0 would mean "forever" to libusb
    t->actual_length = 0;
    done = 0;
    const int rc = libusb_submit_transfer(t);
    if (rc != 0) return {map_error(rc) == IoStatus::ok ? IoStatus::error : map_error(rc), 0};
    while (!done) {
      const int e = libusb_handle_events_completed(ctx_.get(), &done);
      if (e < 0 && e != LIBUSB_ERROR_INTERRUPTED) {
        libusb_cancel_transfer(t);
        while (!done) libusb_handle_events_completed(ctx_.get(), &done);
        return {IoStatus::error, 0};
      }
    }
    const std::size_t n = static_cast<std::size_t>(std::max(0, t->actual_length));
    switch (t->status) {
      case LIBUSB_TRANSFER_COMPLETED: return {IoStatus::ok, n};
      case LIBUSB_TRANSFER_TIMED_OUT: return {IoStatus::timeout, n};
      case LIBUSB_TRANSFER_NO_DEVICE: return {IoStatus::no_device, n};
      default: return {IoStatus::error, n};
    }
  }

  std::shared_ptr<libusb_context> ctx_;
  libusb_device_handle* handle_;
  libusb_transfer* out_;
  libusb_transfer* in_;
  int out_done_ = 0, in_done_ = 0;
};

}  // namespace

UsbFailure usb_failure_of(int e) {
  switch (e) {
    case LIBUSB_ERROR_BUSY: return UsbFailure::busy;
    case LIBUSB_ERROR_ACCESS: return UsbFailure::access;
    case LIBUSB_ERROR_NO_DEVICE:
    case LIBUSB_ERROR_NOT_FOUND: return UsbFailure::not_found;
    default: return UsbFailure::other;
  }
}

std::string describe_falcon_usb_failure(std::string_view who, std::string_view step, std::string_view where, int e) {
  std::string fix;
  switch (usb_failure_of(e)) {
    case UsbFailure::busy:
      fix = "another program holds its interface (a second graspsim, libnifalcon, Novint's driver): close it and retry";
      break;
    case UsbFailure::access:
      fix = "no permission on its USB node: add a udev rule for 0403:cb48 (MODE=\"0660\", GROUP=\"plugdev\"), "
            "be a member of that group, and replug it";
      break;
    case UsbFailure::not_found:
      fix = step == "claim" ? "it went away or has no interface 0 (is it a Falcon? see `lsusb -v -d 0403:cb48`): "
                              "replug it and retry"
                            : "it went away (unplugged or reset) after it was listed: plug it back in and retry";
      break;
    case UsbFailure::other:
      fix = "replug it and retry; if it persists, LIBUSB_DEBUG=4 shows what libusb tried";
      break;
  }
  return std::string(who) + ": cannot " + std::string(step) + " the Falcon at " + std::string(where) + " (" +
         libusb_error_name(e) + ": " + libusb_strerror(e) + "): " + fix;
}

std::string UsbLocation::describe() const {
  std::string s = "bus ";
  s += std::to_string(bus);
  s += " port ";
  for (std::size_t i = 0; i < ports.size(); ++i) {
    if (i > 0) s.push_back('.');
    s += std::to_string(ports[i]);
  }
  if (ports.empty()) s.push_back('?');
  s += " (address ";
  s += std::to_string(address);
  s.push_back(')');
  return s;
}

std::vector<UsbLocation> list_falcon_usb() {
  auto ctx = shared_context("falcon");
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx.get(), &list);
  if (n < 0) throw DeviceError(std::string("falcon: cannot list USB devices: ") + libusb_error_name(static_cast<int>(n)));
  std::vector<UsbLocation> out;
  for (auto& f : falcons_in(list, n)) out.push_back(f.first);
  libusb_free_device_list(list, 1);
  return out;
}

std::unique_ptr<UsbTransport> open_falcon_usb(std::size_t index, std::string_view name) {
  const std::string who(name);
  auto ctx = shared_context(who);
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx.get(), &list);
  if (n < 0) throw DeviceError(who + ": cannot list USB devices: " + libusb_error_name(static_cast<int>(n)));
  const auto falcons = falcons_in(list, n);
  if (index >= falcons.size()) {
    libusb_free_device_list(list, 1);
    throw DeviceError(who + ": no such Falcon (" + std::to_string(falcons.size()) +
                      " connected): plug it in, or run `graspsim devices` to see the names");
  }
  libusb_device_handle* h = nullptr;
  const int rc = libusb_open(falcons[index].second, &h);
  const std::string where = falcons[index].first.describe();
  libusb_free_device_list(list, 1);
  if (rc != 0) throw DeviceError(describe_falcon_usb_failure(who, "open", where, rc));
  libusb_set_auto_detach_kernel_driver(h, 1);  // ftdi_sio would otherwise hold the interface
  const int claim = libusb_claim_interface(h, kInterface);
  if (claim != 0) {
    libusb_close(h);
    throw DeviceError(describe_falcon_usb_failure(who, "claim", where, claim));
  }
  return std::make_unique<LibusbTransport>(std::move(ctx), h);
}

}  // namespace graspsim::haptics::hw
