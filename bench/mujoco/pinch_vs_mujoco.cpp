// The pinch side by side with MuJoCo: medians and tails of graspsim's tick and of mj_step in one
// run, their ratios, and whether each holds the ball without creep over the 10 s hold.
//   bench_pinch_vs_mujoco [--ticks N] [--csv FILE] [--ratios-csv FILE] [--realtime-priority] [--mujoco both|soft|stiff] [--whole-hand]
// --csv writes the sides' table, --ratios-csv the ratios graspsim / MuJoCo. --mujoco picks
// MuJoCo's contacts: its default softness, the stiff ones (solref 0.002), or both.
// --whole-hand adds graspsim with whole-hand contact as a third side (not under valgrind).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench/mujoco/pinch_peer.hpp"
#include "haptics/clock.hpp"
#include "haptics/file_io.hpp"
#include "scenes/program/program_registry.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(stderr, "bench_pinch_vs_mujoco: %s\nusage: bench_pinch_vs_mujoco [--ticks N] [--csv FILE] [--ratios-csv FILE] [--realtime-priority] [--mujoco both|soft|stiff] [--whole-hand]\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace graspsim;
  peer::PeerOptions o;
  std::string csv, ratios_csv;
  bool realtime = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--ticks" && i + 1 < argc) {
      char* end = nullptr;
      o.ticks = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0' || o.ticks <= o.warmup_ticks || o.ticks > 10000000) return usage("--ticks must be 101 to 10000000");
    } else if (a == "--csv" && i + 1 < argc) {
      csv = argv[++i];
    } else if (a == "--ratios-csv" && i + 1 < argc) {
      ratios_csv = argv[++i];
    } else if (a == "--mujoco" && i + 1 < argc) {
      const std::string which = argv[++i];
      if (which == "soft") o.mujoco.resize(1);
      else if (which == "stiff") o.mujoco.erase(o.mujoco.begin());
      else if (which != "both") return usage("--mujoco takes both, soft or stiff");
    } else if (a == "--whole-hand") {
      o.whole_hand = true;
    } else if (a == "--realtime-priority") {
      realtime = true;
    } else {
      return usage(("unknown argument " + a).c_str());
    }
  }
  const char* dir = std::getenv("GRASPSIM_DATA_DIR");
  o.data_dir = dir != nullptr ? dir : GRASPSIM_DATA_DIR;
  const haptics::Registry registry = scenes::program_registry();
  o.registry = &registry;
  haptics::RealtimeSetup setup;
  haptics::set_thread_realtime(setup, realtime, 80);
  if (!setup.warning.empty()) std::fprintf(stderr, "bench_pinch_vs_mujoco: %s\n", setup.warning.c_str());
  const peer::PeerResult r = peer::run_side_by_side(o);
  if (!r.error.empty()) {
    std::fprintf(stderr, "bench_pinch_vs_mujoco: graspsim refused its inputs: %s\n", r.error.c_str());
    return 1;
  }
  std::printf("the pinch, %llu ticks side by side (%s), hold measured from %.1f s to %.1f s\n",
              static_cast<unsigned long long>(o.ticks), setup.realtime_priority ? "SCHED_FIFO 80" : "default scheduling",
              o.hold_from_s, static_cast<double>(o.ticks) * 1e-3);
  std::fputs(peer::peer_report(r).c_str(), stdout);
  try {
    if (!csv.empty()) haptics::write_whole_file(csv, peer::peer_sides_csv(r), "--csv");
    if (!ratios_csv.empty()) haptics::write_whole_file(ratios_csv, peer::peer_ratios_csv(r), "--ratios-csv");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pinch_vs_mujoco: %s\n", e.what());
    return 1;
  }
  return r.target_mismatches == 0 ? 0 : 1;
}
