// A fixed run of the sliding benchmark's proxy (bench/contact/proxy_update_bench.cpp) for counting
// instructions: timings on a shared machine are noisy, an instruction count of the same binary and
// inputs is not. count_instructions.sh runs it under callgrind for each mesh and finger radius.
//
//   proxy_ticks MESH RADIUS_MM [TICKS]   MESH: 0 = 1k, 1 = 100k, 2 = 1M triangles, 3 = the
//                                        sphere tessellated within 0.01 mm (sphere_surface_mesh)
// Prints the state hash after the run (the same for the same binary and inputs).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "bench/contact/sphere_scene.hpp"
#include "contact/contact_state.hpp"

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
    std::fprintf(stderr, "usage: proxy_ticks MESH(0|1|2|3) RADIUS_MM [TICKS]\n");
    return 2;
  }
  const int index = std::atoi(argv[1]);
  const double radius = std::atof(argv[2]) * 1e-3;
  const long ticks = argc > 3 ? std::atol(argv[3]) : 5000;
  if (index < 0 || index > 3 || !(radius >= 0.0) || ticks <= 0) {
    std::fprintf(stderr, "proxy_ticks: MESH must be 0, 1, 2 or 3, RADIUS_MM >= 0, TICKS > 0\n");
    return 2;
  }
  const ContactModel model(sphere_bench::sphere_scene(index, radius));
  ContactState state(model);
  const std::vector<BodyPose> poses(1);
  std::vector<BodyWrench> wrenches(1);
  const auto device_at = [&](long t) { return sphere_bench::device_at(t, radius, true); };
  state.place_proxy(0, sphere_bench::proxy_start(radius, true));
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
