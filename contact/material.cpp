#include "contact/material.hpp"

#include <cmath>

namespace graspsim::contact {

FrictionPair combine_friction(std::span<const Material> materials, std::span<const FrictionPairOverride> overrides,
                              std::uint32_t material_a, std::uint32_t material_b) {
  for (const FrictionPairOverride& o : overrides) {
    if ((o.material_a == material_a && o.material_b == material_b) ||
        (o.material_a == material_b && o.material_b == material_a)) {
      return o.friction;
    }
  }
  const Material& a = materials[material_a];
  const Material& b = materials[material_b];
  return {std::sqrt(a.static_friction * b.static_friction), std::sqrt(a.dynamic_friction * b.dynamic_friction)};
}

}  // namespace graspsim::contact
