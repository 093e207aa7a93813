#pragma once
// Grasp quality of a set of contacts on one object (Ferrari & Canny 1992, "Planning optimal
// grasps"): the grasp wrench space of the contacts' linearised friction cones, its epsilon (the
// radius of the largest ball about the origin inside it) in the L1 and L-infinity forms, and its
// volume. contact/README.md, "Grasp quality", says what is measured and in which units.
//
// Not for the 1 kHz tick: one evaluation builds a 6-D hull (CGAL) and allocates. The session
// evaluates it on the recording's writer thread or after the run (scenes/README.md).
#include <cstddef>
#include <span>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace graspsim::contact {

/// One contact on the object, world frame. Any contact (a haptic proxy today, a hand segment
/// later) is a point, a normal, a friction coefficient and an optional torsional coefficient.
struct GraspContact {
  glm::dvec3 point_m{0.0};  ///< where the force acts, on the object's surface
  /// Unit, from the object's surface out towards the finger (ProxyRecord::normal's convention):
  /// the finger pushes the object along -normal.
  glm::dvec3 normal{0.0};
  double mu = 0.0;          ///< Coulomb friction: |f_t| <= mu f_n
  /// The soft finger's gamma (m): |tau_n| <= gamma f_n about the normal (soft_finger.hpp); 0 for a
  /// point contact with friction.
  double torsion_m = 0.0;
};

/// The object the contacts hold.
struct GraspObject {
  glm::dvec3 centre_of_mass_m{0.0};  ///< world: the torques are taken about it
  /// Any object-fixed frame's orientation in the world: the cones' edges are placed in it, so
  /// that turning the whole grasp turns the linearised cones with it.
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
  /// rho (m): torques are divided by it, so that a grasp scaled as a whole scores the same. The
  /// session uses the object's bounding radius about its centre of mass.
  double characteristic_length_m = 1.0;
};

struct GraspQualitySettings {
  int cone_edges = 8;  ///< m: each friction cone is the pyramid of m edges inscribed in it (3 to 64)
  /// The L-infinity space is the Minkowski sum of the contacts' sets: prod_i (m_i + 1) points, m_i
  /// = m + 2 with torsion. Beyond this many it is not evaluated (epsilon_linf NaN,
  /// linf_too_large set): kMaxMinkowskiPoints.
  std::size_t max_minkowski_points = 1024;
};

/// The default limit on the L-infinity form's points (see GraspQualitySettings).
inline constexpr std::size_t kMaxMinkowskiPoints = 1024;

/// What one evaluation gives. Both epsilons are dimensionless: the wrench (f, tau / rho) the grasp
/// can resist in every direction per unit of normal force (L1: the contacts' normal forces sum to
/// 1; L-infinity: each is at most 1). 0 when the origin is not strictly inside the hull.
struct GraspQuality {
  double epsilon_l1 = 0.0;
  double epsilon_linf = 0.0;
  double volume_l1 = 0.0;     ///< the 6-D volume of the L1 hull (same units as epsilon^6)
  bool linf_too_large = false;  ///< the Minkowski sum exceeded max_minkowski_points: epsilon_linf NaN
};

/// The primitive wrenches (f, tau / rho) of one contact at unit normal force: the m cone edges,
/// and (-n, ...) with +-gamma n / rho added to the torque where torsion_m > 0. Writes
/// primitive_count() of them into out (6 doubles each).
std::size_t primitive_count(const GraspContact& c, int cone_edges);
void primitive_wrenches(const GraspContact& c, const GraspObject& object, int cone_edges, std::span<double> out);

/// Points of the L-infinity form's Minkowski sum: prod_i (primitive_count(c_i) + 1), or
/// SIZE_MAX when it overflows.
std::size_t minkowski_point_count(std::span<const GraspContact> contacts, int cone_edges);

/// The grasp's quality. Fewer than two contacts give zeros (a single contact cannot resist a
/// wrench in every direction). Throws std::invalid_argument for cone_edges outside 3 to 64 or a
/// characteristic length that is not positive and finite.
GraspQuality grasp_quality(std::span<const GraspContact> contacts, const GraspObject& object,
                           const GraspQualitySettings& settings = {});

/// The two measures of one convex hull of points in 6-D (rows of 6 doubles): the distance from the
/// origin to its nearest facet when the origin is strictly inside (else 0), and its volume (0 for a
/// hull that is not full-dimensional). CGAL's d-dimensional triangulation (grasp_hull.cpp).
struct HullMeasures {
  double epsilon = 0.0;
  double volume = 0.0;
};
HullMeasures hull_measures_6d(std::span<const double> points);

}  // namespace graspsim::contact
