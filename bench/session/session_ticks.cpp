// A fixed run of one benchmark scene for counting instructions (callgrind: the same count for the
// same binary and inputs however loaded the machine is). count_instructions.sh runs it.
//
//   session_ticks SCENE [TICKS]   SCENE: pinch | objects:N | fingers:K | synergies:N |
//                                        mesh-pinch:RINGS:R_MM | mesh-slide:RINGS:R_MM
// The pinch's warm-up first, then TICKS ticks (default 2000) inside measured_ticks(), so that
// --toggle-collect='*measured_ticks*' counts only those. Prints the state hash at the end.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "scenes/bench/bench.hpp"
#include "scenes/bench/bench_scenes.hpp"
#include "scenes/program/program_registry.hpp"

namespace graspsim::scenes {

[[gnu::noipa]] void measured_ticks(BenchSession& session, long ticks) {
  for (long k = 0; k < ticks; ++k) {
    session.prepare();
    session.tick();
    session.finish();
  }
}

}  // namespace graspsim::scenes

namespace {

using namespace graspsim::scenes;

// "mesh-pinch:500:5" -> {"mesh-pinch", 500, 5}
struct Spec {
  std::string kind;
  int a = 0, b = 0;
};

Spec parse(const std::string& s) {
  Spec out;
  const std::size_t c1 = s.find(':');
  out.kind = s.substr(0, c1);
  if (c1 == std::string::npos) return out;
  const std::size_t c2 = s.find(':', c1 + 1);
  out.a = std::atoi(s.substr(c1 + 1, c2 - c1 - 1).c_str());
  if (c2 != std::string::npos) out.b = std::atoi(s.substr(c2 + 1).c_str());
  return out;
}

std::unique_ptr<SessionModel> model_of(const Spec& s) {
  const CompileOptions compile{GRASPSIM_DATA_DIR};
  if (s.kind == "pinch") return compile_session(pinch_scene(), compile);
  if (s.kind == "objects") return compile_session(objects_scene(s.a), compile);
  if (s.kind == "fingers") return compile_session(fingers_scene(s.a), compile);
  if (s.kind == "synergies") return compile_session(synergies_scene(s.a), compile);
  if (s.kind == "mesh-pinch" || s.kind == "mesh-slide") {
    const double r = s.b * 1e-3;
    auto m = compile_session(s.kind == "mesh-pinch" ? mesh_pinch_scene(r) : mesh_slide_scene(r, 600.0), compile);
    feel_sphere_as_mesh(*m, "ball", s.a);
    return m;
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: session_ticks pinch|objects:N|fingers:K|synergies:N|mesh-pinch:RINGS:R_MM|mesh-slide:RINGS:R_MM [TICKS]\n");
    return 2;
  }
  const long ticks = argc > 2 ? std::atol(argv[2]) : 2000;
  std::unique_ptr<SessionModel> model;
  try {
    model = model_of(parse(argv[1]));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "session_ticks: %s\n", e.what());
    return 2;
  }
  if (!model || ticks <= 0) {
    std::fprintf(stderr, "session_ticks: no scene %s (or TICKS <= 0)\n", argv[1]);
    return 2;
  }
  const graspsim::haptics::Registry registry = program_registry();
  BenchSession session(*model, registry);
  for (std::uint64_t k = 0; k < kPinchWarmupTicks; ++k) {
    session.prepare();
    session.tick();
    session.finish();
  }
  measured_ticks(session, ticks);
  if (session.status() != SessionStatus::ok) {
    std::fprintf(stderr, "session_ticks: %s\n", explain_status(*model, session.state()).c_str());
    return 1;
  }
  std::printf("%s: %ld ticks, %zu fingers, %zu objects, state hash %016llx\n", argv[1], ticks, model->scene.fingers.size(),
              model->scene.objects.size(), static_cast<unsigned long long>(hash_session(session.state())));
  return 0;
}
