// SpaceMouse report parsing (docs/references.md section 6; ids and axis flags from spacenavd's
// device table, src/dev.c; report 0x1c as the SpaceMouse Enterprise's report descriptor declares
// it: six 16-bit Button usages, an array).
#include "haptics/hw/spacemouse_report.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace graspsim::haptics::hw {
namespace {

constexpr SpaceMouseModel kModels[] = {
    {0x046d, 0xc603, "SpaceMouse Plus XT", false},
    {0x046d, 0xc605, "CADMan"},
    {0x046d, 0xc606, "SpaceMouse Classic", false},
    {0x046d, 0xc621, "SpaceBall 5000"},
    {0x046d, 0xc623, "SpaceTraveler"},
    {0x046d, 0xc625, "SpacePilot"},
    {0x046d, 0xc626, "SpaceNavigator"},
    {0x046d, 0xc627, "SpaceExplorer"},
    {0x046d, 0xc628, "SpaceNavigator for Notebooks"},
    {0x046d, 0xc629, "SpacePilot Pro"},
    {0x046d, 0xc62b, "SpaceMouse Pro"},
    {0x046d, 0xc640, "NuLOOQ", false},
    {0x256f, 0xc62e, "SpaceMouse Wireless (cable)"},
    {0x256f, 0xc62f, "SpaceMouse Wireless (receiver)"},
    {0x256f, 0xc631, "SpaceMouse Pro Wireless (cable)"},
    {0x256f, 0xc632, "SpaceMouse Pro Wireless (receiver)"},
    {0x256f, 0xc633, "SpaceMouse Enterprise"},
    {0x256f, 0xc635, "SpaceMouse Compact"},
    {0x256f, 0xc636, "SpaceMouse Module"},
    {0x256f, 0xc638, "SpaceMouse Pro Wireless (Bluetooth)"},
    {0x256f, 0xc63a, "SpaceMouse Wireless (Bluetooth)"},
    {0x256f, 0xc652, "3Dconnexion Universal Receiver"},
};

std::int16_t le16(const std::uint8_t* p) { return static_cast<std::int16_t>(p[0] | (p[1] << 8)); }

}  // namespace

const SpaceMouseModel* find_spacemouse_model(std::uint16_t vid, std::uint16_t pid) {
  for (const auto& m : kModels)
    if (m.vendor_id == vid && m.product_id == pid) return &m;
  return nullptr;
}
std::optional<SpaceMouseIdentity> identify_spacemouse(std::uint16_t vid, std::uint16_t pid) {
  if (const SpaceMouseModel* m = find_spacemouse_model(vid, pid)) return SpaceMouseIdentity{std::string(m->name), m->swap_negate_yz, false};
  if (vid != 0x256f) return std::nullopt;
  char name[40];
  std::snprintf(name, sizeof name, "3Dconnexion device 256f:%04x", pid);
  return SpaceMouseIdentity{name, true, true};
}

std::size_t spacemouse_model_count() { return std::size(kModels); }
const SpaceMouseModel& spacemouse_model(std::size_t i) { return kModels[i]; }

SpaceMouseReport apply_spacemouse_report(const std::uint8_t* r, std::size_t size, SpaceMouseRaw& s) {
  if (size < 1) return SpaceMouseReport::malformed;
  switch (r[0]) {
    case 1:
      if (size >= 13) {
        for (int i = 0; i < 3; ++i) s.translation[i] = le16(r + 1 + 2 * i);
        for (int i = 0; i < 3; ++i) s.rotation[i] = le16(r + 7 + 2 * i);
        return SpaceMouseReport::translation_rotation;
      }
      if (size < 7) return SpaceMouseReport::malformed;
      for (int i = 0; i < 3; ++i) s.translation[i] = le16(r + 1 + 2 * i);
      return SpaceMouseReport::translation;
    case 2:
      if (size < 7) return SpaceMouseReport::malformed;
      for (int i = 0; i < 3; ++i) s.rotation[i] = le16(r + 1 + 2 * i);
      return SpaceMouseReport::rotation;
    case 3: {
      if (size < 2) return SpaceMouseReport::malformed;
      std::uint32_t b = 0;
      for (std::size_t i = 1; i < size && i <= 4; ++i) b |= static_cast<std::uint32_t>(r[i]) << (8 * (i - 1));
      s.buttons = b;
      return SpaceMouseReport::buttons;
    }
    case 0x1c: {
      if (size < 3) return SpaceMouseReport::malformed;
      s.held_usages.fill(0);  // the array names every usage held: the rest are released
      for (std::size_t k = 0; k < s.held_usages.size() && 2 * k + 3 <= size; ++k)  // entry k: bytes 1 + 2k, 2 + 2k
        s.held_usages[k] = static_cast<std::uint16_t>(r[1 + 2 * k] | (r[2 + 2 * k] << 8));
      return SpaceMouseReport::button_codes;
    }
    default: return SpaceMouseReport::ignored;
  }
}

std::uint32_t spacemouse_buttons(const SpaceMouseRaw& raw, std::span<const SpaceMouseKey> keys) {
  std::uint32_t out = 0;
  const auto hold = [&](std::uint16_t usage) {
    const int i = spacemouse_key_index(keys, usage);
    if (i >= 0 && i < 32) out |= 1u << i;
  };
  for (std::uint16_t u = 1; u <= 32; ++u)
    if ((raw.buttons >> (u - 1)) & 1u) hold(u);
  for (const std::uint16_t u : raw.held_usages)
    if (u != 0) hold(u);
  return out;
}

SpaceMouseAxes normalise_spacemouse(const SpaceMouseRaw& raw, bool swap_negate_yz, int dead_band) {
  auto norm = [dead_band](std::int16_t c) {
    if (std::abs(int{c}) <= dead_band) return 0.0;
    return std::clamp(static_cast<double>(c) / kSpaceMouseFullScale, -1.0, 1.0);
  };
  SpaceMouseAxes a;
  for (int i = 0; i < 3; ++i) {
    a.translation[i] = norm(raw.translation[i]);
    a.rotation[i] = norm(raw.rotation[i]);
  }
  if (swap_negate_yz) {
    for (auto* v : {&a.translation, &a.rotation}) {
      const double y = (*v)[1], z = (*v)[2];
      (*v)[1] = -z;
      (*v)[2] = -y;
    }
  }
  return a;
}

}  // namespace graspsim::haptics::hw
