// Measuring a scene's expectations on its recording.
#include "scenes/session/check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/geometric.hpp>

#include "scenes/session/check_columns.hpp"

namespace graspsim::scenes {
namespace {

using namespace check_detail;
// The rows whose time lies in [from, to]. An instant is the nearest row, so that the scene's
// end (duration_s) is its last row, a tick earlier (row k holds the start of tick k).
std::pair<std::size_t, std::size_t> rows_between(const Recording& rec, double dt, double from, double to) {
  const std::size_t n = rec.rows();
  if (from == to) {
    if (n == 0) return {0, 0};
    const auto k = static_cast<std::size_t>(std::max(0.0, std::round(from / dt)));
    const std::size_t r = std::min(k, n - 1);
    return std::abs(rec.at(r, 0) - from) <= 1.5 * dt ? std::pair{r, r + 1} : std::pair{n, n};
  }
  const double eps = 0.5 * dt;
  std::size_t a = 0;
  while (a < n && rec.at(a, 0) < from - eps) ++a;
  std::size_t b = a;
  while (b < n && rec.at(b, 0) <= to + eps) ++b;
  return {a, b};
}

// A quantity as a series: a column, or one derived from the object columns. Vector quantities
// fill all three components; scalars only x.
struct Series {
  bool vector = false;
  std::vector<double> t_s;  ///< the rows' times
  std::vector<glm::dvec3> values;
};

// Velocity of an object's position by the difference with the row before (zero at row 0).
glm::dvec3 velocity_at(const Recording& rec, std::size_t pos, std::size_t r) {
  const std::size_t p = r == 0 ? 0 : r - 1;
  const double dt = rec.at(r, 0) - rec.at(p, 0);
  return dt > 0.0 ? (vec_at(rec, r, pos) - vec_at(rec, p, pos)) / dt : glm::dvec3(0.0);
}

// The quantity's values as the expectation reads them: with their times, a vector projected on
// the expectation's axis when it asks (a signed scalar).
Series finish(Series s, const Recording& rec, const Expectation& e, std::size_t a, std::size_t b) {
  for (std::size_t r = a; r < b; ++r) s.t_s.push_back(rec.at(r, 0));
  if (s.vector && e.project) {
    for (glm::dvec3& v : s.values) v = {glm::dot(v, e.axis), 0.0, 0.0};
    s.vector = false;
  }
  return s;
}

// Twist of q about unit axis n, in (-pi, pi].
double twist(glm::dquat q, const glm::dvec3& n) {
  if (q.w < 0.0) q = -q;
  return 2.0 * std::atan2(q.x * n.x + q.y * n.y + q.z * n.z, q.w);
}

Series series_of(const SessionModel& model, const Recording& rec, const Expectation& e, std::size_t a, std::size_t b);

// A derived quantity of a haptic finger: a vector of three of its columns.
bool finger_series(const SessionModel& model, const Recording& rec, const std::string& subject, const std::string& q,
                   std::size_t a, std::size_t b, Series& s) {
  const std::size_t f = finger_of(model, subject);
  if (f >= model.scene.fingers.size()) return false;
  for (const QuantityInfo& info : kDerivedFingerQuantities) {
    if (info.name != q) continue;
    s.vector = true;
    for (std::size_t r = a; r < b; ++r) s.values.push_back(vec_at(rec, r, finger_column(f, info.first)));
    return true;
  }
  return false;
}

Series series_of(const SessionModel& model, const Recording& rec, const Expectation& e, std::size_t a, std::size_t b) {
  Series s;
  const std::size_t dot = e.quantity.find('.');
  const std::string subject = e.quantity.substr(0, dot);
  const std::string q = e.quantity.substr(dot + 1);
  const int column = rec.column(e.quantity);
  if (column >= 0) {
    for (std::size_t r = a; r < b; ++r) s.values.emplace_back(rec.at(r, static_cast<std::size_t>(column)), 0.0, 0.0);
    return finish(std::move(s), rec, e, a, b);
  }
  if (finger_series(model, rec, subject, q, a, b, s)) return finish(std::move(s), rec, e, a, b);
  const std::size_t o = object_of(model, subject);
  const std::size_t pos = object_column(model, o, 0);
  if (q == "lift_m") {
    for (std::size_t r = a; r < b; ++r) s.values.emplace_back(rec.at(r, pos + object_q::z) - rec.at(0, pos + object_q::z), 0.0, 0.0);
  } else if (q == "relative_to_fingers_m") {
    s.vector = true;
    for (std::size_t r = a; r < b; ++r) {
      glm::dvec3 mean(0.0);
      for (std::size_t f = 0; f < model.scene.fingers.size(); ++f) mean += vec_at(rec, r, finger_column(f, finger_q::device_x));
      mean /= std::max<double>(1.0, static_cast<double>(model.scene.fingers.size()));
      s.values.push_back(vec_at(rec, r, pos) - mean);
    }
  } else if (q == "rotation_about_rad") {
    // unwrapped: the sum of the small twists between consecutive rows
    double angle = 0.0;
    for (std::size_t r = a; r < b; ++r) {
      if (r > a) angle += twist(quat_at(rec, r, pos + object_q::qw) * glm::conjugate(quat_at(rec, r - 1, pos + object_q::qw)), e.axis);
      s.values.emplace_back(angle, 0.0, 0.0);
    }
  } else if (q == "position_m") {
    s.vector = true;
    for (std::size_t r = a; r < b; ++r) s.values.push_back(vec_at(rec, r, pos));
  } else if (q == "velocity_m_per_s") {
    s.vector = true;
    for (std::size_t r = a; r < b; ++r) s.values.push_back(velocity_at(rec, pos, r));
  } else {  // speed_m_per_s
    for (std::size_t r = a; r < b; ++r) s.values.emplace_back(glm::length(velocity_at(rec, pos, r)), 0.0, 0.0);
  }
  return finish(std::move(s), rec, e, a, b);
}

// The derivative of a least-squares polynomial (degree 1: the slope; 2: the second derivative,
// 2 c2) through the series, each component alone. Times are centred on their mean so that the
// normal equations stay well conditioned; NaN with fewer rows than coefficients.
glm::dvec3 fitted_derivative(const Series& s, int degree) {
  const std::size_t n = s.values.size();
  if (n < static_cast<std::size_t>(degree) + 1) return glm::dvec3(std::numeric_limits<double>::quiet_NaN());
  double mean_t = 0.0;
  for (const double t : s.t_s) mean_t += t;
  mean_t /= static_cast<double>(n);
  double m[5] = {0.0, 0.0, 0.0, 0.0, 0.0};  // sums of tau^k
  glm::dvec3 y[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};  // sums of tau^k v
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = s.t_s[i] - mean_t;
    double p = 1.0;
    for (int k = 0; k < 5; ++k) {
      if (k < 3) y[k] += p * s.values[i];
      m[k] += p;
      p *= tau;
    }
  }
  if (degree == 1) return (y[1] - m[1] / m[0] * y[0]) / (m[2] - m[1] * m[1] / m[0]);
  // [m0 m1 m2; m1 m2 m3; m2 m3 m4] c = y, solved for c2 by Cramer's rule
  const auto det3 = [](double a, double b, double c, double d, double e, double f, double g, double h, double i) {
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  };
  const double det = det3(m[0], m[1], m[2], m[1], m[2], m[3], m[2], m[3], m[4]);
  glm::dvec3 c2;
  for (int k = 0; k < 3; ++k) c2[k] = det3(m[0], m[1], y[0][k], m[1], m[2], y[1][k], m[2], m[3], y[2][k]) / det;
  return 2.0 * c2;
}

double statistic(const Series& s, Expectation::Statistic st) {
  const auto value = [&](const glm::dvec3& v) { return s.vector ? glm::length(v) : v.x; };
  switch (st) {
    case Expectation::Statistic::at:
    case Expectation::Statistic::final:
      return value(s.values.back());
    case Expectation::Statistic::min: {
      double m = std::numeric_limits<double>::infinity();
      for (const auto& v : s.values) m = std::min(m, value(v));
      return m;
    }
    case Expectation::Statistic::max: {
      double m = -std::numeric_limits<double>::infinity();
      for (const auto& v : s.values) m = std::max(m, value(v));
      return m;
    }
    case Expectation::Statistic::mean: {
      double sum = 0.0;
      for (const auto& v : s.values) sum += value(v);
      return sum / static_cast<double>(s.values.size());
    }
    case Expectation::Statistic::drift: {
      double m = 0.0;
      for (const auto& v : s.values) m = std::max(m, glm::length(v - s.values.front()));
      return m;
    }
    case Expectation::Statistic::slope: return value(fitted_derivative(s, 1));
    case Expectation::Statistic::acceleration: return value(fitted_derivative(s, 2));
    case Expectation::Statistic::difference: return value(s.values.back() - s.values.front());
  }
  return 0.0;
}

const char* statistic_name(Expectation::Statistic st) {
  switch (st) {
    case Expectation::Statistic::at: return "at";
    case Expectation::Statistic::min: return "min";
    case Expectation::Statistic::max: return "max";
    case Expectation::Statistic::mean: return "mean";
    case Expectation::Statistic::final: return "final";
    case Expectation::Statistic::drift: return "drift";
    case Expectation::Statistic::slope: return "slope";
    case Expectation::Statistic::acceleration: return "acceleration";
    case Expectation::Statistic::difference: return "difference";
  }
  return "";
}

std::string interval_text(const Expectation& e) {
  if (e.statistic == Expectation::Statistic::difference) return "between " + number(e.from_s) + " and " + number(e.to_s) + " s";
  return e.from_s == e.to_s ? "at " + number(e.from_s) + " s" : "over " + number(e.from_s) + "-" + number(e.to_s) + " s";
}

// The largest angle the object turned from its orientation at row a, over rows [a, b): the angle
// of q(r) q(a)^-1, 2 atan2(|v|, |w|), in [0, pi].
double turned_rad(const Recording& rec, std::size_t qw_column, std::size_t a, std::size_t b) {
  const glm::dquat q0 = glm::conjugate(quat_at(rec, a, qw_column));
  double worst = 0.0;
  for (std::size_t r = a; r < b; ++r) {
    const glm::dquat d = quat_at(rec, r, qw_column) * q0;
    worst = std::max(worst, 2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w)));
  }
  return worst;
}

}  // namespace

double friction_ratio(double tangential_n, double limit_n, double tolerance_n) {
  if (!(tangential_n > tolerance_n)) return 0.0;
  return limit_n > 0.0 ? tangential_n / limit_n : std::numeric_limits<double>::infinity();
}

double unclamped_ratio(double tangential_n, double excess_n, double tolerance_n) {
  // clamped, the force lies on the rim: |F_t| = mu F_n, and before the clamp it was |F_t| + excess
  if (!(excess_n > tolerance_n)) return 0.0;
  return tangential_n > 0.0 ? 1.0 + excess_n / tangential_n : std::numeric_limits<double>::infinity();
}

std::vector<ExpectationResult> evaluate_expectations(const SessionModel& model, const Recording& rec) {
  std::vector<ExpectationResult> out;
  for (const Expectation& e : model.scene.expectations) {
    ExpectationResult res;
    const auto [a, b] = rows_between(rec, model.dt_s, e.from_s, e.to_s);
    if (a >= b) {
      res.label = e.label.empty() ? e.quantity : e.label;
      res.detail = "no recorded tick " + interval_text(e) + " (the run stopped early)";
      out.push_back(res);
      continue;
    }
    switch (e.kind) {
      case Expectation::Kind::quantity: {
        const Series s = series_of(model, rec, e, a, b);
        res.measured = statistic(s, e.statistic);
        res.passed = (!e.at_least || res.measured >= *e.at_least) && (!e.at_most || res.measured <= *e.at_most);
        if (e.at_least) res.bound = ">= " + number(*e.at_least);
        if (e.at_most) res.bound += std::string(res.bound.empty() ? "" : ", ") + "<= " + number(*e.at_most);
        // "ball.z_m at 5 s", "ball.lift_m min over 3.5-5.5 s"
        const std::string along = e.project ? " along (" + number(e.axis.x) + ", " + number(e.axis.y) + ", " + number(e.axis.z) + ")" : "";
        res.detail = e.quantity + along + (e.statistic == Expectation::Statistic::at ? "" : std::string(" ") + statistic_name(e.statistic)) +
                     " " + interval_text(e);
        res.label = e.label.empty() ? res.detail : e.label;
        break;
      }
      case Expectation::Kind::friction_cone: {
        // |F_t| <= mu_s F_n at every tick in contact: the measure is the largest |F_t| / (mu_s F_n)
        double worst = 0.0;
        double worst_t = 0.0;
        for (std::size_t f = 0; f < model.scene.fingers.size(); ++f) {
          if (!e.subject.empty() && finger_of(model, e.subject) != f) continue;
          for (std::size_t r = a; r < b; ++r) {
            if (rec.at(r, finger_column(f, finger_q::in_contact)) == 0.0) continue;
            const double limit = rec.at(r, finger_column(f, finger_q::friction_limit));
            const double ft = rec.at(r, finger_column(f, finger_q::tangential_force));
            const double excess = e.before_clamp ? rec.at(r, finger_column(f, finger_q::cone_excess)) : 0.0;
            const double ratio = std::max(friction_ratio(ft, limit, e.tolerance_n), unclamped_ratio(ft, excess, e.tolerance_n));
            if (ratio > worst) worst = ratio, worst_t = rec.at(r, 0);
          }
        }
        res.measured = worst;
        res.passed = worst <= 1.0 + e.tolerance;
        res.bound = "<= " + number(1.0 + e.tolerance);
        res.label = e.label.empty() ? "|F_t| <= mu_s F_n, " + (e.subject.empty() ? std::string("every finger") : e.subject) : e.label;
        res.detail = "largest |F_t| / (mu_s F_n) of |F_t| > " + number(e.tolerance_n) +
                     " N" + (e.before_clamp ? ", and of the coupling force before the cone's clamp (cone_excess_n)" : "") + ", at " + number(worst_t) + " s";
        break;
      }
      case Expectation::Kind::held:
      case Expectation::Kind::slipped: {
        Expectation rel = e;
        rel.quantity = e.subject + ".relative_to_fingers_m";
        res.measured = statistic(series_of(model, rec, rel, a, b), Expectation::Statistic::drift);
        // the fingers' points carry no orientation: the turn is the object's own, in the world
        const double turned = turned_rad(rec, object_column(model, object_of(model, e.subject), object_q::qw), a, b);
        res.measured_rad = turned;
        const bool held = e.kind == Expectation::Kind::held;
        res.passed = held ? res.measured <= e.tolerance && turned <= e.tolerance_rad
                          : res.measured > e.tolerance || turned > e.tolerance_rad;
        res.bound = (held ? "<= " : "> ") + number(e.tolerance) + " m" + (held ? " and <= " : " or > ") + number(e.tolerance_rad) + " rad";
        res.label = e.label.empty() ? e.subject + (held ? " held " : " slipped ") + interval_text(e) : e.label;
        res.detail = "motion relative to the fingers' device points (m), turned " + number(turned) + " rad, " + interval_text(e);
        break;
      }
      case Expectation::Kind::grasp_quality: {
        // the grasp holds over the whole interval: its least epsilon (0 on a row without a grasp)
        const auto column = static_cast<std::size_t>(rec.column(e.subject + ".grasp_epsilon"));
        double worst = std::numeric_limits<double>::infinity();
        double worst_t = 0.0;
        for (std::size_t r = a; r < b; ++r) {
          if (const double v = rec.at(r, column); !(v >= worst)) worst = v, worst_t = rec.at(r, 0);
        }
        res.measured = worst;
        res.passed = worst >= *e.at_least;
        res.bound = ">= " + number(*e.at_least);
        res.label = e.label.empty() ? e.subject + " grasp epsilon " + interval_text(e) : e.label;
        res.detail = "least Ferrari-Canny epsilon (L1) of the grasp on " + e.subject + " (0 where fewer than two contacts hold it), at " +
                     number(worst_t) + " s";
        break;
      }
      case Expectation::Kind::no_penetration: {
        double worst = -std::numeric_limits<double>::infinity();
        double worst_t = 0.0;
        PenetrationProbe probe(model);
        for (std::size_t r = a; r < b; ++r) {
          probe.set_row(rec, r);
          for (std::size_t f = 0; f < model.scene.fingers.size(); ++f) {
            if (!e.subject.empty() && finger_of(model, e.subject) != f) continue;
            const double d = probe.deepest_m(rec, f);
            if (d > worst) worst = d, worst_t = rec.at(r, 0);
          }
        }
        res.measured = std::max(worst, 0.0);
        res.passed = res.measured <= e.tolerance;
        res.bound = "<= " + number(e.tolerance);
        res.label = e.label.empty() ? "no proxy inside an object" : e.label;
        res.detail = "deepest reach of a proxy sphere into an object (m), at " + number(worst_t) + " s";
        break;
      }
    }
    out.push_back(res);
  }
  // the measures above read a recording with holes (a real-time writer that fell behind): say so
  if (rec.dropped_rows() > 0 && !out.empty()) {
    ExpectationResult res;
    res.label = "every tick recorded";
    res.measured = static_cast<double>(rec.dropped_rows());
    res.bound = "<= 0 ticks dropped";
    res.detail = std::to_string(rec.dropped_rows()) +
                 " ticks were not recorded (the writer fell behind, or a write failed): the expectations above measured the " +
                 std::to_string(rec.rows()) + " that were";
    out.push_back(res);
  }
  return out;
}

}  // namespace graspsim::scenes
