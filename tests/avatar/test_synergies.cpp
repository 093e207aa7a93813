// Synergies: loading, the data-to-skeleton conventions, and the reconciled joint ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <numbers>

#include <utility>
#include <vector>

#include "avatar/evaluation.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(AvatarSynergies, LoadsTheSantelloData) {
  const SynergyData& d = test::santello();
  EXPECT_DOUBLE_EQ(d.mean_rad[0], -0.9825865685);
  EXPECT_DOUBLE_EQ(d.components(19, 14), 0.01096594675);
  // the properties data/hand/README.md states: middle abduction is zero, DIP = 2/3 PIP
  EXPECT_EQ(d.components.row(joint_index(Finger::middle, 0)).norm(), 0.0);
  for (Finger f : {Finger::index, Finger::middle, Finger::ring, Finger::pinky})
    EXPECT_LT((d.components.row(joint_index(f, 3)) - 2.0 / 3.0 * d.components.row(joint_index(f, 2))).norm(), 1e-8);
}

TEST(AvatarSynergies, PostureIsMeanPlusSz) {
  const HandModel m = test::model(Side::right, 3);
  SynergyVector z(3);
  z << 0.3, -0.2, 0.1;
  const JointVector q = synergy_posture(m, z);
  const SynergyData& d = test::santello();
  for (int j = 0; j < kJointCount; ++j) {
    const double data_q = d.mean_rad[j] + d.components.row(j).head(3).dot(z);
    EXPECT_NEAR(q[j], m.mapping.sign[j] * data_q + m.mapping.offset_rad[j], 1e-14) << joint_name(j);
  }
}

TEST(AvatarSynergies, MeanPostureLiesInsideEveryRange) {
  for (Side side : {Side::right, Side::left}) {
    const HandModel m = test::model(side, 15);
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_LT(m.limits.lower_rad[j], m.mean_rad[j]) << joint_name(j);
      EXPECT_GT(m.limits.upper_rad[j], m.mean_rad[j]) << joint_name(j);
    }
  }
}

TEST(AvatarSynergies, LongFingerRangesAreTable2AsWritten) {
  const HandModel m = test::model(Side::right, 2);
  const double abd[5] = {0, 15, 12, 10, 12};
  for (Finger f : {Finger::index, Finger::middle, Finger::ring, Finger::pinky}) {
    const int i = finger_index(f);
    EXPECT_NEAR(m.limits.lower_rad[joint_index(f, 0)], -abd[i] * kDeg, 1e-12);
    EXPECT_NEAR(m.limits.upper_rad[joint_index(f, 0)], abd[i] * kDeg, 1e-12);
    EXPECT_NEAR(m.limits.upper_rad[joint_index(f, 1)], 90 * kDeg, 1e-12);
    EXPECT_NEAR(m.limits.upper_rad[joint_index(f, 2)], 110 * kDeg, 1e-12);
    EXPECT_NEAR(m.limits.upper_rad[joint_index(f, 3)], 90 * kDeg, 1e-12);
    for (int k = 1; k < 4; ++k) EXPECT_EQ(m.limits.lower_rad[joint_index(f, k)], 0.0);
  }
}

// The data's abduction is the angle of a finger relative to the middle finger. After the
// mapping, the skeleton's proximal phalanges must show exactly that angle in the palm plane.
TEST(AvatarSynergies, AbductionIsRelativeToTheMiddleFingerGeometrically) {
  const HandModel m = test::model(Side::right, 2);
  auto heading = [&](Finger f) {
    const auto j = joint_positions(m.skeleton, f, finger_joints(m.mean_rad, f));
    const glm::dvec3 d = j[1] - j[0];  // MCP -> PIP
    return std::atan2(-d.x, d.y);  // positive toward the thumb (-x)
  };
  const SynergyData& d = test::santello();
  for (Finger f : {Finger::index, Finger::ring, Finger::pinky}) {
    // a flexed finger's planar heading is still its abduction: flexion turns within the plane
    // that contains the abduction direction and the palm normal
    EXPECT_NEAR(heading(f) - heading(Finger::middle), d.mean_rad[joint_index(f, 0)], 1e-12) << finger_name(f);
  }
}

TEST(AvatarSynergies, ThumbMeanOpposesTheIndex) {
  // The thumb mapping must put the mean thumb tip on the palmar side, in front of the palm,
  // with a grasp aperture to the index tip of a few centimetres.
  const HandModel m = test::model(Side::right, 2);
  const glm::dvec3 t = fingertip(m, Finger::thumb, m.mean_rad);
  const glm::dvec3 i = fingertip(m, Finger::index, m.mean_rad);
  EXPECT_LT(t.z, -0.05);
  EXPECT_GT(t.y, 0.03);
  EXPECT_LT(glm::length(t - i), 0.08);
  // and the first synergy opens thumb and index together (Santello: pc1 opens the hand)
  SynergyVector z(2);
  z << 1.0, 0.0;
  const JointVector open = synergy_posture(m, z);
  EXPECT_GT(glm::length(fingertip(m, Finger::thumb, open) - fingertip(m, Finger::index, open)), glm::length(t - i));
}

TEST(AvatarSynergies, BadInputIsRejectedWithItsPlace) {
  EXPECT_THROW(test::model(Side::right, 0), std::invalid_argument);
  EXPECT_THROW(test::model(Side::right, 16), std::invalid_argument);
  const std::string path = "bad_synergies.csv";
  const std::string text =
      "joint,mean_rad,pc1,pc2,pc3,pc4,pc5,pc6,pc7,pc8,pc9,pc10,pc11,pc12,pc13,pc14,pc15\n"
      "thumb_tm_abd,abc,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  try {
    parse_synergy_csv(text, path);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_synergy_csv("", "empty.csv"), std::invalid_argument);
}

// The cell reader is std::from_chars, as every number reader in graspsim: strtod (std::stod)
// would read "0x10" as 16 and follow the locale's decimal point.
TEST(AvatarSynergies, CellsAreDecimalNumbersOnly) {
  const std::string header = "joint,mean_rad,pc1,pc2,pc3,pc4,pc5,pc6,pc7,pc8,pc9,pc10,pc11,pc12,pc13,pc14,pc15\n";
  const auto message = [&](const std::string& cell) {
    try {
      parse_synergy_csv(header + "thumb_tm_abd," + cell + ",0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n", "cells.csv");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("0x10").find("'0x10' is not a number"), std::string::npos) << message("0x10");
  EXPECT_NE(message("1e999").find("'1e999' is not a finite number"), std::string::npos) << message("1e999");
  EXPECT_NE(message("nan").find("'nan' is not a finite number"), std::string::npos) << message("nan");
  // A well-formed cell, padded as spreadsheets write it, reads and the file fails only later.
  EXPECT_NE(message(" -0.5\r").find("found 1 joint rows"), std::string::npos) << message(" -0.5\r");
}

// hand evaluate's progress line: one call per synergy count, in order, with the rows so far.
TEST(AvatarSynergies, EvaluationReportsProgressPerSynergyCount) {
  std::vector<std::pair<int, int>> calls;
  const auto rows = evaluate_synergy_counts(Side::right, test::santello(), 2, 5, 1,
                                            [&](int done, int total) { calls.emplace_back(done, total); });
  ASSERT_EQ(rows.size(), 15u);
  ASSERT_EQ(calls.size(), 15u);
  for (int n = 0; n < 15; ++n) EXPECT_EQ(calls[static_cast<std::size_t>(n)], std::make_pair(n + 1, 15));
}

}  // namespace
}  // namespace graspsim::avatar
