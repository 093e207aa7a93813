#include "haptics/hw/backends.hpp"

#include <charconv>
#include <stdexcept>

#include "haptics/hw/hidapi_transport.hpp"
#include "haptics/hw/libusb_transport.hpp"

namespace graspsim::haptics::hw {

std::vector<HardwareDevice> describe_falcons() {
  std::vector<HardwareDevice> out;
  const auto list = list_falcon_usb();
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back({"falcon:" + std::to_string(i), "Novint Falcon at " + list[i].describe()});
  return out;
}

std::vector<std::string> enumerate_falcons() {
  std::vector<std::string> names;
  for (auto& d : describe_falcons()) names.push_back(d.name);
  return names;
}

std::vector<HardwareDevice> describe_spacemice() {
  std::vector<HardwareDevice> out;
  const auto list = list_spacemice();
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back({"spacemouse:" + std::to_string(i), "3Dconnexion " + list[i].model + " at " + list[i].path});
  return out;
}

std::vector<std::string> enumerate_spacemice() {
  std::vector<std::string> names;
  for (auto& d : describe_spacemice()) names.push_back(d.name);
  return names;
}

std::size_t parse_device_index(std::string_view name, std::string_view backend) {
  const auto bad = [&] {
    return std::invalid_argument("device name '" + std::string(name) + "': expected '" + std::string(backend) +
                                 ":N' with N a number, e.g. '" + std::string(backend) + ":0'");
  };
  if (name.size() <= backend.size() + 1 || name.substr(0, backend.size()) != backend || name[backend.size()] != ':')
    throw bad();
  const std::string_view digits = name.substr(backend.size() + 1);
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (ec != std::errc() || end != digits.data() + digits.size()) throw bad();
  return index;
}

std::unique_ptr<Device> make_falcon(std::string_view name, FalconOptions options) {
  const std::size_t index = parse_device_index(name, "falcon");
  std::string n(name);
  return std::make_unique<FalconDevice>(n, [index, n] { return open_falcon_usb(index, n); }, std::move(options));
}

std::unique_ptr<Device> make_spacemouse(std::string_view name, SpaceMouseOptions options) {
  const std::size_t index = parse_device_index(name, "spacemouse");
  std::string n(name);
  return std::make_unique<SpaceMouseDevice>(
      n,
      [index, n]() -> std::unique_ptr<HidTransport> {
        const auto list = list_spacemice();
        if (index >= list.size())
          throw DeviceError(n + ": no such SpaceMouse (" + std::to_string(list.size()) +
                            " connected): plug it in, or run `graspsim devices` to see the names");
        return open_hid_path(list[index].path, n);
      },
      options);
}

}  // namespace graspsim::haptics::hw
