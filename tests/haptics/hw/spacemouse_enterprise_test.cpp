// The SpaceMouse Enterprise's 31 keys, with report bytes laid out as its real report descriptor
// declares them: report 3 a bitmap of Button usages 1 to 31, report 0x1c an array of six 16-bit
// Button usages. Nine keys (ENTER, DELETE, 11, 12, V1 to V3, TAB, SPACE) have usages above 32
// and were dropped; every key now sets the bit spacenavd gives it.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "haptics/hw/spacemouse_keys.hpp"
#include "haptics/hw/spacemouse_report.hpp"
#include "tests/haptics/hw/hid_descriptor.hpp"
#include "tests/haptics/hw/spacemouse_descriptors.hpp"

namespace graspsim::haptics::hw {
namespace {

constexpr std::uint16_t kButtonPage = 0x09;

struct EnterpriseReports {
  std::vector<test::HidInputField> fields = test::hid_input_fields(test::kSpaceMouseEnterpriseDescriptor);
  const test::HidInputField* bitmap = nullptr;  // report 3's Button bits
  const test::HidInputField* array = nullptr;   // report 0x1c's Button usages
  EnterpriseReports() {
    for (const auto& f : fields) {
      if (f.usage_page != kButtonPage || f.constant) continue;
      (f.array ? array : bitmap) = &f;
    }
  }
  std::vector<std::uint8_t> empty(std::uint8_t id) const {
    std::vector<std::uint8_t> r(test::hid_input_report_bytes(fields, id), 0);
    r[0] = id;
    return r;
  }
  // the report 3 of these usages held (each within the bitmap's range)
  std::vector<std::uint8_t> bits(const std::vector<std::uint16_t>& usages) const {
    auto r = empty(bitmap->report_id);
    for (std::uint16_t u : usages) test::hid_put(r, *bitmap, u - bitmap->usage_min, 1);
    return r;
  }
  // the report 0x1c of these usages held, up to its six entries
  std::vector<std::uint8_t> listed(const std::vector<std::uint16_t>& usages) const {
    auto r = empty(array->report_id);
    for (unsigned k = 0; k < usages.size(); ++k) test::hid_put(r, *array, k, usages[k] - array->usage_min);
    return r;
  }
};

std::uint32_t held_after(const std::vector<std::vector<std::uint8_t>>& reports) {
  SpaceMouseRaw raw;
  for (const auto& r : reports) EXPECT_NE(apply_spacemouse_report(r.data(), r.size(), raw), SpaceMouseReport::malformed);
  return spacemouse_buttons(raw, spacemouse_keys(0x256f, 0xc633));
}

TEST(SpaceMouseEnterprise, TheDescriptorDeclaresTheReportsTheDecoderReads) {
  const EnterpriseReports e;
  ASSERT_NE(e.bitmap, nullptr);
  ASSERT_NE(e.array, nullptr);
  EXPECT_EQ(test::hid_input_report_bytes(e.fields, 1), 13u);  // six 16-bit axes in one report
  EXPECT_EQ(e.bitmap->report_id, 3);
  EXPECT_EQ(e.bitmap->usage_min, 1u);
  EXPECT_EQ(e.bitmap->usage_max, 31u);
  EXPECT_EQ(test::hid_input_report_bytes(e.fields, 3), 5u);
  EXPECT_EQ(e.array->report_id, 0x1c);
  EXPECT_EQ(e.array->bits, 16u);
  EXPECT_EQ(e.array->count, 6u);
  EXPECT_EQ(e.array->usage_max, 255u);
  EXPECT_EQ(test::hid_input_report_bytes(e.fields, 0x1c), 13u);
  SpaceMouseRaw raw;
  auto axes = e.empty(1);
  axes[1] = 0x5e;  // X = 350, full scale
  axes[2] = 0x01;
  EXPECT_EQ(apply_spacemouse_report(axes.data(), axes.size(), raw), SpaceMouseReport::translation_rotation);
  EXPECT_EQ(raw.translation[0], 350);
}

TEST(SpaceMouseEnterprise, EveryKeySetsItsOwnBitThroughEitherReport) {
  const EnterpriseReports e;
  const auto keys = spacemouse_enterprise_keys();
  ASSERT_EQ(keys.size(), 31u);
  std::set<int> bits_seen;
  int above_32 = 0;
  for (const SpaceMouseKey& k : keys) {
    const std::uint32_t bit = 1u << k.index;
    ASSERT_LE(k.usage, e.array->usage_max) << k.label;
    EXPECT_EQ(held_after({e.listed({k.usage})}), bit) << k.label << " in report 0x1c";
    if (k.usage <= e.bitmap->usage_max) {
      EXPECT_EQ(held_after({e.bits({k.usage})}), bit) << k.label << " in report 3";
    } else {
      ++above_32;
    }
    // released: an empty array and an empty bitmap hold nothing
    EXPECT_EQ(held_after({e.listed({k.usage}), e.listed({}), e.bits({})}), 0u) << k.label;
    bits_seen.insert(k.index);
  }
  EXPECT_EQ(above_32, 9);
  EXPECT_EQ(bits_seen.size(), 31u);
  EXPECT_EQ(*bits_seen.rbegin(), 30);
}

TEST(SpaceMouseEnterprise, KeysHeldTogetherAddUpAcrossBothReports) {
  const EnterpriseReports e;
  // ENTER, DELETE, 11, 12, V1, SPACE in the array; MENU, 1 and ISO in the bitmap
  const std::uint32_t got = held_after({e.listed({36, 37, 77, 78, 103, 176}), e.bits({1, 13, 11})});
  EXPECT_EQ(got, (1u << 23) | (1u << 24) | (1u << 10) | (1u << 11) | (1u << 27) | (1u << 26) | (1u << 12) |
                     (1u << 0) | (1u << 30));
  // TAB, V2, V3 in place of them: the array names all that is held, the rest is released
  EXPECT_EQ(held_after({e.listed({36, 37, 77, 78, 103, 176}), e.listed({175, 104, 105})}),
            (1u << 25) | (1u << 28) | (1u << 29));
  // a usage the device has no key for sets nothing
  EXPECT_EQ(held_after({e.listed({4, 200})}), 0u);
}

// Without a key map (every other model) a usage u is bit u - 1, as far as 32 bits go.
TEST(SpaceMouseEnterprise, OtherModelsKeepTheirUsagesAsButtonNumbers) {
  SpaceMouseRaw raw;
  const std::uint8_t listed[] = {0x1c, 5, 0, 12, 0, 33, 0, 0, 0, 0, 0, 0, 0};
  apply_spacemouse_report(listed, sizeof listed, raw);
  const std::uint8_t menu[] = {3, 0x01, 0x00};
  apply_spacemouse_report(menu, sizeof menu, raw);
  EXPECT_TRUE(spacemouse_keys(0x256f, 0xc62b).empty());
  EXPECT_EQ(spacemouse_buttons(raw, {}), 1u | (1u << 4) | (1u << 11));
}

}  // namespace
}  // namespace graspsim::haptics::hw
