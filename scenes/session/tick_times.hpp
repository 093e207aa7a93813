#pragma once
// The tick's wall-clock cost over a run of any length in fixed memory: a histogram of bins 1 %
// wide (0.01 us to 230 s, the last bin holding anything slower), so an hour's run keeps 19 KB,
// not 4 bytes a tick. The median and the tail quantiles come back to within half a bin (0.5 %);
// the maximum is exact.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace graspsim::scenes {

/// Wall-clock cost of the session's tick (input to publish), microseconds.
struct TickTimes {
  double median_us = 0.0, p99_us = 0.0, p999_us = 0.0, max_us = 0.0;
};

class TickTimeHistogram {
 public:
  static constexpr double kFirstUs = 0.01;  ///< bin 0 holds everything up to it
  static constexpr double kRatio = 1.01;    ///< bin b >= 1 holds [kFirstUs kRatio^(b-1), kFirstUs kRatio^b)
  static constexpr std::size_t kBins = 2400;

  /// No allocation: called after every tick.
  void add(double us) {
    ++count_;
    max_ = std::max(max_, us);
    std::size_t b = 0;
    if (us > kFirstUs) b = std::min<std::size_t>(kBins - 1, 1 + static_cast<std::size_t>(std::log(us / kFirstUs) / std::log(kRatio)));
    ++bins_[b];
  }
  std::uint64_t count() const { return count_; }
  /// Pools another run's ticks into this one.
  void merge(const TickTimeHistogram& other) {
    for (std::size_t b = 0; b < kBins; ++b) bins_[b] += other.bins_[b];
    count_ += other.count_;
    max_ = std::max(max_, other.max_);
  }

  /// The quantiles as a sorted list of every tick's cost would give them (the value at index
  /// floor(q n)), each the geometric middle of its bin, never above the maximum.
  TickTimes summary() const {
    TickTimes t;
    if (count_ == 0) return t;
    const auto at = [&](double q) {
      const auto k = std::min<std::uint64_t>(count_ - 1, static_cast<std::uint64_t>(q * static_cast<double>(count_)));
      std::uint64_t seen = 0;
      std::size_t b = 0;
      for (; b < kBins; ++b) {
        seen += bins_[b];
        if (seen > k) break;
      }
      const double middle = b == 0 ? kFirstUs : kFirstUs * std::pow(kRatio, static_cast<double>(b) - 0.5);
      return std::min(middle, max_);
    };
    t.median_us = at(0.5);
    t.p99_us = at(0.99);
    t.p999_us = at(0.999);
    t.max_us = max_;
    return t;
  }

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace graspsim::scenes
