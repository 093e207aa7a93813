// The tick's cost kept in a fixed-size histogram (an hour's run keeps no list of 3.6 million
// times): its quantiles are those of the sorted list to within half a bin, its maximum exact.
#include <gtest/gtest.h>

#include <cmath>

#include "scenes/session/tick_times.hpp"

namespace graspsim::scenes {
namespace {

// 1, 2, ..., 1000 us: the sorted list's value at index floor(q n) is 501 (median), 991 (p99) and
// 1000 (p99.9); each comes back within 0.5 % (half of a 1 % bin), never above the maximum.
TEST(TickTimes, QuantilesAreTheSortedListsToHalfABin) {
  TickTimeHistogram h;
  for (int us = 1000; us >= 1; --us) h.add(us);  // the order does not matter
  const TickTimes t = h.summary();
  EXPECT_LE(std::abs(t.median_us / 501.0 - 1.0), 0.005) << t.median_us;
  EXPECT_LE(std::abs(t.p99_us / 991.0 - 1.0), 0.005) << t.p99_us;
  EXPECT_LE(std::abs(t.p999_us / 1000.0 - 1.0), 0.005) << t.p999_us;
  EXPECT_LE(t.p999_us, 1000.0);
  EXPECT_EQ(t.max_us, 1000.0);
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(sizeof(TickTimeHistogram), TickTimeHistogram::kBins * 8 + 16);  // the same for any run
}

// Two halves pooled are the whole; no tick at all is all zeros.
TEST(TickTimes, PooledHalvesAreTheWhole) {
  TickTimeHistogram odd, even, all;
  for (int us = 1; us <= 1000; ++us) {
    (us % 2 ? odd : even).add(us * 0.37);
    all.add(us * 0.37);
  }
  odd.merge(even);
  const TickTimes a = odd.summary(), b = all.summary();
  EXPECT_EQ(a.median_us, b.median_us);
  EXPECT_EQ(a.p99_us, b.p99_us);
  EXPECT_EQ(a.max_us, b.max_us);
  EXPECT_EQ(TickTimeHistogram().summary().max_us, 0.0);
  EXPECT_EQ(TickTimeHistogram().summary().median_us, 0.0);
}

}  // namespace
}  // namespace graspsim::scenes
