// A fixed run of the sliding benchmark's proxy (bench/contact/proxy_update_bench.cpp) for counting
// instructions: timings on a shared machine are noisy, an instruction count of the same binary and
// inputs is not. count_instructions.sh runs it under callgrind for each mesh and finger radius.
//
//   proxy_ticks MESH RADIUS_MM [TICKS]   MESH: 0 = 1k, 1 = 100k, 2 = 1M triangles
// Prints the state hash after the run (the same for the same binary and inputs).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "contact/contact_state.hpp"
#include "contact/primitive_meshes.hpp"

namespace graspsim::contact {

// Every update of the timed part goes through here, so callgrind can count just these
// (--toggle-collect=graspsim::contact::timed_update*).
[[gnu::noinline]] void timed_update(const ContactModel& model, std::span<const BodyPose> poses, const glm::dvec3& device,
                                    ContactState& state, std::span<BodyWrench> wrenches) {
  for (BodyWrench& w : wrenches) w = BodyWrench{};
  update(model, poses, std::span(&device, 1), 1e-3, state, wrenches);
}

}  // namespace graspsim::contact

int main(int argc, char** argv) {
  using namespace graspsim::contact;
  if (argc < 3) {
    std::fprintf(stderr, "usage: proxy_ticks MESH(0|1|2) RADIUS_MM [TICKS]\n");
    return 2;
  }
  const int index = std::atoi(argv[1]);
  const double radius = std::atof(argv[2]) * 1e-3;
  const long ticks = argc > 3 ? std::atol(argv[3]) : 5000;
  if (index < 0 || index > 2 || !(radius >= 0.0) || ticks <= 0) {
    std::fprintf(stderr, "proxy_ticks: MESH must be 0, 1 or 2, RADIUS_MM >= 0, TICKS > 0\n");
    return 2;
  }
  // the benchmark's scene: a 5 cm sphere, mu = 0.3, the device circling at 0.1 m/s, 2 mm deep
  const double sphere_r = 0.05;
  const int rings = index == 0 ? 16 : index == 1 ? 158 : 500;
  ContactModelSettings s;
  s.meshes = {sphere_mesh(sphere_r, rings, 2 * rings)};
  s.body_mesh = {0};
  s.body_material = {0};
  s.materials = {Material{0.3, 0.3}};
  FingerSettings f;
  f.radius_m = radius;
  f.stiffness_n_per_m = 1000.0;
  f.damping_ns_per_m = 1.0;
  f.soft.patch_coefficient = 0.005;
  f.soft.torsional_stiffness_nm_per_rad = 0.05;
  s.fingers = {f};
  const ContactModel model(s);
  ContactState state(model);
  const std::vector<BodyPose> poses(1);
  std::vector<BodyWrench> wrenches(1);
  const double orbit = sphere_r + radius - 0.002, tilt = 0.013;
  const auto device_at = [&](long t) {
    const double phi = 0.1 * 1e-3 * static_cast<double>(t) / orbit;
    return glm::dvec3(orbit * std::cos(tilt) * std::cos(phi), orbit * std::cos(tilt) * std::sin(phi),
                      orbit * std::sin(tilt));
  };
  state.place_proxy(0, device_at(0) * ((sphere_r + radius + 0.01) / orbit));
  for (long t = 0; t < 200; ++t) {  // reach the surface and start sliding, as the benchmark does
    const glm::dvec3 d = device_at(t);
    update(model, poses, std::span(&d, 1), 1e-3, state, wrenches);
  }
  for (long t = 200; t < 200 + ticks; ++t) timed_update(model, poses, device_at(t), state, wrenches);
  std::printf("mesh %d (%zu triangles) r = %g mm, %ld ticks: hash %016llx, in contact %d, slipping %d\n", index,
              model.proximity().body_mesh(0)->triangles.size(), radius * 1e3, ticks,
              static_cast<unsigned long long>(state.hash()), state.proxies[0].record.in_contact,
              state.proxies[0].record.slipping);
  return 0;
}
