#pragma once
// The quantities a run records, one table for forces.csv, the scene loader's checks of
// expectation names, and `graspsim check`: per haptic finger and per object, SI units.
#include <array>
#include <string_view>

namespace graspsim::scenes {

struct QuantityInfo {
  std::string_view name;         ///< the column is "<finger or object>.<name>"
  std::string_view description;  ///< for scenes/README.md and `graspsim run --help`
};

/// Per haptic finger, in column order (world frame).
inline constexpr std::array<QuantityInfo, 17> kFingerQuantities = {{
    {"device_x_m", "device point mapped to the world, x (m)"},
    {"device_y_m", "device point, y (m)"},
    {"device_z_m", "device point, z (m)"},
    {"proxy_x_m", "proxy centre (never inside an object), x (m)"},
    {"proxy_y_m", "proxy centre, y (m)"},
    {"proxy_z_m", "proxy centre, z (m)"},
    {"force_x_n", "force sent to the device, world frame, x (N)"},
    {"force_y_n", "force sent to the device, y (N)"},
    {"force_z_n", "force sent to the device, z (N)"},
    {"normal_force_n", "F_n, the force along the contact normal (N)"},
    {"tangential_force_n", "|F_t|, the force across the normal (N)"},
    {"friction_limit_n", "mu_s F_n of the touched pair (N): |F_t| never exceeds it"},
    {"slipping", "1 while the contact slides, 0 while it sticks or is free"},
    {"torsion_torque_n_m", "soft-finger torque about the normal on the touched object (N m)"},
    {"in_contact", "1 while the proxy touches an object"},
    {"hand_error_m", "distance from the point the avatar drives (its finger pad less the proxy radius) to the proxy (m; 0 without a hand)"},
    {"touching", "the touched object's name (empty when free)"},
}};

/// Where each finger quantity sits in its finger's block of columns.
namespace finger_q {
enum : std::size_t {
  device_x, device_y, device_z, proxy_x, proxy_y, proxy_z, force_x, force_y, force_z, normal_force, tangential_force,
  friction_limit, slipping, torsion_torque, in_contact, hand_error, touching, count
};
}
static_assert(finger_q::count == kFingerQuantities.size() && kFingerQuantities[finger_q::touching].name == "touching");

/// Per object, in column order: the pose of the frame the scene gives the object in.
inline constexpr std::array<QuantityInfo, 7> kObjectQuantities = {{
    {"x_m", "position, x (m)"},
    {"y_m", "position, y (m)"},
    {"z_m", "position, z (m)"},
    {"qw", "orientation quaternion, w"},
    {"qx", "orientation quaternion, x"},
    {"qy", "orientation quaternion, y"},
    {"qz", "orientation quaternion, z"},
}};

/// Where each object quantity sits in its object's block of columns.
namespace object_q {
enum : std::size_t { x, y, z, qw, qx, qy, qz, count };
}
static_assert(object_q::count == kObjectQuantities.size() && kObjectQuantities[object_q::qz].name == "qz");

/// Per object, computed from the columns by `graspsim check` (not written to forces.csv).
inline constexpr std::array<QuantityInfo, 4> kDerivedObjectQuantities = {{
    {"lift_m", "height gained since the start, z - z(0) (m)"},
    {"relative_to_fingers_m", "position relative to the mean device point of the haptic fingers (m, a vector: "
                              "its statistics use its length, drift its change)"},
    {"rotation_about_rad", "rotation since the interval's start about the expectation's world \"axis\" (rad)"},
    {"speed_m_per_s", "speed of its position (m/s)"},
}};

}  // namespace graspsim::scenes
