#pragma once
// The pinch side by side with MuJoCo (issue 17): graspsim's combined tick and MuJoCo's mj_step
// alternate in one process on the same scripted targets. The pinch: two fingertips of 8 mm
// driven by springs (1000 N/m, 8 N s/m) toward the paper demo's thumb and index device points,
// a free 50 g sphere of 2 cm radius on a table, mu 0.8 finger on sphere, a 1 ms step; the
// fingers squeeze, lift the sphere 10 cm by 3.5 s and hold it there.
//
// MuJoCo (Debian's libmujoco 2.2.2) is set as its documentation says against slip: "When
// contact slip is a problem, the best way to suppress it is to use elliptic cones, large
// impratio, and the Newton algorithm with very small tolerance. If that is not sufficient,
// enable the Noslip solver" (MuJoCo documentation, Modeling > Solver settings; XML reference,
// option/impratio and option/noslip_iterations). condim 4 on the finger contacts gives them
// torsional friction, MuJoCo's soft finger.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "scenes/bench/bench.hpp"
#include "scenes/format/scene.hpp"

struct mjModel_;
struct mjData_;

namespace graspsim::peer {

/// MuJoCo's settings against slip (see the top of this file).
struct MujocoSettings {
  std::string name = "MuJoCo 2.2.2 mj_step";
  double impratio = 10.0;
  int noslip_iterations = 3;
  double tolerance = 1e-10;
  double fingertip_mass_kg = 0.01;  ///< MuJoCo's fingertips need a mass; graspsim's proxies have none
  /// the contacts' solref time constant (s); 0 leaves MuJoCo's default (0.02 s)
  double contact_timeconst_s = 0.0;
};

/// The MJCF text of the pinch.
std::string pinch_mjcf(const MujocoSettings& settings);

/// graspsim's scene of the pinch: the built-in pinch without the cube; `with_hand` false drops
/// the avatar (bare proxies, as MuJoCo's fingertips are); `whole_hand` gives the hand
/// whole-hand contact (scenes/hand: every segment touches the ball and the table).
scenes::SceneDescription peer_scene(bool with_hand, bool whole_hand = false);

/// MuJoCo's pinch: load once, then drive() and step() every tick.
class MujocoPinch {
 public:
  /// Throws std::runtime_error with MuJoCo's message when the model does not compile.
  explicit MujocoPinch(const MujocoSettings& settings = {});
  ~MujocoPinch();
  MujocoPinch(const MujocoPinch&) = delete;
  MujocoPinch& operator=(const MujocoPinch&) = delete;

  /// The fingertips' springs toward these world targets (thumb, index) for the next step:
  /// F = k (x_target - x) + b (v_target - v) + m g (the fingertip's weight carried, as a
  /// proxy has none); v_target by finite difference of the targets.
  void drive(std::span<const glm::dvec3> targets_m);
  void step();  ///< mj_step

  glm::dvec3 ball_m() const;
  glm::dvec3 fingertip_m(int finger) const;
  int contacts() const;
  const glm::dvec3& target_m(int finger) const { return targets_[static_cast<std::size_t>(finger)]; }

 private:
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  MujocoSettings settings_;
  int ball_body_ = -1;
  int finger_qpos_[2] = {-1, -1};  ///< first of each fingertip's three slide joints
  int finger_dof_[2] = {-1, -1};
  glm::dvec3 targets_[2]{};
  bool started_ = false;
};

/// What the ball did during the hold, relative to the mean of the two targets.
struct Hold {
  double lift_m = 0.0;   ///< ball z at the hold's start less its z at t = 0
  double drift_m = 0.0;  ///< largest distance from its place at the hold's start, over the hold
  double final_z_m = 0.0;
  bool held() const { return lift_m > 0.05 && drift_m < 1e-4; }  ///< lifted, crept less than 0.1 mm
};

struct PeerOptions {
  std::string data_dir;
  const haptics::Registry* registry = nullptr;
  std::uint64_t ticks = 14000;       ///< 3.5 s to lift, then the hold
  std::uint64_t warmup_ticks = 100;  ///< not timed
  double hold_from_s = 4.0;          ///< the hold is measured from here to the end
  /// also graspsim with whole-hand contact, a third side (off by default: valgrind, which
  /// count_instructions.sh runs this under, cannot build the hand's CGAL hulls)
  bool whole_hand = false;
  /// MuJoCo as its documentation sets it against slip, with its default contact softness, and
  /// with the stiffest contacts it recommends at a 1 ms step (solref 0.002 s, two steps): its
  /// soft contacts otherwise take up part of the squeeze, which graspsim's proxies do not
  std::vector<MujocoSettings> mujoco = {{"MuJoCo, anti-slip", 10.0, 3, 1e-10, 0.01, 0.0},
                                        {"MuJoCo, anti-slip, solref 0.002", 10.0, 3, 1e-10, 0.01, 0.002}};
};

struct PeerSide {
  std::string name;
  std::vector<std::uint32_t> tick_ns;  ///< per measured tick
  scenes::TimeStats stats;
  Hold hold;
};

struct PeerResult {
  PeerSide ours, ours_no_hand;
  PeerSide ours_whole_hand;  ///< with PeerOptions::whole_hand only (else no ticks)
  std::vector<PeerSide> mujoco;  ///< one per PeerOptions::mujoco
  /// ticks at which MuJoCo's targets were not bit for bit graspsim's device points (both
  /// graspsim sessions' too): 0 when both ran on the same targets
  std::uint64_t target_mismatches = 0;
  /// largest distance of a MuJoCo fingertip from its target before the fingers reach the ball
  /// (t < 1 s): the springs track the targets
  double mujoco_free_tracking_error_m = 0.0;
  std::string error;  ///< a graspsim session that refused its inputs
};

/// Runs them side by side: each tick graspsim with the hand, graspsim without it (and with
/// whole-hand contact if asked), then each MuJoCo, each timed alone.
PeerResult run_side_by_side(const PeerOptions& options);

/// One graspsim side over one MuJoCo side, statistic by statistic (graspsim's / MuJoCo's).
struct PeerRatio {
  const PeerSide* ours = nullptr;
  const PeerSide* mujoco = nullptr;
  double median = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
};
/// Each MuJoCo side in order, graspsim with the hand, bare (and with whole-hand contact, if it
/// ran) against it.
std::vector<PeerRatio> peer_ratios(const PeerResult& result);

/// What bench_pinch_vs_mujoco prints (pinch_report.cpp): a row per side (times in
/// microseconds, the hold in millimetres, held or not), then each ratio, then the targets' check.
std::string peer_report(const PeerResult& result);
/// The sides as CSV, one row each (times in microseconds, lengths in metres).
std::string peer_sides_csv(const PeerResult& result);
/// The ratios as CSV, one row per peer_ratios entry.
std::string peer_ratios_csv(const PeerResult& result);

}  // namespace graspsim::peer
