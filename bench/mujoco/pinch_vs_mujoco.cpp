// The pinch side by side with MuJoCo: medians and tails of graspsim's tick and of mj_step in one
// run, their ratios, and whether each holds the ball without creep over the 10 s hold.
//   bench_pinch_vs_mujoco [--ticks N] [--csv FILE] [--realtime-priority] [--mujoco both|soft|stiff]
// --mujoco picks MuJoCo's contacts: its default softness, the stiff ones (solref 0.002), or both.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/mujoco/pinch_peer.hpp"
#include "haptics/clock.hpp"
#include "haptics/file_io.hpp"
#include "scenes/program_registry.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(stderr, "bench_pinch_vs_mujoco: %s\nusage: bench_pinch_vs_mujoco [--ticks N] [--csv FILE] [--realtime-priority] [--mujoco both|soft|stiff]\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace graspsim;
  peer::PeerOptions o;
  std::string csv;
  bool realtime = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--ticks" && i + 1 < argc) {
      char* end = nullptr;
      o.ticks = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0' || o.ticks <= o.warmup_ticks || o.ticks > 10000000) return usage("--ticks must be 101 to 10000000");
    } else if (a == "--csv" && i + 1 < argc) {
      csv = argv[++i];
    } else if (a == "--mujoco" && i + 1 < argc) {
      const std::string which = argv[++i];
      if (which == "soft") o.mujoco.resize(1);
      else if (which == "stiff") o.mujoco.erase(o.mujoco.begin());
      else if (which != "both") return usage("--mujoco takes both, soft or stiff");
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
  std::printf("%-34s %8s %8s %8s %8s %8s %9s %10s %s\n", "per tick (us)", "median", "p99", "p99.9", "max", "mean", "lift_mm",
              "drift_mm", "held");
  std::string table = "side,median_us,p99_us,p999_us,max_us,mean_us,lift_m,drift_m,final_z_m,held\n";
  std::vector<const peer::PeerSide*> sides = {&r.ours, &r.ours_no_hand};
  for (const peer::PeerSide& m : r.mujoco) sides.push_back(&m);
  for (const peer::PeerSide* s : sides) {
    const auto& t = s->stats;
    std::printf("%-34s %8.2f %8.2f %8.2f %8.1f %8.2f %9.2f %10.4f %s\n", s->name.c_str(), t.median, t.p99, t.p999, t.max, t.mean,
                s->hold.lift_m * 1e3, s->hold.drift_m * 1e3, s->hold.held() ? "yes" : "no");
    char row[400];
    std::snprintf(row, sizeof row, "%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", s->name.c_str(), t.median, t.p99, t.p999, t.max,
                  t.mean, s->hold.lift_m, s->hold.drift_m, s->hold.final_z_m, s->hold.held() ? 1 : 0);
    table += row;
  }
  for (const peer::PeerSide& m : r.mujoco) {
    for (const peer::PeerSide* s : {&r.ours, &r.ours_no_hand}) {
      std::printf("%s / %s: median %.3f, p99 %.3f, p99.9 %.3f, max %.3f\n", s->name.c_str(), m.name.c_str(), s->stats.median / m.stats.median,
                  s->stats.p99 / m.stats.p99, s->stats.p999 / m.stats.p999, s->stats.max / m.stats.max);
    }
  }
  std::printf("targets: %llu ticks differed between the simulators; MuJoCo's fingertips tracked them to %.3f mm before contact\n",
              static_cast<unsigned long long>(r.target_mismatches), r.mujoco_free_tracking_error_m * 1e3);
  if (!csv.empty()) {
    try {
      haptics::write_whole_file(csv, table, "--csv");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_pinch_vs_mujoco: %s\n", e.what());
      return 1;
    }
  }
  return r.target_mismatches == 0 ? 0 : 1;
}
