// Autocalibrated gravity compensation (Formaglio et al. 2008): the calibration procedure and
// the least-squares model.
#include "haptics/gravity.hpp"
#include "haptics/file_io.hpp"
#include "haptics/finite.hpp"
#include "haptics/interpolation.hpp"
#include "haptics/numbers.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string_view>

namespace graspsim::haptics {
namespace {

std::array<double, GravityModel::basis_size> basis(const glm::dvec3& p, const glm::dvec3& c) {
  const double x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
  return {1.0, x, y, z, x * x, y * y, z * z, x * y, y * z, z * x};
}

}  // namespace

GravityModel GravityModel::fit(std::span<const glm::dvec3> positions_m, std::span<const glm::dvec3> forces_n,
                               const glm::dvec3& centre_m) {
  const std::size_t n = positions_m.size();
  if (forces_n.size() != n)
    throw std::invalid_argument("gravity fit: as many forces as positions are needed");
  if (n < static_cast<std::size_t>(basis_size))
    throw std::invalid_argument("gravity fit: needs at least 10 sample points, got " +
                                std::to_string(n));
  Eigen::MatrixXd a(n, basis_size);
  Eigen::MatrixXd b(n, 3);
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_finite(positions_m[i]) || !is_finite(forces_n[i]))
      throw std::invalid_argument("gravity fit: sample " + std::to_string(i) + " is not finite");
    const auto phi = basis(positions_m[i], centre_m);
    for (int j = 0; j < basis_size; ++j) a(static_cast<Eigen::Index>(i), j) = phi[j];
    for (int k = 0; k < 3; ++k) b(static_cast<Eigen::Index>(i), k) = forces_n[i][k];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < basis_size)
    throw std::invalid_argument(
        "gravity fit: the sample points do not span the workspace (rank " +
        std::to_string(qr.rank()) + " of 10); use points off one plane, e.g. a 3x3x3 grid");
  const Eigen::MatrixXd c = qr.solve(b);
  GravityModel model;
  model.centre_m_ = centre_m;
  for (int j = 0; j < basis_size; ++j)
    for (int k = 0; k < 3; ++k) model.coefficients_[j][k] = c(j, k);
  model.residual_rms_n_ = std::sqrt((a * c - b).squaredNorm() / static_cast<double>(n));
  return model;
}

glm::dvec3 GravityModel::force(const glm::dvec3& position_m) const {
  const auto phi = basis(position_m, centre_m_);
  glm::dvec3 f{0, 0, 0};
  for (int j = 0; j < basis_size; ++j)
    for (int k = 0; k < 3; ++k) f[k] += coefficients_[j][k] * phi[j];
  return f;
}

std::string GravityModel::to_text() const {
  std::string out = "graspsim-gravity 1\n";
  char line[128];
  std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", centre_m_[0], centre_m_[1], centre_m_[2]);
  out += line;
  for (const glm::dvec3& c : coefficients_) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", c[0], c[1], c[2]);
    out += line;
  }
  return out;
}

namespace {

// Whitespace-separated words of a calibration, one at a time.
class Words {
 public:
  explicit Words(std::string_view text) : text_(text) {}
  bool next(std::string_view& word) {
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    while (at_ < text_.size() && space(text_[at_])) ++at_;
    if (at_ >= text_.size()) return false;
    const std::size_t start = at_;
    while (at_ < text_.size() && !space(text_[at_])) ++at_;
    word = text_.substr(start, at_ - start);
    return true;
  }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
};

}  // namespace

GravityModel GravityModel::from_text(std::string_view text, const std::string& where) {
  Words words(text);
  std::string_view magic, version;
  if (!words.next(magic) || !words.next(version) || magic != "graspsim-gravity" || version != "1")
    throw std::invalid_argument(where + ": not a graspsim gravity calibration (expected the "
                                "first line 'graspsim-gravity 1'); calibrate again");
  GravityModel model;
  // the centre, then 10 rows of 3 coefficients
  const auto read_row = [&](glm::dvec3& row, const std::string& what) {
    for (int a = 0; a < 3; ++a) {
      std::string_view word;
      if (!words.next(word))
        throw std::invalid_argument(where + ": the gravity calibration is truncated in " + what +
                                    " (expected 11 rows of 3 numbers); calibrate again");
      const ParsedNumber n = parse_number(word);
      if (n.status != NumberStatus::ok)
        throw std::invalid_argument(where + ": " + what + " has '" + std::string(word) +
                                    "', not a finite number; calibrate again");
      row[a] = n.value;
    }
  };
  read_row(model.centre_m_, "the centre (line 2)");
  for (int j = 0; j < basis_size; ++j)
    read_row(model.coefficients_[static_cast<std::size_t>(j)], "coefficient row " + std::to_string(j + 1) +
                                                                   " (line " + std::to_string(j + 3) + ")");
  std::string_view extra;
  if (words.next(extra))
    throw std::invalid_argument(where + ": the gravity calibration has more than 11 rows ('" + std::string(extra) +
                                "' after them); calibrate again");
  return model;
}

GravityModel GravityModel::from_file(const std::string& path) {
  return from_text(read_regular_file(path, max_file_bytes, "gravity calibration"), path);
}

GravityCalibration::GravityCalibration(const GravityCalibrationConfig& config,
                                       const DeviceLimits& limits, double dt_s)
    : points_(config.points_m),
      centre_(limits.workspace_center_m),
      kp_(config.kp_n_per_m > 0.0 ? config.kp_n_per_m : 0.5 * limits.stiffness_n_per_m),
      kd_(config.kd_ns_per_m > 0.0 ? config.kd_ns_per_m : 0.5 * limits.damping_ns_per_m),
      ki_(config.ki_n_per_m_s > 0.0 ? config.ki_n_per_m_s : 10.0 * kp_),
      dt_s_(dt_s),
      integral_limit_n_(limits.peak_force_n > 0.0 ? limits.peak_force_n : INFINITY),
      move_ticks_(static_cast<std::uint64_t>(std::llround(config.move_s / dt_s))),
      settle_ticks_(static_cast<std::uint64_t>(std::llround(config.settle_s / dt_s))),
      average_ticks_(static_cast<std::uint64_t>(std::llround(config.average_s / dt_s))) {
  if (!(kp_ > 0.0) || !(dt_s > 0.0) || average_ticks_ == 0)
    throw std::invalid_argument(
        "gravity calibration: no position gain (the device limits give no stiffness; set "
        "kp_n_per_m) or no averaging window");
  if (points_.empty()) {
    const double h = 0.5 * limits.workspace_radius_m;
    if (!(h > 0.0))
      throw std::invalid_argument(
          "gravity calibration: the device reports no workspace radius; give points_m");
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k)
          points_.push_back({centre_[0] + i * h, centre_[1] + j * h, centre_[2] + k * h});
  }
  for (const glm::dvec3& p : points_)
    if (!is_finite(p)) throw std::invalid_argument("gravity calibration: a point is not finite");
  forces_.reserve(points_.size());
  positions_.reserve(points_.size());
}

DeviceCommand GravityCalibration::tick(const DeviceSample& sample) {
  if (done()) return {};
  if (!started_) {
    from_ = sample.position_m;
    started_ = true;
  }
  const glm::dvec3& to = points_[point_];
  // the reference: a minimum-jerk move from the last point, then a hold
  double shape = 1.0, rate = 0.0;
  if (phase_tick_ < move_ticks_) {
    const double s = static_cast<double>(phase_tick_) / static_cast<double>(move_ticks_);
    const double T = static_cast<double>(move_ticks_) * dt_s_;
    const Blend b = blend(Interpolation::minimum_jerk, s);
    shape = b.shape;
    rate = b.slope / T;
  }
  DeviceCommand out;
  for (int a = 0; a < 3; ++a) {
    const double target = from_[a] + (to[a] - from_[a]) * shape;
    const double target_v = (to[a] - from_[a]) * rate;
    const double error = target - sample.position_m[a];
    // anti-windup: while the safety clamps, the integral must not grow past what it can send
    const double bound = integral_limit_n_ / ki_;
    integral_[a] = std::clamp(integral_[a] + error * dt_s_, -bound, bound);
    out.force_n[a] = kp_ * error + kd_ * (target_v - sample.velocity_m_per_s[a]) + ki_ * integral_[a];
  }
  // average the holding force once the integral has settled
  const std::uint64_t hold_start = move_ticks_ + settle_ticks_;
  if (phase_tick_ >= hold_start) {
    for (int a = 0; a < 3; ++a) {
      sum_force_[a] += out.force_n[a];
      sum_position_[a] += sample.position_m[a];
    }
  }
  if (++phase_tick_ >= hold_start + average_ticks_) {
    const double n = static_cast<double>(average_ticks_);
    forces_.push_back({sum_force_[0] / n, sum_force_[1] / n, sum_force_[2] / n});
    positions_.push_back({sum_position_[0] / n, sum_position_[1] / n, sum_position_[2] / n});
    sum_force_ = sum_position_ = {0, 0, 0};
    from_ = to;
    phase_tick_ = 0;
    ++point_;
  }
  return out;
}

GravityModel GravityCalibration::model() const {
  if (!done()) throw std::logic_error("gravity calibration: model() before every point is done");
  return GravityModel::fit(positions_, forces_, centre_);
}

}  // namespace graspsim::haptics
