#pragma once
// The glove backend as the registry sees it: its options, what is connected, creation.
#include <memory>
#include <vector>

#include "haptics/registry.hpp"
#include "scenes/program/glove_device.hpp"

namespace graspsim::haptics::hw {

/// The options the glove backend declares (register.cpp), with one line each.
std::vector<OptionInfo> glove_option_infos();

/// Reads port (or usb_id, a part of a /dev/serial/by-id name), baud, max_value,
/// full_brake_force_n, line_timeout_s, first_line_timeout_s and side; throws DeviceError naming
/// the key, its value and what it must be.
GloveOptions glove_options_from(const DeviceOptions& options);

/// Option finger (thumb .. pinky), else the index's finger (glove:0 the thumb .. glove:4 the
/// pinky); throws DeviceError otherwise.
int glove_finger_from(const DeviceOptions& options, int index);

/// With a port (or usb_id): that glove's five fingers, glove:0 to glove:4. Without: each
/// serial port with a stable name, to be named with option port=.
std::vector<DeviceInfo> describe_gloves(const DeviceOptions& options);

std::unique_ptr<Device> make_glove_finger(int index, const DeviceOptions& options);

/// Adds the "glove" backend to `registry` (after the other hardware backends).
void register_glove(Registry& registry);

}  // namespace graspsim::haptics::hw
