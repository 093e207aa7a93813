#pragma once
// The expectations of a scene (`graspsim check`), measured on a run's recording: a quantity
// against a bound at a time or over an interval, the friction cone at every tick, an object held
// or slipping, no proxy inside an object.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::contact {
class ProximityScene;
}

namespace graspsim::scenes {

struct ExpectationResult {
  std::string label;     ///< the scene's label, or the expectation written out
  bool passed = false;
  double measured = 0.0;
  std::optional<double> measured_rad;  ///< held / slipped: the largest turn over the interval (rad)
  std::string bound;     ///< ">= 0.05", "<= 1e-05", ...
  std::string detail;    ///< where the measure came from (a time, a finger)
};

/// abs(F_t) / (mu_s F_n) at one recorded tick. A tangential force up to `tolerance_n` counts as
/// none (0: rounding in a frictionless contact is no violation); one beyond it with a zero limit
/// (mu_s = 0 or F_n = 0) gives infinity.
double friction_ratio(double tangential_n, double limit_n, double tolerance_n);

/// The coupling force before contact clamped it to the cone, against the cone the clamp used:
/// 1 + excess / abs(F_t) (the clamped force lies on the rim, abs(F_t) = mu F_n), from the recorded
/// abs(F_t) and cone_excess_n. An excess up to `tolerance_n` counts as none (0); one beyond it on
/// a rim of zero (mu = 0, or a force that pulled) gives infinity.
double unclamped_ratio(double tangential_n, double excess_n, double tolerance_n);

/// The default absolute tolerance of `friction_cone` and of summary.json's max_friction_ratio (N).
inline constexpr double kConeToleranceN = 1e-9;

/// Every expectation of the model's scene, in order, measured on `recording`.
std::vector<ExpectationResult> evaluate_expectations(const SessionModel& model, const Recording& recording);

/// How far a finger's proxy sphere reaches into the objects at a recorded row (m; <= 0 when clear),
/// measured on the true shapes: a sphere's or capsule's radius (not its tessellation), a box's or
/// hull's planes, a mesh's own triangles.
class PenetrationProbe {
 public:
  explicit PenetrationProbe(const SessionModel& model);
  ~PenetrationProbe();
  void set_row(const Recording& recording, std::size_t row);
  double deepest_m(const Recording& recording, std::size_t finger);

 private:
  const SessionModel& model_;
  std::unique_ptr<contact::ProximityScene> scene_;
  std::vector<sim::Pose> poses_;
  std::size_t row_ = 0;
};

}  // namespace graspsim::scenes
