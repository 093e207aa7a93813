#include "contact/contact_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace graspsim::contact {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("contact model: " + message);
}

bool finite_nonnegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

ContactModelSettings ContactModel::validated(ContactModelSettings s) {
  require(s.body_material.size() == s.body_mesh.size(),
          "body_material has " + std::to_string(s.body_material.size()) + " entries but body_mesh has " +
              std::to_string(s.body_mesh.size()) + "; give one material per body");
  require(!s.materials.empty(), "no materials; add at least one");
  for (std::size_t m = 0; m < s.materials.size(); ++m) {
    const Material& mat = s.materials[m];
    require(finite_nonnegative(mat.static_friction) && finite_nonnegative(mat.dynamic_friction),
            "material " + std::to_string(m) + " has a negative or non-finite friction coefficient");
  }
  for (std::size_t b = 0; b < s.body_material.size(); ++b) {
    require(s.body_material[b] < s.materials.size(),
            "body " + std::to_string(b) + " uses material " + std::to_string(s.body_material[b]) + " of " +
                std::to_string(s.materials.size()));
  }
  for (std::size_t i = 0; i < s.pair_overrides.size(); ++i) {
    const FrictionPairOverride& o = s.pair_overrides[i];
    const std::string where = "friction pair override " + std::to_string(i) + " (materials " +
                              std::to_string(o.material_a) + " and " + std::to_string(o.material_b) + ")";
    require(o.material_a < s.materials.size() && o.material_b < s.materials.size(),
            where + " names a material that does not exist (there are " + std::to_string(s.materials.size()) + ")");
    require(finite_nonnegative(o.friction.static_friction) && finite_nonnegative(o.friction.dynamic_friction),
            where + " has a negative or non-finite coefficient");
    // either order names the same pair: a second entry would be silently ignored
    for (std::size_t j = 0; j < i; ++j) {
      const FrictionPairOverride& e = s.pair_overrides[j];
      require(!((e.material_a == o.material_a && e.material_b == o.material_b) ||
                (e.material_a == o.material_b && e.material_b == o.material_a)),
              where + " repeats override " + std::to_string(j) + "; keep one entry per pair");
    }
  }
  for (std::size_t f = 0; f < s.fingers.size(); ++f) {
    const FingerSettings& fs = s.fingers[f];
    const std::string where = "finger " + std::to_string(f) + ": ";
    require(finite_nonnegative(fs.radius_m) && fs.radius_m < 1.0, where + "radius_m must be in [0, 1) m");
    require(std::isfinite(fs.stiffness_n_per_m) && fs.stiffness_n_per_m > 0.0,
            where + "stiffness_n_per_m must be positive (e.g. the device's rated 1000-5000 N/m)");
    require(finite_nonnegative(fs.damping_ns_per_m), where + "damping_ns_per_m must be >= 0");
    require(std::isfinite(fs.hysteresis) && fs.hysteresis > 0.0 && fs.hysteresis <= 1.0,
            where + "hysteresis must be in (0, 1] (0.6 is CHAI3D's)");
    require(fs.material < s.materials.size(), where + "material index out of range");
    require(finite_nonnegative(fs.soft.patch_coefficient), where + "soft.patch_coefficient must be >= 0");
    require(std::isfinite(fs.soft.patch_exponent) && fs.soft.patch_exponent >= 0.0 &&
                fs.soft.patch_exponent <= 1.0 / 3.0 + 1e-12,
            where + "soft.patch_exponent must be in [0, 1/3]");
    require(finite_nonnegative(fs.soft.torsional_stiffness_n_m_per_rad) &&
                finite_nonnegative(fs.soft.torsional_damping_n_m_s_per_rad),
            where + "torsional stiffness and damping must be >= 0");
  }
  // a graze may sink 4e-11 m (triangle_queries.cpp): the skin must be thicker than that
  require(std::isfinite(s.skin_m) && s.skin_m >= 1e-10 && s.skin_m < 1e-4, "skin_m must be in [1e-10, 1e-4) m");
  return s;
}

ContactModel::ContactModel(ContactModelSettings settings)
    : settings_(validated(std::move(settings))), proximity_(std::move(settings_.meshes), settings_.body_mesh, settings_.round_surfaces) {
  settings_.meshes.clear();  // they live in proximity() now: one copy of a large mesh, not two
  pair_friction_.resize(finger_count() * body_count());
  for (std::size_t f = 0; f < finger_count(); ++f) {
    for (std::size_t b = 0; b < body_count(); ++b) {
      pair_friction_[f * body_count() + b] = combine_friction(settings_.materials, settings_.pair_overrides,
                                                              settings_.fingers[f].material, settings_.body_material[b]);
    }
  }
}

}  // namespace graspsim::contact
