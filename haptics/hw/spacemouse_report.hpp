#pragma once
// 3Dconnexion SpaceMouse HID input reports (docs/references.md section 6; report layout as handled
// by spacenavd and the Linux hid-generic driver). Pure, allocation-free.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "haptics/hw/spacemouse_keys.hpp"

namespace graspsim::haptics::hw {

/// One model the backend recognises by USB vendor and product id, with its axis map.
struct SpaceMouseModel {
  std::uint16_t vendor_id;
  std::uint16_t product_id;
  std::string_view name;
  /// Y and Z swapped and negated into the output convention, as spacenavd's device table has
  /// it (DF_SWAPYZ | DF_INVYZ): every model but the Plus XT, the Classic and the NuLOOQ.
  bool swap_negate_yz = true;
};

/// The known models (046d Logitech-era and 256f 3Dconnexion ids); nullptr when unknown.
const SpaceMouseModel* find_spacemouse_model(std::uint16_t vendor_id, std::uint16_t product_id);
/// What a connected device is taken for.
struct SpaceMouseIdentity {
  std::string name;            ///< "SpaceNavigator", or "3Dconnexion device 256f:c6ff"
  bool swap_negate_yz = true;  ///< the model's axis map
  bool generic = false;        ///< a 3Dconnexion product id the table does not know
};
/// The table's model, or for a 3Dconnexion (256f) product id not in it the generic layout of
/// the newer models (newer products exist); nothing for another vendor's unknown id.
std::optional<SpaceMouseIdentity> identify_spacemouse(std::uint16_t vendor_id, std::uint16_t product_id);
std::size_t spacemouse_model_count();
const SpaceMouseModel& spacemouse_model(std::size_t i);

inline constexpr double kSpaceMouseFullScale = 350.0;  ///< raw counts at full deflection, about

/// The newest state of the puck in raw counts, in the device's own axes (before any convention).
struct SpaceMouseRaw {
  std::array<std::int16_t, 3> translation{0, 0, 0};  ///< X, Y, Z
  std::array<std::int16_t, 3> rotation{0, 0, 0};     ///< Rx, Ry, Rz
  std::uint32_t buttons = 0;  ///< report 3: a bitmap, bit i = Button usage i + 1
  /// Report 0x1c (Enterprise): the Button usages held, up to six, 0 = none.
  std::array<std::uint16_t, 6> held_usages{};
};

enum class SpaceMouseReport : std::uint8_t {
  translation,           ///< report 1 with 3 axes (older models)
  translation_rotation,  ///< report 1 with all 6 axes (13 bytes; newer models)
  rotation,              ///< report 2
  buttons,               ///< report 3
  button_codes,          ///< report 0x1c: up to six little-endian 16-bit Button usages held
  ignored,               ///< another report id (LEDs, battery...)
  malformed              // a known id with too few bytes
};

/// Applies one input report (report id first, as hidraw delivers it) to state.
SpaceMouseReport apply_spacemouse_report(const std::uint8_t* report, std::size_t size, SpaceMouseRaw& state);

/// DeviceSample::buttons from both button reports: each usage held, through `keys` (a model's
/// key map, spacemouse_keys.hpp), or as bit usage - 1 when the model has none.
std::uint32_t spacemouse_buttons(const SpaceMouseRaw& raw, std::span<const SpaceMouseKey> keys);

/// Axes in the output convention: X kept, Y and Z swapped and negated (spacenavd's convention
/// for most models), each divided by the full scale and clamped to [-1, 1]; counts within the
/// dead band read 0.
struct SpaceMouseAxes {
  std::array<double, 3> translation{0, 0, 0};
  std::array<double, 3> rotation{0, 0, 0};
};
SpaceMouseAxes normalise_spacemouse(const SpaceMouseRaw& raw, bool swap_negate_yz = true, int dead_band_counts = 8);

}  // namespace graspsim::haptics::hw
