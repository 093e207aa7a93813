// The side by side's report: its table, its ratios and their CSV (pinch_peer.hpp).
#include <cstdarg>
#include <cstdio>

#include "bench/mujoco/pinch_peer.hpp"
#include "scenes/bench/bench_sweep.hpp"

namespace graspsim::peer {
namespace {

[[gnu::format(printf, 2, 3)]] void append(std::string& out, const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  out += buf;
}

// graspsim's sides that ran: the whole hand's only when asked for
std::vector<const PeerSide*> ours_of(const PeerResult& r) {
  std::vector<const PeerSide*> ours = {&r.ours, &r.ours_no_hand};
  if (!r.ours_whole_hand.tick_ns.empty()) ours.push_back(&r.ours_whole_hand);
  return ours;
}

std::vector<const PeerSide*> sides_of(const PeerResult& r) {
  std::vector<const PeerSide*> sides = ours_of(r);
  for (const PeerSide& m : r.mujoco) sides.push_back(&m);
  return sides;
}

}  // namespace

std::vector<PeerRatio> peer_ratios(const PeerResult& r) {
  std::vector<PeerRatio> out;
  for (const PeerSide& m : r.mujoco)
    for (const PeerSide* s : ours_of(r)) {
      const scenes::TimeStats &a = s->stats, &b = m.stats;
      out.push_back({s, &m, a.median / b.median, a.p99 / b.p99, a.p999 / b.p999, a.max / b.max});
    }
  return out;
}

std::string peer_report(const PeerResult& r) {
  std::string out;
  append(out, "%-34s %8s %8s %8s %8s %8s %9s %10s %s\n", "per tick (us)", "median", "p99", "p99.9", "max", "mean", "lift_mm", "drift_mm",
         "held");
  for (const PeerSide* s : sides_of(r)) {
    const scenes::TimeStats& t = s->stats;
    append(out, "%-34s %8.2f %8.2f %8.2f %8.1f %8.2f %9.2f %10.4f %s\n", s->name.c_str(), t.median, t.p99, t.p999, t.max, t.mean,
           s->hold.lift_m * 1e3, s->hold.drift_m * 1e3, s->hold.held() ? "yes" : "no");
  }
  for (const PeerRatio& q : peer_ratios(r))
    append(out, "%s / %s: median %.3f, p99 %.3f, p99.9 %.3f, max %.3f\n", q.ours->name.c_str(), q.mujoco->name.c_str(), q.median, q.p99, q.p999,
           q.max);
  append(out, "targets: %llu ticks differed between the simulators; MuJoCo's fingertips tracked them to %.3f mm before contact\n",
         static_cast<unsigned long long>(r.target_mismatches), r.mujoco_free_tracking_error_m * 1e3);
  return out;
}

std::string peer_sides_csv(const PeerResult& r) {
  std::string out = "side,median_us,p99_us,p999_us,max_us,mean_us,lift_m,drift_m,final_z_m,held\n";
  for (const PeerSide* s : sides_of(r)) {
    const scenes::TimeStats& t = s->stats;
    append(out, "%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", scenes::csv_field(s->name).c_str(), t.median, t.p99, t.p999, t.max, t.mean, s->hold.lift_m,
           s->hold.drift_m, s->hold.final_z_m, s->hold.held() ? 1 : 0);
  }
  return out;
}

std::string peer_ratios_csv(const PeerResult& r) {
  std::string out = "graspsim,mujoco,median_ratio,p99_ratio,p999_ratio,max_ratio\n";
  for (const PeerRatio& q : peer_ratios(r))
    append(out, "%s,%s,%.6g,%.6g,%.6g,%.6g\n", scenes::csv_field(q.ours->name).c_str(), scenes::csv_field(q.mujoco->name).c_str(), q.median, q.p99, q.p999, q.max);
  return out;
}

}  // namespace graspsim::peer
