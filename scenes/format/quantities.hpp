#pragma once
// The quantities a run records, one table for forces.csv, the scene loader's checks of
// expectation names, and `graspsim check`: per haptic finger and per object, SI units.
#include <array>
#include <string_view>

namespace graspsim::scenes {

struct QuantityInfo {
  std::string_view name;         ///< the column is "<finger or object>.<name>"
  std::string_view description;  ///< for scenes/README.md and `graspsim run --help`
  bool vector = false;           ///< derived: a world vector (an expectation may project it on an "axis")
  std::size_t first = 0;         ///< derived finger vectors: the block index of its x column
};

/// Per haptic finger, in column order (world frame).
inline constexpr std::array<QuantityInfo, 24> kFingerQuantities = {{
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
    {"cone_excess_n", "how far the coupling force lay outside the friction cone before contact clamped it to the cone: "
                      "max(0, |F_t| - mu F_n) of the unclamped force, mu = mu_d while sliding (N; rounding only, when the "
                      "proxy solver is right)"},
    {"slipping", "1 while the contact slides, 0 while it sticks or is free"},
    {"torsion_torque_n_m", "soft-finger torque about the normal on the touched object (N m)"},
    {"in_contact", "1 while the proxy touches an object"},
    {"hand_error_m", "distance from the point the avatar drives (its finger pad less the proxy radius) to the proxy (m; 0 without a hand)"},
    {"normal_x", "contact normal, from the touched surface towards the proxy, x (0 while free)"},
    {"normal_y", "contact normal, y"},
    {"normal_z", "contact normal, z"},
    {"contact_x_m", "the reaction's point of application on the touched surface, x (m; 0 while free)"},
    {"contact_y_m", "point of application, y (m)"},
    {"contact_z_m", "point of application, z (m)"},
    {"touching", "the touched object's name (empty when free)"},
}};

/// Where each finger quantity sits in its finger's block of columns.
namespace finger_q {
enum : std::size_t {
  device_x, device_y, device_z, proxy_x, proxy_y, proxy_z, force_x, force_y, force_z, normal_force, tangential_force,
  friction_limit, cone_excess, slipping, torsion_torque, in_contact, hand_error, normal_x, normal_y, normal_z, contact_x, contact_y,
  contact_z, touching, count
};
}
static_assert(finger_q::count == kFingerQuantities.size() && kFingerQuantities[finger_q::touching].name == "touching");

/// Per haptic finger, computed from the columns by `graspsim check`: world vectors of three columns.
inline constexpr std::array<QuantityInfo, 5> kDerivedFingerQuantities = {{
    {"device_m", "device point (m, a vector)", true, finger_q::device_x},
    {"proxy_m", "proxy centre (m, a vector)", true, finger_q::proxy_x},
    {"force_n", "force sent to the device (N, a vector)", true, finger_q::force_x},
    {"normal", "contact normal (a unit vector; zero while free)", true, finger_q::normal_x},
    {"contact_m", "the reaction's point of application (m, a vector)", true, finger_q::contact_x},
}};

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

/// Per recorded pair of objects ("outputs": {"contacts": [["a", "b"], ...]}), columns
/// "<a>/<b>.<name>" after the objects': what sim's contacts between the two did over the tick,
/// their impulses divided by the time step.
inline constexpr std::array<QuantityInfo, 3> kContactQuantities = {{
    {"normal_force_n", "the normal force between the two objects, summed over their contact points (N)"},
    {"tangential_force_n", "the friction force between them, the length of the sum of the points' friction forces (N)"},
    {"slipping", "1 while a touching point slides faster than the static-friction speed, 0 while they stick or are apart"},
}};

/// Where each contact quantity sits in its pair's block of columns.
namespace contact_q {
enum : std::size_t { normal_force, tangential_force, slipping, count };
}
static_assert(contact_q::count == kContactQuantities.size() && kContactQuantities[contact_q::slipping].name == "slipping");

/// Per object named in "outputs": {"grasp_quality": [...]}, columns "<object>.<name>" after the
/// recorded contacts': the grasp wrench space of the haptic fingers touching it and, with
/// whole-hand contact, of the hand segments pushing it (Ferrari & Canny 1992;
/// contact/grasp_quality.hpp), filled off the tick by the recording's writer thread. 0 on a row
/// where fewer than two contacts hold the object.
inline constexpr std::array<QuantityInfo, 3> kGraspQuantities = {{
    {"grasp_epsilon", "Ferrari-Canny epsilon, L1 form: the wrench (f, tau / rho) resisted in every direction per unit of summed normal force"},
    {"grasp_epsilon_linf", "Ferrari-Canny epsilon, L-infinity form: per unit of the largest normal force"},
    {"grasp_volume", "the 6-D volume of the L1 grasp wrench space"},
}};

/// Where each grasp quantity sits in its object's block of columns.
namespace grasp_q {
enum : std::size_t { epsilon, epsilon_linf, volume, count };
}
static_assert(grasp_q::count == kGraspQuantities.size() && kGraspQuantities[grasp_q::volume].name == "grasp_volume");

/// Per hand segment ("hand.<segment>.<name>", segment as "index.mp", "palm") with whole-hand
/// contact: what its contacts did this tick.
inline constexpr std::array<QuantityInfo, 10> kSegmentQuantities = {{
    {"normal_force_n", "the segment's contact forces on objects, summed (N; 0 while it touches nothing)"},
    {"depth_m", "how deep its deepest contact is in the object, after the tick's posture (m; 0 while apart)"},
    {"object", "the object its strongest contact pushes (its index in the scene's objects), -1 while none"},
    {"tangential_force_n", "the friction force of its contacts on objects, the length of their sum (N)"},
    {"normal_x", "its contacts' normal on that object, force-weighted, from the object towards the segment, x (0 while apart)"},
    {"normal_y", "that normal, y"},
    {"normal_z", "that normal, z"},
    {"contact_x_m", "its centre of pressure on that object (its contact points weighted by their forces), x (m; 0 while apart)"},
    {"contact_y_m", "centre of pressure, y (m)"},
    {"contact_z_m", "centre of pressure, z (m)"},
}};
/// The segments recorded: every skinning slot but the thumb's middle phalanx, which it has not.
inline constexpr std::size_t kRecordedSegments = 20;
/// Whether skinning slot s is a recorded segment (every slot but the thumb's middle phalanx).
constexpr bool recorded_segment(int s) { return s != 2; }
namespace segment_q {
enum : std::size_t { normal_force, depth, object, tangential_force, normal_x, normal_y, normal_z, contact_x, contact_y, contact_z, count };
}
static_assert(segment_q::count == kSegmentQuantities.size() && kSegmentQuantities[segment_q::tangential_force].name == "tangential_force_n" &&
              kSegmentQuantities[segment_q::object].name == "object" && kSegmentQuantities[segment_q::contact_z].name == "contact_z_m");

/// Per object ("<object>.<name>") with whole-hand contact, after the segments' block: what the
/// hand's segments (not the haptic fingertips) do to it.
inline constexpr std::array<QuantityInfo, 2> kHandObjectQuantities = {{
    {"hand_weight_share", "the upward component of the segments' forces on it (normal and friction) over its weight m g (0 for a static object)"},
    {"hand_depth_m", "how deep the deepest segment contact is in it, after the tick's posture (m; 0 while none is in)"},
}};
namespace hand_object_q {
enum : std::size_t { weight_share, depth, count };
}
static_assert(hand_object_q::count == kHandObjectQuantities.size() && kHandObjectQuantities[hand_object_q::depth].name == "hand_depth_m");

/// Per object, computed from the columns by `graspsim check` (not written to forces.csv).
inline constexpr std::array<QuantityInfo, 6> kDerivedObjectQuantities = {{
    {"lift_m", "height gained since the start, z - z(0) (m)"},
    {"relative_to_fingers_m", "position relative to the mean device point of the haptic fingers (m, a vector: "
                              "its statistics use its length, drift its change)", true},
    {"rotation_about_rad", "rotation since the interval's start about the expectation's world \"axis\" (rad)"},
    {"speed_m_per_s", "speed of its position (m/s)"},
    {"position_m", "position (m, a vector)", true},
    {"velocity_m_per_s", "velocity of its position, by the difference of consecutive rows (m/s, a vector)", true},
}};

}  // namespace graspsim::scenes
