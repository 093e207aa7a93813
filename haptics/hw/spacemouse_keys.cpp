// SpaceMouse key maps. The Enterprise's usages are those its report descriptor declares (report
// 3: Button usages 1 to 31 as bits; report 0x1c: an array of Button usages); the order is
// spacenavd's (src/dev.c, bnhack_sment, whose codes are Linux's BTN_MISC + usage - 1).
#include "haptics/hw/spacemouse_keys.hpp"

#include <iterator>

namespace graspsim::haptics::hw {
namespace {

constexpr SpaceMouseKey kEnterpriseKeys[] = {
    {13, 0, "1"},       {14, 1, "2"},      {15, 2, "3"},     {16, 3, "4"},       {17, 4, "5"},
    {18, 5, "6"},       {19, 6, "7"},      {20, 7, "8"},     {21, 8, "9"},       {22, 9, "10"},
    {77, 10, "11"},     {78, 11, "12"},    {1, 12, "MENU"},  {2, 13, "FIT"},     {3, 14, "T"},
    {5, 15, "R"},       {6, 16, "F"},      {9, 17, "ROLL"},  {23, 18, "ESC"},    {24, 19, "ALT"},
    {25, 20, "SHIFT"},  {26, 21, "CTRL"},  {27, 22, "LOCK"}, {36, 23, "ENTER"},  {37, 24, "DELETE"},
    {175, 25, "TAB"},   {176, 26, "SPACE"}, {103, 27, "V1"}, {104, 28, "V2"},    {105, 29, "V3"},
    {11, 30, "ISO"},
};

}  // namespace

std::span<const SpaceMouseKey> spacemouse_enterprise_keys() { return kEnterpriseKeys; }

std::span<const SpaceMouseKey> spacemouse_keys(std::uint16_t vendor_id, std::uint16_t product_id) {
  if (vendor_id == 0x256f && product_id == 0xc633) return kEnterpriseKeys;
  return {};
}

int spacemouse_key_index(std::span<const SpaceMouseKey> keys, std::uint16_t usage) {
  if (keys.empty()) return usage >= 1 && usage <= 32 ? usage - 1 : -1;
  for (const SpaceMouseKey& k : keys)
    if (k.usage == usage) return k.index;
  return -1;
}

}  // namespace graspsim::haptics::hw
