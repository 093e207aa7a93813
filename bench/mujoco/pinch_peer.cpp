// The pinch in MuJoCo beside graspsim's, one tick each in turn (pinch_peer.hpp).
#include "bench/mujoco/pinch_peer.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "haptics/clock.hpp"
#include "scenes/bench/bench_scenes.hpp"

namespace graspsim::peer {
namespace {

constexpr double kStiffnessNPerM = 1000.0;  // the demo's fingers
constexpr double kDampingNsPerM = 8.0;
constexpr double kDtS = 0.001;
constexpr double kGravity = 9.81;
constexpr const char* kFingerNames[2] = {"thumb", "index"};

// Friction of each pair as graspsim makes it, the geometric mean of the two materials
// (table 0.5, plastic and skin 0.8); the spin coefficient is the soft finger's gamma =
// (2/3) mu a for the skin's uniform 5 mm patch (Barbagli et al. 2004), in metres as MuJoCo's.
const double kFingerBallMu = 0.8;
const double kTableMu = std::sqrt(0.5 * 0.8);
const double kSpinM = 2.0 / 3.0 * 0.8 * 0.005;

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

std::string pinch_mjcf(const MujocoSettings& s) {
  std::string x = "<mujoco model=\"graspsim pinch peer\">\n";
  x += fmt("  <option timestep=\"%g\" gravity=\"0 0 %g\" integrator=\"Euler\" cone=\"elliptic\" solver=\"Newton\"", kDtS, -kGravity);
  x += fmt(" impratio=\"%g\" tolerance=\"%g\" noslip_iterations=\"%g\"/>\n", s.impratio, s.tolerance, s.noslip_iterations);
  // only the pairs listed below collide
  x += "  <default><geom contype=\"0\" conaffinity=\"0\"/></default>\n  <worldbody>\n";
  x += "    <geom name=\"table\" type=\"plane\" size=\"1 1 0.1\"/>\n";
  x += "    <body name=\"ball\" pos=\"0 0 0.02\"><freejoint/><geom name=\"ball\" type=\"sphere\" size=\"0.02\" mass=\"0.05\"/></body>\n";
  for (const char* f : kFingerNames) {
    x += std::string("    <body name=\"") + f + "\">";
    for (const char* axis : {"1 0 0", "0 1 0", "0 0 1"}) x += std::string("<joint type=\"slide\" axis=\"") + axis + "\"/>";
    x += std::string("<geom name=\"") + f + "\" type=\"sphere\" size=\"0.008\"" + fmt(" mass=\"%g\"/>", s.fingertip_mass_kg) + "</body>\n";
  }
  x += "  </worldbody>\n";
  if (s.contact_timeconst_s > 0.0) x += fmt("  <default><pair solref=\"%g 1\"/></default>\n", s.contact_timeconst_s);
  x += "  <contact>\n";
  x += fmt("    <pair geom1=\"ball\" geom2=\"table\" condim=\"3\" friction=\"%.17g %.17g 0 0 0\"/>\n", kTableMu, kTableMu);
  for (const char* f : kFingerNames) {
    x += std::string("    <pair geom1=\"") + f + "\" geom2=\"ball\" condim=\"4\"" +
         fmt(" friction=\"%.17g %.17g %.17g 0 0\"/>\n", kFingerBallMu, kFingerBallMu, kSpinM);
    x += std::string("    <pair geom1=\"") + f + "\" geom2=\"table\" condim=\"3\"" + fmt(" friction=\"%.17g %.17g 0 0 0\"/>\n", kTableMu, kTableMu);
  }
  return x + "  </contact>\n</mujoco>\n";
}

scenes::SceneDescription peer_scene(bool with_hand, bool whole_hand) {
  scenes::SceneDescription s = scenes::pinch_scene();
  s.name = !with_hand ? "graspsim pinch, bare proxies" : whole_hand ? "graspsim pinch, whole hand" : "graspsim pinch, with the hand";
  std::erase_if(s.objects, [](const scenes::SceneObject& o) { return o.name == "cube"; });
  if (!with_hand) s.hand.reset();
  else s.hand->whole_hand_contact = whole_hand;
  return s;
}

MujocoPinch::MujocoPinch(const MujocoSettings& settings) : settings_(settings) {
  const std::string xml = pinch_mjcf(settings);
  auto vfs = std::make_unique<mjVFS>();  // 2 MB of file table: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "pinch.xml", static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot make the in-memory model file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "pinch.xml")], xml.data(), xml.size());
  char error[1000] = "";
  model_ = mj_loadXML("pinch.xml", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model_ == nullptr) throw std::runtime_error(std::string("MuJoCo refused the pinch model: ") + error);
  data_ = mj_makeData(model_);
  mj_forward(model_, data_);  // the bodies' world poses at the start
  ball_body_ = mj_name2id(model_, mjOBJ_BODY, "ball");
  for (int f = 0; f < 2; ++f) {
    const int body = mj_name2id(model_, mjOBJ_BODY, kFingerNames[f]);
    const int joint = model_->body_jntadr[body];
    finger_qpos_[f] = model_->jnt_qposadr[joint];
    finger_dof_[f] = model_->jnt_dofadr[joint];
  }
}

MujocoPinch::~MujocoPinch() {
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

void MujocoPinch::drive(std::span<const glm::dvec3> targets_m) {
  for (int f = 0; f < 2; ++f) {
    const auto i = static_cast<std::size_t>(f);
    const glm::dvec3& x_target = targets_m[i];
    if (!started_) {  // the fingertips start on their first targets, at rest
      for (int a = 0; a < 3; ++a) data_->qpos[finger_qpos_[f] + a] = x_target[a];
      targets_[i] = x_target;
    }
    const glm::dvec3 v_target = (x_target - targets_[i]) / kDtS;
    targets_[i] = x_target;
    for (int a = 0; a < 3; ++a) {
      const double x = data_->qpos[finger_qpos_[f] + a], v = data_->qvel[finger_dof_[f] + a];
      double force = kStiffnessNPerM * (x_target[a] - x) + kDampingNsPerM * (v_target[a] - v);
      if (a == 2) force += settings_.fingertip_mass_kg * kGravity;
      data_->qfrc_applied[finger_dof_[f] + a] = force;
    }
  }
  if (!started_) mj_forward(model_, data_);
  started_ = true;
}

void MujocoPinch::step() { mj_step(model_, data_); }

glm::dvec3 MujocoPinch::ball_m() const {
  const mjtNum* p = data_->xpos + 3 * ball_body_;
  return {p[0], p[1], p[2]};
}

glm::dvec3 MujocoPinch::fingertip_m(int finger) const {
  const mjtNum* q = data_->qpos + finger_qpos_[finger];
  return {q[0], q[1], q[2]};
}

int MujocoPinch::contacts() const { return data_->ncon; }

namespace {

// The ball relative to the mean of the targets, tracked over the hold.
struct HoldTracker {
  double z0 = 0.0;
  bool started = false;
  glm::dvec3 start{0.0};
  Hold hold;
  void initial(const glm::dvec3& ball) { z0 = ball.z; }
  void sample(bool in_hold, const glm::dvec3& ball, const glm::dvec3& a, const glm::dvec3& b) {
    hold.final_z_m = ball.z;
    if (!in_hold) return;
    const glm::dvec3 rel = ball - 0.5 * (a + b);
    if (!started) {
      started = true;
      start = rel;
      hold.lift_m = ball.z - z0;
    }
    hold.drift_m = std::max(hold.drift_m, glm::length(rel - start));
  }
};

// Each side's step in a function of its own, so that callgrind can count each side's
// instructions (count_instructions.sh): noipa keeps them from being merged.
[[gnu::noipa]] scenes::SessionStatus graspsim_tick_with_hand(scenes::BenchSession& s) { return s.tick(); }
[[gnu::noipa]] scenes::SessionStatus graspsim_tick_bare(scenes::BenchSession& s) { return s.tick(); }
[[gnu::noipa]] scenes::SessionStatus graspsim_tick_whole_hand(scenes::BenchSession& s) { return s.tick(); }
[[gnu::noipa]] void mujoco_step(MujocoPinch& m) { m.step(); }

void finish(PeerSide& side, std::string name, const HoldTracker& t) {
  side.name = std::move(name);
  std::vector<std::uint32_t> sorted = side.tick_ns;
  side.stats = scenes::time_stats(sorted);
  side.hold = t.hold;
}

}  // namespace

PeerResult run_side_by_side(const PeerOptions& o) {
  if (o.registry == nullptr) throw std::logic_error("run_side_by_side: no registry");
  scenes::CompileOptions compile{o.data_dir};
  const auto with_hand = scenes::compile_session(peer_scene(true), compile);
  const auto bare = scenes::compile_session(peer_scene(false), compile);
  scenes::BenchSession ours(*with_hand, *o.registry), ours_bare(*bare, *o.registry);
  // the whole hand, if asked: the same scene with every segment touching
  const auto whole = o.whole_hand ? scenes::compile_session(peer_scene(true, true), compile) : nullptr;
  std::unique_ptr<scenes::BenchSession> ours_whole = whole ? std::make_unique<scenes::BenchSession>(*whole, *o.registry) : nullptr;
  std::vector<std::unique_ptr<MujocoPinch>> mujoco;
  for (const MujocoSettings& m : o.mujoco) mujoco.push_back(std::make_unique<MujocoPinch>(m));
  PeerResult r;
  r.mujoco.resize(mujoco.size());
  r.ours.tick_ns.reserve(static_cast<std::size_t>(o.ticks));
  r.ours_no_hand.tick_ns.reserve(static_cast<std::size_t>(o.ticks));
  if (ours_whole) r.ours_whole_hand.tick_ns.reserve(static_cast<std::size_t>(o.ticks));
  for (PeerSide& s : r.mujoco) s.tick_ns.reserve(static_cast<std::size_t>(o.ticks));
  std::size_t ball = 0;
  while (with_hand->scene.objects[ball].name != "ball") ++ball;
  HoldTracker hold_ours, hold_bare, hold_whole;
  std::vector<HoldTracker> hold_mujoco(mujoco.size());
  hold_ours.initial(with_hand->scene.objects[ball].pose.position_m);
  hold_bare.initial(bare->scene.objects[ball].pose.position_m);
  if (whole) hold_whole.initial(whole->scene.objects[ball].pose.position_m);
  for (std::size_t m = 0; m < mujoco.size(); ++m) hold_mujoco[m].initial(mujoco[m]->ball_m());
  const auto timed = [](auto&& f) {
    const std::int64_t t0 = haptics::monotonic_ns();
    f();
    return scenes::elapsed_ns(t0, haptics::monotonic_ns());
  };
  const auto ball_of = [&](const scenes::SessionModel& model, scenes::SessionState& state) {
    const auto b = static_cast<sim::BodyId>(ball);
    return sim::shape_pose(model.sim.body(b), state.sim.pose(b)).position_m;
  };
  for (std::uint64_t k = 0; k < o.ticks && r.error.empty(); ++k) {
    const double t = static_cast<double>(k) * kDtS;
    const bool measured = k >= o.warmup_ticks;
    ours.prepare();
    ours_bare.prepare();
    scenes::SessionStatus s1 = scenes::SessionStatus::ok, s2 = s1;
    const std::uint32_t ns_ours = timed([&] { s1 = graspsim_tick_with_hand(ours); });
    const std::uint32_t ns_bare = timed([&] { s2 = graspsim_tick_bare(ours_bare); });
    scenes::SessionStatus s3 = scenes::SessionStatus::ok;
    if (ours_whole) {
      ours_whole->prepare();
      const std::uint32_t ns_whole = timed([&] { s3 = graspsim_tick_whole_hand(*ours_whole); });
      if (measured) r.ours_whole_hand.tick_ns.push_back(ns_whole);
    }
    const std::vector<glm::dvec3>& targets = ours.state().device_points_m;
    if (measured) {
      r.ours.tick_ns.push_back(ns_ours);
      r.ours_no_hand.tick_ns.push_back(ns_bare);
    }
    for (std::size_t m = 0; m < mujoco.size(); ++m) {
      mujoco[m]->drive(targets);
      const std::uint32_t ns = timed([&] { mujoco_step(*mujoco[m]); });
      if (measured) r.mujoco[m].tick_ns.push_back(ns);
    }
    ours.finish();
    ours_bare.finish();
    if (s1 != scenes::SessionStatus::ok) r.error = scenes::explain_status(*with_hand, ours.state());
    if (s2 != scenes::SessionStatus::ok) r.error = scenes::explain_status(*bare, ours_bare.state());
    if (ours_whole) {
      ours_whole->finish();
      if (s3 != scenes::SessionStatus::ok) r.error = scenes::explain_status(*whole, ours_whole->state());
    }
    bool same = ours_bare.state().device_points_m == targets && (!ours_whole || ours_whole->state().device_points_m == targets);
    for (const auto& m : mujoco)
      for (int f = 0; f < 2; ++f) same = same && m->target_m(f) == targets[static_cast<std::size_t>(f)];
    if (!same) ++r.target_mismatches;
    for (const auto& m : mujoco)
      for (int f = 0; f < 2 && t < 1.0; ++f)
        r.mujoco_free_tracking_error_m = std::max(r.mujoco_free_tracking_error_m, glm::length(m->fingertip_m(f) - m->target_m(f)));
    // the poses at the start of the next tick: what each simulator made of this one
    const bool in_hold = t + kDtS >= o.hold_from_s;
    hold_ours.sample(in_hold, ball_of(*with_hand, ours.state()), targets[0], targets[1]);
    hold_bare.sample(in_hold, ball_of(*bare, ours_bare.state()), targets[0], targets[1]);
    if (ours_whole) hold_whole.sample(in_hold, ball_of(*whole, ours_whole->state()), targets[0], targets[1]);
    for (std::size_t m = 0; m < mujoco.size(); ++m) hold_mujoco[m].sample(in_hold, mujoco[m]->ball_m(), targets[0], targets[1]);
  }
  finish(r.ours, "graspsim tick, with the hand", hold_ours);
  finish(r.ours_no_hand, "graspsim tick, bare proxies", hold_bare);
  if (ours_whole) finish(r.ours_whole_hand, "graspsim tick, whole hand", hold_whole);
  for (std::size_t m = 0; m < mujoco.size(); ++m) finish(r.mujoco[m], o.mujoco[m].name, hold_mujoco[m]);
  return r;
}

}  // namespace graspsim::peer
