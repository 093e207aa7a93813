// The hardware backends as registry entries: names, declared options, enumeration, creation.
#include "haptics/hw/register.hpp"

#include <string>
#include <vector>

#include "haptics/hw/backends.hpp"

namespace graspsim::haptics::hw {
namespace {

std::vector<DeviceInfo> as_device_infos(const std::vector<HardwareDevice>& found, const char* backend) {
  std::vector<DeviceInfo> out;
  for (const HardwareDevice& d : found) out.push_back({d.name, backend, d.description});
  return out;
}

}  // namespace

void register_backends(Registry& registry) {
  registry.add({"falcon",
                "Novint Falcon over libusb; option firmware=PATH (Novint's file) when it is not loaded yet",
                {{"firmware", "path of Novint's firmware file, loaded when the Falcon has none resident"},
                 {"homing_timeout_s", "how long home() waits for the handle to be moved out and in, s; default 30"}},
                [](const DeviceOptions&) { return as_device_infos(describe_falcons(), "falcon"); },
                [](int index, const DeviceOptions& o) {
                  return make_falcon("falcon:" + std::to_string(index), falcon_options_from(o));
                }});
  registry.add({"spacemouse",
                "3Dconnexion SpaceMouse over hidapi (6-DoF input, no force); options control=position|rate",
                {{"control", "position (deflection is an offset) or rate (deflection is a velocity); default rate"},
                 {"range_m", "position control: offset at full deflection, m; default 0.05"},
                 {"speed_m_per_s", "rate control: speed at full deflection, m/s; default 0.1"},
                 {"workspace_radius_m", "rate control: the point stays within this sphere, m; default 0.15"},
                 {"swap_yz", "true or false: swap and negate y and z; default: the model's own axis map"}},
                [](const DeviceOptions&) { return as_device_infos(describe_spacemice(), "spacemouse"); },
                [](int index, const DeviceOptions& o) {
                  return make_spacemouse("spacemouse:" + std::to_string(index), spacemouse_options_from(o));
                }});
  // the glove is registered by the program (scenes/program/glove_backend.hpp): its fingertips
  // come from the avatar's hand, which haptics does not know
}

}  // namespace graspsim::haptics::hw
