// The soft-synergy hand's posture under contact (soft_hand.hpp).
#include "avatar/soft_hand.hpp"

#include <algorithm>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "avatar/linalg.hpp"

namespace graspsim::avatar {

void soft_posture(const HandModel& model, const Pose& wrist, const JointVector& q_reference, const JointVector& q_at_contacts,
                  std::span<const SegmentContact> contacts, const SoftHandSettings& settings, SoftHandResult& out) {
  const int n = static_cast<int>(std::min<std::size_t>(contacts.size(), kMaxSegmentContacts));
  out.contacts = n;
  out.force_n.fill(0.0);
  const double compliance = 1.0 / settings.joint_stiffness_n_m_per_rad;  // K_q^-1, the same every joint
  // A's rows, n_i^T J_i in the palm frame (J in the world is R J, and n^T R J = (R^T n)^T J);
  // a contact acts only on its finger's four joints, so a row is four numbers and its finger
  std::array<Eigen::Matrix<double, 1, kJointsPerFinger>, kMaxSegmentContacts> rows;
  std::array<int, kMaxSegmentContacts> finger_of{};
  const glm::dquat to_palm = glm::conjugate(wrist.orientation);
  for (int i = 0; i < n; ++i) {
    const SegmentContact& c = contacts[static_cast<std::size_t>(i)];
    rows[static_cast<std::size_t>(i)].setZero();
    finger_of[static_cast<std::size_t>(i)] = -1;
    if (c.slot >= kFingerCount * kBonesPerFinger) continue;  // the palm follows no joint
    const auto f = static_cast<Finger>(c.slot / kBonesPerFinger);
    const auto bone = static_cast<Bone>(c.slot % kBonesPerFinger);
    const glm::dvec3 x = to_palm * (c.point_m - wrist.position_m), normal = to_palm * c.normal;
    const FingerJacobian j = bone_point_jacobian(model.skeleton, f, bone, finger_joints(q_at_contacts, f), x);
    rows[static_cast<std::size_t>(i)] = to_eigen(normal).transpose() * j;
    // a segment no joint moves along n (a long finger's metacarpal, fixed in the palm) is the palm's
    if (rows[static_cast<std::size_t>(i)].isZero(0.0)) continue;
    finger_of[static_cast<std::size_t>(i)] = finger_index(f);
  }
  // b = s + A (q_r - q_0); W = A K^-1 A^T (zero between contacts on different fingers)
  std::array<double, kMaxSegmentContacts> b{};
  for (int i = 0; i < n; ++i) {
    const int f = finger_of[static_cast<std::size_t>(i)];
    b[static_cast<std::size_t>(i)] = contacts[static_cast<std::size_t>(i)].separation_m;
    if (f < 0) {  // the palm's damper: the gap c_p / k_p ahead at its present rate
      b[static_cast<std::size_t>(i)] +=
          settings.palm_damping_n_s_per_m / settings.palm_stiffness_n_per_m * contacts[static_cast<std::size_t>(i)].separation_rate_m_per_s;
    } else {
      const auto dq = (q_reference - q_at_contacts).segment<kJointsPerFinger>(f * kJointsPerFinger);
      b[static_cast<std::size_t>(i)] += rows[static_cast<std::size_t>(i)].dot(dq);
    }
  }
  // projected Gauss-Seidel on w = b + W f >= 0, 0 <= f <= max, through each finger's joint
  // displacement u_f = K^-1 sum_k A_k^T f_k (W f's row i is A_i u_f), so a sweep costs four
  // numbers a contact, not a row of W. The palm follows no joint: it is a rigid plate on a
  // translational spring k_p (palm_stiffness_n_per_m), so its contacts share one displacement
  // u_p = sum_palm n_k f_k / k_p (W's palm block is n_i^T n_k / k_p): together they carry
  // k_p times the depth whatever the number of hull parts reporting it, a load that varies
  // continuously with the depth instead of switching between 0 and the bound.
  std::array<double, kMaxSegmentContacts> w_ii{};
  const double palm_compliance = 1.0 / settings.palm_stiffness_n_per_m;
  for (int i = 0; i < n; ++i) {
    w_ii[static_cast<std::size_t>(i)] = finger_of[static_cast<std::size_t>(i)] >= 0
                                            ? compliance * rows[static_cast<std::size_t>(i)].squaredNorm()
                                            : palm_compliance;  // n_i^T n_i / k_p, n_i unit
  }
  std::array<Eigen::Matrix<double, kJointsPerFinger, 1>, kFingerCount> u;
  for (auto& v : u) v.setZero();
  glm::dvec3& u_palm = out.palm_displacement_m;  // the palm's displacement (world), out of what it touches
  u_palm = glm::dvec3(0.0);
  std::array<double, kMaxSegmentContacts>& f = out.force_n;
  for (int sweep = 0; sweep < settings.sweeps; ++sweep) {
    for (int i = 0; i < n; ++i) {
      const int fi = finger_of[static_cast<std::size_t>(i)];
      double& force = f[static_cast<std::size_t>(i)];
      if (fi < 0) {
        const glm::dvec3& normal = contacts[static_cast<std::size_t>(i)].normal;
        const double w = b[static_cast<std::size_t>(i)] + glm::dot(normal, u_palm);
        const double next = std::clamp(force - w / palm_compliance, 0.0, settings.max_force_n);
        u_palm += (palm_compliance * (next - force)) * normal;
        force = next;
        continue;
      }
      const auto& row = rows[static_cast<std::size_t>(i)];
      const double w = b[static_cast<std::size_t>(i)] + row.dot(u[static_cast<std::size_t>(fi)]);
      const double wii = w_ii[static_cast<std::size_t>(i)];
      if (!(wii > 0.0)) continue;  // a contact the joints cannot move along: no force helps it
      const double next = std::clamp(force - w / wii, 0.0, settings.max_force_n);
      u[static_cast<std::size_t>(fi)] += (compliance * (next - force)) * row.transpose();
      force = next;
    }
  }
  // q = q_r + K^-1 A^T f, inside the ranges
  out.q = q_reference;
  for (int fi = 0; fi < kFingerCount; ++fi) out.q.segment<kJointsPerFinger>(fi * kJointsPerFinger) += u[static_cast<std::size_t>(fi)];
  out.q = out.q.cwiseMax(model.limits.lower_rad).cwiseMin(model.limits.upper_rad);
  // each gap at the posture shown, through the linearisation the forces were solved on
  for (int i = 0; i < n; ++i) {
    const int fi = finger_of[static_cast<std::size_t>(i)];
    double gap = contacts[static_cast<std::size_t>(i)].separation_m;
    if (fi >= 0) gap += rows[static_cast<std::size_t>(i)].dot((out.q - q_at_contacts).segment<kJointsPerFinger>(fi * kJointsPerFinger));
    else gap += glm::dot(contacts[static_cast<std::size_t>(i)].normal, u_palm);
    out.gap_m[static_cast<std::size_t>(i)] = gap;
    const double wii = w_ii[static_cast<std::size_t>(i)];
    out.unheld_n[static_cast<std::size_t>(i)] = fi >= 0 && gap < 0.0 && wii > 0.0 ? -gap / wii : 0.0;
  }
}

}  // namespace graspsim::avatar
