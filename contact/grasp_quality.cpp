// The grasp wrench space of a set of contacts (Ferrari & Canny 1992): each contact's primitive
// wrenches at unit normal force, their union (L1) and the Minkowski sum of each contact's
// (L-infinity), and the two hulls' measures (grasp_hull.cpp).
#include "contact/grasp_quality.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

namespace graspsim::contact {
namespace {

constexpr std::size_t kDim = 6;

// A tangent of the unit normal fixed in the object's frame: the object axis least aligned with the
// normal, less its normal part. An axis wins only by more than 1e-9 so that a grasp turned as a
// whole picks the same axis despite rounding (a tie, as for a normal along an axis, goes to the
// lower index either way).
glm::dvec3 object_tangent(const glm::dvec3& n_object) {
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::abs(n_object[a]) < std::abs(n_object[axis]) - 1e-9) axis = a;
  }
  glm::dvec3 e(0.0);
  e[axis] = 1.0;
  return glm::normalize(e - n_object * n_object[axis]);
}

void put_wrench(const glm::dvec3& f, const glm::dvec3& arm, const glm::dvec3& extra_torque, double rho, double* out) {
  const glm::dvec3 tau = (glm::cross(arm, f) + extra_torque) / rho;
  const double w[kDim] = {f.x, f.y, f.z, tau.x, tau.y, tau.z};
  for (std::size_t i = 0; i < kDim; ++i) out[i] = w[i];
}

void check_settings(const GraspObject& object, int cone_edges) {
  if (cone_edges < 3 || cone_edges > 64) {
    throw std::invalid_argument("grasp quality: cone_edges " + std::to_string(cone_edges) + " is outside 3 to 64 (8 is the usual)");
  }
  const double rho = object.characteristic_length_m;
  if (!(rho > 0.0) || !std::isfinite(rho)) {
    throw std::invalid_argument("grasp quality: the characteristic length " + std::to_string(rho) +
                                " m is not positive and finite (give the object's bounding radius)");
  }
}

}  // namespace

std::size_t primitive_count(const GraspContact& c, int cone_edges) {
  return static_cast<std::size_t>(cone_edges) + (c.torsion_m > 0.0 ? 2 : 0);
}

void primitive_wrenches(const GraspContact& c, const GraspObject& object, int cone_edges, std::span<double> out) {
  const glm::dvec3 n = c.normal;
  const glm::dvec3 n_object = glm::conjugate(object.orientation) * n;
  const glm::dvec3 t1 = object.orientation * object_tangent(n_object);
  const glm::dvec3 t2 = glm::cross(n, t1);
  const glm::dvec3 arm = c.point_m - object.centre_of_mass_m;
  const double rho = object.characteristic_length_m;
  double* w = out.data();
  // the pyramid of m edges inscribed in the cone |f_t| <= mu f_n, the finger pushing along -n
  for (int j = 0; j < cone_edges; ++j) {
    const double theta = 2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(cone_edges);
    const glm::dvec3 f = -n + c.mu * (std::cos(theta) * t1 + std::sin(theta) * t2);
    put_wrench(f, arm, glm::dvec3(0.0), rho, w);
    w += kDim;
  }
  // the soft finger's torsion, |tau_n| <= gamma f_n, linearised by its two extremes (Barbagli et al.)
  if (c.torsion_m > 0.0) {
    for (const double s : {1.0, -1.0}) {
      put_wrench(-n, arm, s * c.torsion_m * n, rho, w);
      w += kDim;
    }
  }
}

std::size_t minkowski_point_count(std::span<const GraspContact> contacts, int cone_edges) {
  std::size_t total = 1;
  for (const GraspContact& c : contacts) {
    const std::size_t k = primitive_count(c, cone_edges) + 1;
    if (total > std::numeric_limits<std::size_t>::max() / k) return std::numeric_limits<std::size_t>::max();
    total *= k;
  }
  return total;
}

GraspQuality grasp_quality(std::span<const GraspContact> contacts, const GraspObject& object, const GraspQualitySettings& settings) {
  check_settings(object, settings.cone_edges);
  GraspQuality out;
  if (contacts.size() < 2) return out;
  // L1: the union of every contact's primitives (the normal forces sum to at most 1)
  std::vector<std::vector<double>> per_contact;
  per_contact.reserve(contacts.size());
  std::vector<double> all;
  for (const GraspContact& c : contacts) {
    std::vector<double> w(primitive_count(c, settings.cone_edges) * kDim);
    primitive_wrenches(c, object, settings.cone_edges, w);
    all.insert(all.end(), w.begin(), w.end());
    per_contact.push_back(std::move(w));
  }
  const HullMeasures l1 = hull_measures_6d(all);
  out.epsilon_l1 = l1.epsilon;
  out.volume_l1 = l1.volume;
  // L-infinity: each normal force at most 1, so each contact's set is its primitives and the
  // origin (a contact may push less than its bound); the sum of one point of each set
  if (minkowski_point_count(contacts, settings.cone_edges) > settings.max_minkowski_points) {
    out.linf_too_large = true;
    out.epsilon_linf = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  std::vector<double> sums(kDim, 0.0), next;
  for (const std::vector<double>& w : per_contact) {
    next.clear();
    for (std::size_t a = 0; a < sums.size(); a += kDim) {
      next.insert(next.end(), sums.begin() + static_cast<std::ptrdiff_t>(a), sums.begin() + static_cast<std::ptrdiff_t>(a + kDim));
      for (std::size_t b = 0; b < w.size(); b += kDim) {
        for (std::size_t i = 0; i < kDim; ++i) next.push_back(sums[a + i] + w[b + i]);
      }
    }
    sums.swap(next);
  }
  out.epsilon_linf = hull_measures_6d(sums).epsilon;
  return out;
}

}  // namespace graspsim::contact
