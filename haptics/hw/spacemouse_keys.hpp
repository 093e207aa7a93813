#pragma once
// The keys of the SpaceMouse models whose HID button usages are sparse, numbered as spacenavd
// numbers them (its bnhack table, src/dev.c), so that button i of graspsim is button i of
// every spacenavd client. Pure data; no allocation.
#include <cstdint>
#include <span>
#include <string_view>

namespace graspsim::haptics::hw {

/// One key: the HID Button-page usage the device reports for it and the bit it sets in
/// DeviceSample::buttons.
struct SpaceMouseKey {
  std::uint16_t usage;
  std::uint8_t index;
  std::string_view label;  ///< as printed on the key
};

/// The SpaceMouse Enterprise's 31 keys. Its report 3 is a bitmap of usages 1 to 31 and its
/// report 0x1c an array of six 16-bit usages (0 = none) from 0 to 255; the keys above 31
/// (ENTER, DELETE, 11, 12, V1 to V3, TAB, SPACE) can only come in the array.
std::span<const SpaceMouseKey> spacemouse_enterprise_keys();

/// The key map of a model, or empty when its usages are its button numbers (bit u - 1).
std::span<const SpaceMouseKey> spacemouse_keys(std::uint16_t vendor_id, std::uint16_t product_id);

/// The bit of usage `usage` under `keys` (empty: usage - 1 for usages 1 to 32); -1 for none.
int spacemouse_key_index(std::span<const SpaceMouseKey> keys, std::uint16_t usage);

}  // namespace graspsim::haptics::hw
