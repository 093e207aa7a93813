// The whole hand's collision shapes (issue 24): every segment within 2 mm of the skin it stands
// for, both hands and three scales, reported per segment; a hull's depth measure exact on a box.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "avatar/hand_collision.hpp"
#include "haptics/file_io.hpp"
#include "scenes/hand/hand_shapes.hpp"

namespace graspsim::scenes {
namespace {

avatar::HandMesh load(avatar::Side side, const avatar::HandModel& model) {
  const std::string name = std::string("hand/webxr-generic-hand/") + (side == avatar::Side::right ? "right" : "left") + ".glb";
  const std::string bytes = haptics::read_regular_file(std::string(GRASPSIM_DATA_DIR) + "/" + name, avatar::kMaxHandMeshBytes, "test data");
  return avatar::load_hand_mesh(bytes, name, model);
}

const avatar::SynergyData& santello() {
  static const avatar::SynergyData data = avatar::parse_synergy_csv(
      haptics::read_regular_file(std::string(GRASPSIM_DATA_DIR) + "/hand/santello_synergies.csv", avatar::kMaxSynergyCsvBytes, "test data"),
      "santello_synergies.csv");
  return data;
}

// A box of half extents (1, 2, 3) cm given by its 8 corners and a point 4 mm under its top face:
// the corners lie on the hull (depth 0), the point 4 mm deep, a point 1 cm above the top 1 cm out.
TEST(HandShapes, AHullsDepthIsTheDistanceToItsNearestFace) {
  avatar::HandMesh m;
  for (int i = 0; i < 8; ++i) m.rest_positions_m.push_back({(i & 1 ? 1 : -1) * 0.01, (i & 2 ? 1 : -1) * 0.02, (i & 4 ? 1 : -1) * 0.03});
  m.rest_positions_m.push_back({0.0, 0.0, 0.026});
  m.vertex_slots.assign(m.rest_positions_m.size(), {0, 0, 0, 0});
  m.vertex_weights.assign(m.rest_positions_m.size(), {1.0, 0.0, 0.0, 0.0});
  for (auto& r : m.rest_inverse) r = glm::dmat4(1.0);
  const SegmentShape s = fit_hand_shapes(m).segments[0];
  ASSERT_EQ(s.kind, SegmentShapeKind::hull);  // a box is no capsule within 2 mm
  EXPECT_NEAR(s.max_error_m, 0.004, 1e-12);
  ASSERT_EQ(s.hulls.size(), 1u);  // too few points to split
  EXPECT_NEAR(depth_inside(s.hulls[0], {0.0, 0.0, 0.04}), -0.01, 1e-12);
  EXPECT_NEAR(depth_inside(s.hulls[0], {0.01, 0.02, 0.03}), 0.0, 1e-12);
}

TEST(HandShapes, EverySegmentIsWithinTwoMillimetresOfItsSkin) {
  for (const avatar::Side side : {avatar::Side::right, avatar::Side::left}) {
    for (const double scale : {0.8, 1.0, 1.25}) {
      avatar::HandSize size;
      size.scale = scale;
      const avatar::HandModel model = avatar::build_hand_model(side, 6, santello(), size);
      const HandShapes shapes = fit_hand_shapes(load(side, model));
      std::printf("[ measured ] %s hand, scale %.2f: segment shape (vertices) max error mm (capsule's)\n",
                  side == avatar::Side::right ? "right" : "left", scale);
      int present = 0;
      for (int s = 0; s < avatar::kSkinSlots; ++s) {
        const SegmentShape& c = shapes.segments[static_cast<std::size_t>(s)];
        if (c.kind == SegmentShapeKind::none) continue;
        ++present;
        std::printf("    %-10s %-7s %zu (%4zu) %5.2f (%5.2f)\n", avatar::segment_name(s).c_str(),
                    c.kind == SegmentShapeKind::capsule ? "capsule" : "hulls", c.hulls.size(), c.vertex_count,
                    1e3 * c.max_error_m, 1e3 * c.capsule.max_error_m);
        EXPECT_LE(c.max_error_m, kSegmentToleranceM) << avatar::segment_name(s) << " scale " << scale;
      }
      EXPECT_EQ(present, avatar::kSkinSlots - 1) << "every segment but the thumb's absent middle phalanx";
    }
  }
}

}  // namespace
}  // namespace graspsim::scenes
