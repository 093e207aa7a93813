#pragma once
// Plugs the hardware backends into the core registry (haptics/registry.hpp): "falcon" and
// "spacemouse". Header-only on purpose: it is compiled into graspsim_haptics's registry.cpp,
// so graspsim_haptics_hw never depends on graspsim_haptics (no link cycle).
#include <string>
#include <type_traits>
#include <vector>

#include "haptics/hw/backends.hpp"
#include "haptics/registry.hpp"

namespace graspsim::haptics::hw {

static_assert(std::is_same_v<HardwareOptions, DeviceOptions>, "the option maps must stay one type");

namespace detail {
inline std::vector<DeviceInfo> as_device_infos(const std::vector<HardwareDevice>& found, const char* backend) {
  std::vector<DeviceInfo> out;
  for (const HardwareDevice& d : found) out.push_back({d.name, backend, d.description});
  return out;
}
}  // namespace detail

inline void register_backends(Registry& registry) {
  registry.add({"falcon",
                "Novint Falcon over libusb; option firmware=PATH (Novint's file) when it is not loaded yet",
                [](const DeviceOptions&) { return detail::as_device_infos(describe_falcons(), "falcon"); },
                [](int index, const DeviceOptions& o) {
                  return make_falcon("falcon:" + std::to_string(index), falcon_options_from(o));
                }});
  registry.add({"spacemouse",
                "3Dconnexion SpaceMouse over hidapi (6-DoF input, no force); options control=position|rate",
                [](const DeviceOptions&) { return detail::as_device_infos(describe_spacemice(), "spacemouse"); },
                [](int index, const DeviceOptions& o) {
                  return make_spacemouse("spacemouse:" + std::to_string(index), spacemouse_options_from(o));
                }});
}

}  // namespace graspsim::haptics::hw
