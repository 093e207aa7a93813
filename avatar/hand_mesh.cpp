// Linear blend skinning of the fitted hand (seed paper eq. 2); fitting is in hand_mesh_fit.cpp.
#include "avatar/hand_mesh.hpp"

#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "avatar/kinematics.hpp"

namespace graspsim::avatar {

HandJointNames HandJointNames::webxr() {
  HandJointNames n;
  n.wrist = "wrist";
  n.fingers[0] = {"thumb-metacarpal", "thumb-phalanx-proximal", "", "thumb-phalanx-distal", "thumb-tip"};
  for (Finger f : {Finger::index, Finger::middle, Finger::ring, Finger::pinky}) {
    const std::string p = std::string(finger_name(f)) + "-finger-";
    n.fingers[static_cast<std::size_t>(finger_index(f))] = {p + "metacarpal", p + "phalanx-proximal",
                                                            p + "phalanx-intermediate", p + "phalanx-distal", p + "tip"};
  }
  return n;
}

SkinnedHand make_skinned_hand(const HandMesh& mesh) {
  SkinnedHand s;
  s.positions_m.resize(mesh.rest_positions_m.size());
  s.normals.resize(mesh.rest_normals.size());
  return s;
}

namespace {

// Two doubles in one SSE2 register (GCC / Clang vector extension): element-wise IEEE mul and add,
// so the bits are those of the scalar code, on every x86-64.
typedef double Pair __attribute__((vector_size(16)));

// A slot's K as the blend needs it: rows 0 and 1 of each column paired, row 2 alone.
struct SlotMatrix {
  Pair xy[4];
  double z[4];
};

}  // namespace

void skin_hand(const HandMesh& mesh, const JointVector& q, const Pose& wrist, SkinnedHand& out) {
  BoneTransforms h;
  bone_transforms(mesh.skeleton, q, h);
  // K_b = T(wrist) R(wrist) H_b(q) H_b(rest)^-1
  const glm::dmat4 palm = glm::mat4_cast(wrist.orientation);
  const glm::dvec3& wrist_m = wrist.position_m;
  std::array<SlotMatrix, kSkinSlots> k;
  for (int b = 0; b < kSkinSlots; ++b) {
    glm::dmat4 m = mesh.rest_inverse[static_cast<std::size_t>(b)];
    if (b < kPalmSlot) {
      glm::dmat4 hb(1.0);
      const Transform& t = h[static_cast<std::size_t>(b)];
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) hb[c][r] = t.matrix()(r, c);
      m = hb * m;
    }
    m = palm * m;
    m[3][0] += wrist_m.x;
    m[3][1] += wrist_m.y;
    m[3][2] += wrist_m.z;
    out.slot_matrices[static_cast<std::size_t>(b)] = m;
    for (int c = 0; c < 4; ++c) {
      k[static_cast<std::size_t>(b)].xy[c] = Pair{m[c][0], m[c][1]};
      k[static_cast<std::size_t>(b)].z[c] = m[c][2];
    }
  }
  const std::size_t n = mesh.rest_positions_m.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& slots = mesh.vertex_slots[i];
    const auto& w = mesh.vertex_weights[i];
    // M = sum_c w_c K_c over the vertex's influences, packed first by load_hand_mesh
    SlotMatrix m;
    {
      const SlotMatrix& k0 = k[slots[0]];
      const Pair w0 = Pair{w[0], w[0]};
      for (int c = 0; c < 4; ++c) {
        m.xy[c] = w0 * k0.xy[c];
        m.z[c] = w[0] * k0.z[c];
      }
    }
    for (std::size_t c = 1; c < 4 && w[c] != 0.0; ++c) {
      const SlotMatrix& kc = k[slots[c]];
      const Pair wc = Pair{w[c], w[c]};
      for (int e = 0; e < 4; ++e) {
        m.xy[e] += wc * kc.xy[e];
        m.z[e] += w[c] * kc.z[e];
      }
    }
    const glm::dvec3& v = mesh.rest_positions_m[i];
    const Pair xy = m.xy[0] * Pair{v.x, v.x} + m.xy[1] * Pair{v.y, v.y} + m.xy[2] * Pair{v.z, v.z} + m.xy[3];
    out.positions_m[i] = {xy[0], xy[1], m.z[0] * v.x + m.z[1] * v.y + m.z[2] * v.z + m.z[3]};
    const glm::dvec3& n0 = mesh.rest_normals[i];
    // cof(M) n = n.x (b x c) + n.y (c x a) + n.z (a x b), a, b, c the columns of M's 3 x 3 part
    const glm::dvec3 a(m.xy[0][0], m.xy[0][1], m.z[0]), b(m.xy[1][0], m.xy[1][1], m.z[1]), c(m.xy[2][0], m.xy[2][1], m.z[2]);
    const glm::dvec3 nn = n0.x * glm::cross(b, c) + n0.y * glm::cross(c, a) + n0.z * glm::cross(a, b);
    out.normals[i] = nn * (1.0 / std::sqrt(nn.x * nn.x + nn.y * nn.y + nn.z * nn.z));
  }
}

std::optional<double> ray_mesh_distance(const std::vector<glm::dvec3>& positions,
                                        const std::vector<std::uint32_t>& triangles, const glm::dvec3& origin,
                                        const glm::dvec3& dir) {
  std::optional<double> best;
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const glm::dvec3& p0 = positions[triangles[t]];
    const glm::dvec3 e1 = positions[triangles[t + 1]] - p0, e2 = positions[triangles[t + 2]] - p0;
    const glm::dvec3 pv = glm::cross(dir, e2);
    const double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-18) continue;  // parallel to the triangle
    const double inv = 1.0 / det;
    const glm::dvec3 s = origin - p0;
    const double u = glm::dot(s, pv) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const glm::dvec3 qv = glm::cross(s, e1);
    const double v = glm::dot(dir, qv) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double dist = glm::dot(e2, qv) * inv;
    if (dist > 1e-9 && (!best || dist < *best)) best = dist;
  }
  return best;
}

}  // namespace graspsim::avatar
