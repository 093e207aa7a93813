#pragma once
// The constant contact model: the proximity world's meshes, the bodies' materials and the
// fingers (one proxy each). Built once when the scene is loaded; the 1 kHz update only reads it.
#include <cstdint>
#include <vector>

#include "contact/material.hpp"
#include "contact/mesh.hpp"
#include "contact/proximity.hpp"
#include "contact/soft_finger.hpp"

namespace graspsim::contact {

/// One haptic fingertip: a finger proxy (Ruspini et al. 1997) of radius radius_m (0 gives the
/// point god-object of Zilles & Salisbury 1995), coupled to its device point by
/// F = k (x_p - x_d) + b (v_p - v_d).
///
/// Stability at 1 kHz (Colgate & Schenkel 1997): the sampled virtual wall is passive when the
/// device's own physical damping b_dev > k T / 2 + |b| with T = 1 ms. For an omega.3
/// (k = 5000 N/m usable) that asks b_dev > 2.5 Ns/m + b; keep k <= the device's rated stiffness
/// (Falcon 3000, Touch 400 N/m) and b small. The same spring also drives the touched body; on a
/// dynamic body it is solved with the body's response (contact/README.md, "Coupling"), so any
/// mass, inertia, k and b stay stable (explicitly, sqrt(k / m) T and b T / m had to stay below 2).
struct FingerSettings {
  double radius_m = 0.0;              ///< the proxy sphere's radius r, in [0, 1) m
  double stiffness_n_per_m = 1000.0;  ///< k of the coupling
  double damping_ns_per_m = 0.0;      ///< b of the coupling
  double hysteresis = 0.6;            ///< h of Harwin & Melder's re-stick rule, in (0, 1]
  std::uint32_t material = 0;         ///< index into the model's materials
  SoftFingerSettings soft;            ///< torsional friction about the contact normal
};

/// Everything the model is built from. body_mesh and body_material have one entry per body of
/// sim's model, in body id order (kNoMesh: the body cannot be touched).
struct ContactModelSettings {
  std::vector<TriangleMesh> meshes;                  ///< the distinct meshes, each in its body's frame
  /// Per mesh (the list may be shorter): the exact sphere or capsule that mesh tessellates, felt
  /// instead of its triangles (contact_settings_from_sim gives sim's round bodies theirs; radius 0:
  /// the triangles are the surface). Clear an entry when replacing its mesh with another shape.
  std::vector<RoundSurface> round_surfaces;
  std::vector<std::uint32_t> body_mesh;              ///< per body: index into meshes, or kNoMesh
  std::vector<std::uint32_t> body_material;          ///< per body: index into materials
  std::vector<Material> materials{Material{}};       ///< bodies' and fingers' materials
  std::vector<FrictionPairOverride> pair_overrides;  ///< pairs that do not use the combination rule
  std::vector<FingerSettings> fingers;               ///< one proxy each
  /// Gap kept between the proxy sphere and the surface. CHAI3D uses 1e-7 m; 1e-10 m keeps the
  /// force error k * skin at 5e-8 relative at 2 mm depth and is still ~1e6 ulps of a 0.1 m
  /// coordinate, far above the rounding of the projections.
  double skin_m = 1e-10;
};

class ContactModel {
 public:
  /// Throws std::invalid_argument naming the bad field and how to fix it.
  explicit ContactModel(ContactModelSettings settings);

  /// The meshes and their BVHs.
  const ProximityModel& proximity() const { return proximity_; }
  /// The settings it was built from, except the meshes, which moved into proximity().
  const ContactModelSettings& settings() const { return settings_; }
  /// One per sim body, in body id order.
  std::size_t body_count() const { return settings_.body_mesh.size(); }
  /// One proxy per finger.
  std::size_t finger_count() const { return settings_.fingers.size(); }
  /// Finger i's settings.
  const FingerSettings& finger(std::size_t i) const { return settings_.fingers[i]; }
  /// The friction between finger i and body b (combination rule in material.hpp).
  FrictionPair friction(std::size_t finger, std::uint32_t body) const {
    return pair_friction_[finger * body_count() + body];
  }

 private:
  static ContactModelSettings validated(ContactModelSettings settings);
  ContactModelSettings settings_;
  ProximityModel proximity_;
  std::vector<FrictionPair> pair_friction_;  // finger-major table
};

}  // namespace graspsim::contact
