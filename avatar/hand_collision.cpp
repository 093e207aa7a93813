// The hand's capsules fitted to its skin (hand_collision.hpp).
#include "avatar/hand_collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "avatar/kinematics.hpp"

namespace graspsim::avatar {
namespace {

glm::dvec3 closest_on_segment(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& x) {
  const glm::dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(x - a, ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

// The capsule [a, b] of the radius that minimises the largest |dist - r| over the points: the
// midrange of their distances to the segment. Returns that largest error.
double minimax_radius(const std::vector<glm::dvec3>& points, const glm::dvec3& a, const glm::dvec3& b, double& radius) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const glm::dvec3& p : points) {
    const double d = glm::length(p - closest_on_segment(a, b, p));
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  radius = 0.5 * (lo + hi);
  return 0.5 * (hi - lo);
}

// Points of one segment, in its frame: the capsule's axis is their principal direction through
// their centroid; its ends are sought over where the points end along the axis, pulled in by up
// to its largest distance from the axis (a segment whose skin ends in a cap, the fingertip, is best fitted with the
// ends a radius inside; one cut off by its neighbours, with the ends at the cut), the minimax
// radius for each, and the best kept.
SegmentCapsule fit_capsule(const std::vector<glm::dvec3>& points) {
  SegmentCapsule c;
  c.vertex_count = points.size();
  if (points.size() < 4) return c;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const glm::dvec3& p : points) centroid += Eigen::Vector3d(p.x, p.y, p.z);
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const glm::dvec3& p : points) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d axis_e = eig.eigenvectors().col(2);  // the largest spread
  const glm::dvec3 axis(axis_e.x(), axis_e.y(), axis_e.z()), mid(centroid.x(), centroid.y(), centroid.z());
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
  for (const glm::dvec3& p : points) {
    const double t = glm::dot(p - mid, axis);
    t_lo = std::min(t_lo, t);
    t_hi = std::max(t_hi, t);
  }
  // the ends are pulled in by up to the points' largest distance from the axis (a cap's depth)
  double reach = 0.0;
  for (const glm::dvec3& p : points) {
    const glm::dvec3 d = p - mid;
    reach = std::max(reach, glm::length(d - glm::dot(d, axis) * axis));
  }
  const double r_mid = reach;
  const double half_length = 0.5 * (t_hi - t_lo);
  constexpr int kSteps = 16;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSteps; ++i) {
    for (int j = 0; j <= kSteps; ++j) {
      const double in_lo = std::min(r_mid * i / kSteps, half_length), in_hi = std::min(r_mid * j / kSteps, half_length);
      const glm::dvec3 a = mid + (t_lo + in_lo) * axis, b = mid + (t_hi - in_hi) * axis;
      double r = 0.0;
      const double e = minimax_radius(points, a, b, r);
      if (e < best) {
        best = e;
        c.a_m = a;
        c.b_m = b;
        c.radius_m = r;
      }
    }
  }
  c.present = true;
  c.max_error_m = best;
  double sum2 = 0.0;
  for (const glm::dvec3& p : points) {
    const double e = capsule_distance(c.a_m, c.b_m, c.radius_m, p);
    sum2 += e * e;
  }
  c.rms_error_m = std::sqrt(sum2 / static_cast<double>(points.size()));
  return c;
}

glm::dvec3 transform_point(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

}  // namespace

double capsule_distance(const glm::dvec3& a, const glm::dvec3& b, double radius, const glm::dvec3& x) {
  return glm::length(x - closest_on_segment(a, b, x)) - radius;
}

std::string segment_name(int slot) {
  if (slot == kPalmSlot) return "palm";
  static constexpr const char* kBone[kBonesPerFinger] = {"mc", "pp", "mp", "dp"};
  const auto f = static_cast<Finger>(slot / kBonesPerFinger);
  return std::string(finger_name(f)) + "." + kBone[slot % kBonesPerFinger];
}

std::array<std::vector<glm::dvec3>, kSkinSlots> segment_points(const HandMesh& mesh) {
  std::array<std::vector<glm::dvec3>, kSkinSlots> points;
  for (std::size_t i = 0; i < mesh.rest_positions_m.size(); ++i) {
    const auto& w = mesh.vertex_weights[i];
    const auto heaviest = static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
    const int slot = mesh.vertex_slots[i][heaviest];
    // into the segment's frame at rest: H_b(rest)^-1 v (the palm's frame is the palm frame)
    points[static_cast<std::size_t>(slot)].push_back(transform_point(mesh.rest_inverse[static_cast<std::size_t>(slot)], mesh.rest_positions_m[i]));
  }
  return points;
}

HandCollision fit_hand_collision(const HandMesh& mesh) {
  const auto points = segment_points(mesh);
  HandCollision out;
  for (int s = 0; s < kSkinSlots; ++s) out.segments[static_cast<std::size_t>(s)] = fit_capsule(points[static_cast<std::size_t>(s)]);
  return out;
}

void world_capsules(const HandCollision& collision, const Skeleton& skeleton, const JointVector& q, const Pose& wrist,
                    std::array<WorldCapsule, kSkinSlots>& out) {
  BoneTransforms h;
  bone_transforms(skeleton, q, h);
  for (int s = 0; s < kSkinSlots; ++s) {
    const SegmentCapsule& c = collision.segments[static_cast<std::size_t>(s)];
    WorldCapsule& w = out[static_cast<std::size_t>(s)];
    if (!c.present) {
      w = {wrist.position_m, wrist.position_m, 0.0};
      continue;
    }
    glm::dvec3 a = c.a_m, b = c.b_m;
    if (s < kPalmSlot) {
      const Transform& t = h[static_cast<std::size_t>(s)];
      const Eigen::Vector3d ea = t * Eigen::Vector3d(a.x, a.y, a.z), eb = t * Eigen::Vector3d(b.x, b.y, b.z);
      a = {ea.x(), ea.y(), ea.z()};
      b = {eb.x(), eb.y(), eb.z()};
    }
    w = {wrist.position_m + wrist.orientation * a, wrist.position_m + wrist.orientation * b, c.radius_m};
  }
}

}  // namespace graspsim::avatar
