// Synergy controller (seed paper section 3, eq. 4-5); see controller.hpp for the law and why.
#include "avatar/controller.hpp"

#include <cmath>
#include <cstring>
#include <utility>
#include <stdexcept>

#include "avatar/linalg.hpp"
#include "avatar/range_qp.hpp"
#include "avatar/synergy_algebra.hpp"
#include "avatar/wrist_turn.hpp"

namespace graspsim::avatar {
namespace {

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool unit(const glm::dquat& q) {
  const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return std::isfinite(n) && std::abs(n - 1.0) < 1e-9;
}

bool state_fits(const HandModel& model, const HandState& state) {
  return model.synergy_count >= 1 && model.synergy_count <= kMaxSynergies && state.z.size() == model.synergy_count && state.z.allFinite() && state.q.allFinite() && finite(state.wrist_m) &&
         unit(state.wrist_turn);
}

// the finger's kept kinematics when they are still those of its angles and tracked point, bit
// for bit (memcmp: -0.0 and 0.0 turn the frames' zeros differently)
const HandState::FingerKinematics* kept(const HandModel& model, const HandState& state, Finger f) {
  const auto i = static_cast<std::size_t>(finger_index(f));
  const HandState::FingerKinematics& k = state.kinematics[i];
  if (!k.valid) return nullptr;
  const FingerJoints q = finger_joints(state.q, f);
  if (std::memcmp(k.q.data(), q.data(), sizeof(double) * kJointsPerFinger) != 0) return nullptr;
  if (std::memcmp(&k.point_in_distal_m[0], &model.tracked_point_m[i][0], 3 * sizeof(double)) != 0) return nullptr;
  return &k;
}

HandState::FingerKinematics finger_kinematics(const HandModel& model, const JointVector& q, Finger f) {
  const auto i = static_cast<std::size_t>(finger_index(f));
  HandState::FingerKinematics k;
  k.valid = true;
  k.q = finger_joints(q, f);
  k.point_in_distal_m = model.tracked_point_m[i];
  k.jacobian = distal_point_jacobian(model.skeleton, f, k.q, k.point_in_distal_m, &k.point_m);
  return k;
}

// a point on the hand's (turned) axes onto the palm's start axes: the unturned wrist takes the
// paper's path, no rotation at all, so that its bits are what they were
glm::dvec3 unturn(const glm::dquat& turn, const glm::dvec3& x) { return is_identity(turn) ? x : turn * x; }

}  // namespace

FingerTargets FingerTargets::pinch(const glm::dvec3& thumb_m, const glm::dvec3& index_m) {
  FingerTargets t;
  t.active[finger_index(Finger::thumb)] = true;
  t.active[finger_index(Finger::index)] = true;
  t.position_m[finger_index(Finger::thumb)] = thumb_m;
  t.position_m[finger_index(Finger::index)] = index_m;
  return t;
}

HandState mean_state(const HandModel& model, const glm::dvec3& wrist_m) {
  HandState s;
  s.z = SynergyVector::Zero(model.synergy_count);
  s.q = model.mean_rad;
  s.wrist_m = glm::conjugate(model.palm_orientation) * wrist_m;
  return s;
}

Pose wrist_pose(const HandModel& model, const HandState& state) {
  const glm::dquat r = is_identity(state.wrist_turn) ? model.palm_orientation
                                                     : glm::normalize(model.palm_orientation * state.wrist_turn);
  return {model.palm_orientation * state.wrist_m, r};
}

void set_wrist_pose(const HandModel& model, const Pose& palm, HandState& state) {
  const glm::dquat to_start = glm::conjugate(model.palm_orientation);
  state.wrist_m = to_start * palm.position_m;
  const glm::dquat turn = glm::normalize(to_start * palm.orientation);
  // the identity exactly, so that an unturned palm keeps the paper's path and saved bytes
  state.wrist_turn = is_identity(turn) ? glm::dquat(1.0, 0.0, 0.0, 0.0) : turn;
}

glm::dvec3 world_fingertip(const HandModel& model, const HandState& state, Finger f) {
  return model.palm_orientation * (state.wrist_m + unturn(state.wrist_turn, fingertip(model, f, state.q)));
}

glm::dvec3 world_tracked_point(const HandModel& model, const HandState& state, Finger f) {
  // distal_point_jacobian's point is distal_point's, bit for bit (the same frames and sums)
  const HandState::FingerKinematics* k = kept(model, state, f);
  const glm::dvec3 p = k != nullptr ? k->point_m : tracked_point(model, f, state.q);
  return model.palm_orientation * (state.wrist_m + unturn(state.wrist_turn, p));
}

std::string_view to_string(UpdateStatus status) {
  switch (status) {
    case UpdateStatus::ok: return "ok";
    case UpdateStatus::no_active_finger: return "no active finger";
    case UpdateStatus::invalid_target: return "invalid target";
    case UpdateStatus::invalid_state: return "invalid state";
    case UpdateStatus::numerical_failure: return "numerical failure";
  }
  return "unknown status";
}

namespace {

// The tick for n_z = N known at compile time, so that every loop over z is unrolled (update
// picks the instance; its checks have passed).
template <int N>
UpdateResult tick_of_size(const HandModel& model, const FingerTargets& targets, HandState& state, int active) {
  constexpr int n = N;
  const ControllerGains& g = model.gains;

  // springs and sigma = S_bar^T J^T F, G = S_bar^T J^T J S_bar (per finger blocks of eq. 4), on
  // the hand's axes: the targets are turned there once (a turned wrist: onto the start's axes,
  // less the wrist, then back by the turn). The synergy-space algebra runs on inline arrays
  // (synergy_algebra.hpp); S is stored by columns of kJointCount.
  const glm::dquat to_palm = glm::conjugate(model.palm_orientation);
  const bool turned = !is_identity(state.wrist_turn);
  const glm::dquat to_hand = glm::conjugate(state.wrist_turn);
  const Vec3 wrist = to_eigen(state.wrist_m);
  const double* s = model.synergies.data();
  SynergyArray sigma{};
  SynergyMetric metric;
  metric.n = n;
  SynergySquareArray& gram = metric.m;  // G (its lower triangle), then M = I + G / mu in place
  for (int a = 0; a < n; ++a)
    for (int b = 0; b <= a; ++b) gram[static_cast<std::size_t>(a * kSynergyStride + b)] = 0.0;
  Vec3 force_sum = Vec3::Zero();
  Vec3 moment = Vec3::Zero();  // M_w on the hand's axes: the tracked points are their own lever arms
  for (Finger f : kAllFingers) {
    const int i = finger_index(f);
    if (!targets.active[static_cast<std::size_t>(i)]) continue;
    // the chain at q: kept from the last tick where q is still its posture
    const HandState::FingerKinematics* k = kept(model, state, f);
    HandState::FingerKinematics computed;
    if (k == nullptr) {
      computed = finger_kinematics(model, state.q, f);
      k = &computed;
    }
    const glm::dvec3 tip = k->point_m;
    const FingerJacobian& j = k->jacobian;
    const glm::dvec3 target = to_palm * targets.position_m[static_cast<std::size_t>(i)];
    Vec3 stretch = turned ? Vec3(to_eigen(to_hand * (target - state.wrist_m)) - to_eigen(tip))
                          : Vec3(to_eigen(target) - (wrist + to_eigen(tip)));
    const double len = stretch.norm();
    if (len > g.max_stretch_m) stretch *= g.max_stretch_m / len;
    const Vec3 force = g.spring_n_per_m * stretch;
    force_sum += force;
    moment += to_eigen(tip).cross(force);
    // js = J S_f (3 x n), the finger's rows of S, column by column
    std::array<SynergyArray, 3> js;
    const double* sf = s + i * kJointsPerFinger;
    for (int a = 0; a < n; ++a) {
      const double* col = sf + kJointCount * a;
      for (int r = 0; r < 3; ++r)
        js[static_cast<std::size_t>(r)][static_cast<std::size_t>(a)] =
            j(r, 0) * col[0] + j(r, 1) * col[1] + j(r, 2) * col[2] + j(r, 3) * col[3];
    }
    for (int a = 0; a < n; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      sigma[ua] += js[0][ua] * force.x() + js[1][ua] * force.y() + js[2][ua] * force.z();
      for (int b = 0; b <= a; ++b) {
        const auto ub = static_cast<std::size_t>(b);
        gram[ua * kSynergyStride + ub] += js[0][ua] * js[0][ub] + js[1][ua] * js[1][ub] + js[2][ua] * js[2][ub];
      }
    }
  }

  // dz = k_sigma M^-1 sigma, M = I + G/mu, restricted to the ranges: the QP
  //   min 0.5 (dz - dz_des)^T M (dz - dz_des), M dz_des = c = k_sigma sigma,
  // on lo <= q + S dz <= hi (range_qp.hpp), warm-started from the last tick's active ranges
  for (int a = 0; a < n; ++a)
    for (int b = 0; b <= a; ++b) {
      const std::size_t ab = static_cast<std::size_t>(a * kSynergyStride + b);
      gram[ab] = gram[ab] / g.damping_m2_per_rad2 + (a == b ? 1.0 : 0.0);
      gram[static_cast<std::size_t>(b * kSynergyStride + a)] = gram[ab];
    }
  if (!metric.llt.factor(metric.m, n)) return {UpdateStatus::numerical_failure, 0};
  // the posture spring, filtered twice by M^-1 = mu (G + mu I)^-1 so that it acts only where the
  // fingertips leave z free: along an eigendirection of G where the tips move by sqrt(g_i) m/rad
  // it keeps (mu / (g_i + mu))^2 of its strength, and so does not hold a tip off its target
  SynergyArray pull;
  for (int a = 0; a < n; ++a) pull[static_cast<std::size_t>(a)] = state.z[a];
  metric.llt.solve(pull.data());
  metric.llt.solve(pull.data());
  SynergyVector c(n);
  for (int a = 0; a < n; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    c[a] = g.synergy_gain_rad_per_n_m * (sigma[ua] - g.posture_stiffness_n_m_per_rad * pull[ua]);
  }
  SynergyVector dz(n);
  RangeSet working = state.active_ranges;
  const RangeStepResult step = range_constrained_step(model, state.q, metric, c, working, dz);
  if (!step.ok) return {UpdateStatus::numerical_failure, 0};
  for (int a = 0; a < n; ++a) state.z[a] += dz[a];
  JointVector sz = JointVector::Zero();  // S z along S's columns: each row summed in order of a
  for (int a = 0; a < n; ++a) {
    const double za = state.z[a];
    for (int jt = 0; jt < kJointCount; ++jt) sz[jt] += s[jt + kJointCount * a] * za;
  }
  for (int jt = 0; jt < kJointCount; ++jt) state.q[jt] = model.mean_rad[jt] + sz[jt];
  // round-off only (<= 1e-12 rad): the shown posture is never outside its range
  clamp_to_limits(model, state.q);
  state.active_ranges = working;
  // the driven fingers' chains at the posture left: what the session publishes and the next
  // tick starts from, computed once here
  for (Finger f : kAllFingers)
    if (targets.active[static_cast<std::size_t>(finger_index(f))])
      state.kinematics[static_cast<std::size_t>(finger_index(f))] = finger_kinematics(model, state.q, f);
  UpdateResult result;
  result.ranges_met = step.active;
  // eq. 5: the wrist follows the mean spring force (on the start's axes); and turns by its moment
  const glm::dvec3 mean_force = unturn(state.wrist_turn, to_glm(force_sum / static_cast<double>(active)));
  state.wrist_m = to_glm(wrist + g.wrist_gain_m_per_n * to_eigen(mean_force));
  if (g.wrist_rotation_gain_rad_per_n_m != 0.0) state.wrist_turn = turn_step(g, state.wrist_turn, moment);
  return result;
}

using TickOfSize = UpdateResult (*)(const HandModel&, const FingerTargets&, HandState&, int);
template <int... N>
constexpr std::array<TickOfSize, sizeof...(N)> ticks_of_size(std::integer_sequence<int, N...>) {
  return {&tick_of_size<N + 1>...};
}
constexpr auto kTicksOfSize = ticks_of_size(std::make_integer_sequence<int, kMaxSynergies>{});

}  // namespace

UpdateResult update(const HandModel& model, const FingerTargets& targets, HandState& state) {
  if (!state_fits(model, state)) return {UpdateStatus::invalid_state, 0};
  int active = 0;
  for (Finger f : kAllFingers) {
    const auto i = static_cast<std::size_t>(finger_index(f));
    if (!targets.active[i]) continue;
    if (!finite(targets.position_m[i])) return {UpdateStatus::invalid_target, 0};
    ++active;
  }
  if (active == 0) return {UpdateStatus::no_active_finger, 0};
  return kTicksOfSize[static_cast<std::size_t>(model.synergy_count - 1)](model, targets, state, active);
}

std::string explain(UpdateStatus status, const HandModel& model, const FingerTargets& targets,
                    const HandState& state) {
  switch (status) {
    case UpdateStatus::ok: return {};
    case UpdateStatus::no_active_finger:
      return "avatar::update: no finger is active: set FingerTargets::active for at least one finger";
    case UpdateStatus::invalid_target:
      for (Finger f : kAllFingers) {
        const auto i = static_cast<std::size_t>(finger_index(f));
        if (targets.active[i] && !finite(targets.position_m[i]))
          return "avatar::update: the " + std::string(finger_name(f)) +
                 " target is not finite (NaN or infinite): give a finite world point in metres or make the finger "
                 "inactive";
      }
      return "avatar::update: every active target is finite now";
    case UpdateStatus::invalid_state:
      if (state.z.size() != model.synergy_count)
        return "avatar::update: the state has " + std::to_string(state.z.size()) + " synergies but the model has " +
               std::to_string(model.synergy_count) + ": make the state with mean_state(model)";
      return "avatar::update: the state's z, q or wrist_m is not finite, or its wrist_turn is not a unit quaternion: "
             "restore a saved state or start again from mean_state(model)";
    case UpdateStatus::numerical_failure:
      return "avatar::update: the step was not finite: check ControllerGains (damping_m2_per_rad2 > 0, finite gains)";
  }
  return "avatar::update: unknown status";
}

// ---- state as bytes: a tag, n_z, then every field in a fixed order

namespace {

constexpr std::uint32_t kStateTag = 0x41565431;        // "AVT1": the unturned wrist
constexpr std::uint32_t kTurnedStateTag = 0x41565432;  // "AVT2": the same, then T (w, x, y, z)

void put(std::vector<std::uint8_t>& out, const void* p, std::size_t n) {
  const std::size_t at = out.size();
  out.resize(at + n);
  if (n > 0) std::memcpy(out.data() + at, p, n);
}

struct Reader {
  std::span<const std::uint8_t> in;
  std::size_t at = 0;
  void get(void* p, std::size_t n) {
    if (in.size() - at < n) throw std::invalid_argument("avatar::restore_state: the saved bytes are truncated");
    std::memcpy(p, in.data() + at, n);
    at += n;
  }
};

}  // namespace

void save_state(const HandState& state, std::vector<std::uint8_t>& bytes_out) {
  bytes_out.clear();
  const bool turned = !is_identity(state.wrist_turn);
  const std::uint32_t tag = turned ? kTurnedStateTag : kStateTag;
  const auto n = static_cast<std::uint32_t>(state.z.size());
  put(bytes_out, &tag, sizeof tag);
  put(bytes_out, &n, sizeof n);
  put(bytes_out, state.z.data(), sizeof(double) * n);
  put(bytes_out, state.q.data(), sizeof(double) * kJointCount);
  put(bytes_out, &state.wrist_m[0], 3 * sizeof(double));
  put(bytes_out, &state.active_ranges, sizeof state.active_ranges);
  if (turned) {
    const double t[4] = {state.wrist_turn.w, state.wrist_turn.x, state.wrist_turn.y, state.wrist_turn.z};
    put(bytes_out, t, sizeof t);
  }
}

void restore_state(const HandModel& model, std::span<const std::uint8_t> bytes, HandState& state_out) {
  Reader r{bytes};
  std::uint32_t tag = 0, n = 0;
  r.get(&tag, sizeof tag);
  if (tag != kStateTag && tag != kTurnedStateTag) throw std::invalid_argument("avatar::restore_state: the bytes are not a saved hand state");
  r.get(&n, sizeof n);
  if (n != static_cast<std::uint32_t>(model.synergy_count))
    throw std::invalid_argument("avatar::restore_state: the state was saved with " + std::to_string(n) +
                                " synergies but the model has " + std::to_string(model.synergy_count));
  HandState s;
  s.z.resize(model.synergy_count);
  r.get(s.z.data(), sizeof(double) * n);
  r.get(s.q.data(), sizeof(double) * kJointCount);
  r.get(&s.wrist_m[0], 3 * sizeof(double));
  r.get(&s.active_ranges, sizeof s.active_ranges);
  if (tag == kTurnedStateTag) {
    double t[4] = {};
    r.get(t, sizeof t);
    s.wrist_turn = glm::dquat(t[0], t[1], t[2], t[3]);
    if (!unit(s.wrist_turn) || is_identity(s.wrist_turn))
      throw std::invalid_argument("avatar::restore_state: the saved wrist turn is not a unit quaternion other than the identity");
  }
  if (r.at != bytes.size()) throw std::invalid_argument("avatar::restore_state: extra bytes after the saved state");
  state_out = s;
}

}  // namespace graspsim::avatar
