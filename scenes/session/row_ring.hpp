#pragma once
// A bounded single-producer single-consumer ring of recorded rows (fixed width, doubles): the
// tick fills a slot and publishes it, the recording's writer thread drains the slots to disk.
// Preallocated once; claim and publish neither allocate, lock nor block. A full ring is the
// producer's to handle: a real-time tick drops the row (and counts it), an offline tick waits for
// room (wait_for_room), which keeps every row and the same bits: offline is not paced.
// The indices only grow (64 bits: 584 million years of ticks at 1 kHz); a slot is index % rows.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace graspsim::scenes {

class RowRing {
 public:
  /// Room for `rows` rows (at least 1) of `columns` values.
  RowRing(std::size_t rows, std::size_t columns)
      : rows_(rows == 0 ? 1 : rows), columns_(columns), slots_(rows_ * columns, 0.0) {}
  RowRing(const RowRing&) = delete;
  RowRing& operator=(const RowRing&) = delete;

  std::size_t capacity() const { return rows_; }
  std::size_t columns() const { return columns_; }

  // The producer (the tick).
  /// The next free slot to fill, or an empty span when the ring is full.
  std::span<double> claim() {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= rows_) return {};
    return {slots_.data() + (h % rows_) * columns_, columns_};
  }
  /// Hands the slot claim() gave to the consumer.
  void publish() { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }
  /// Blocks until a slot is free (offline runs only: the consumer's release() wakes it).
  void wait_for_room() const {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    for (std::uint64_t t = tail_.load(std::memory_order_acquire); h - t >= rows_; t = tail_.load(std::memory_order_acquire))
      tail_.wait(t, std::memory_order_acquire);
  }

  // The consumer (the writer thread).
  /// Rows published and not yet released.
  std::size_t ready() const {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_relaxed));
  }
  /// The k-th ready row (k < ready()).
  std::span<const double> front(std::size_t k) const {
    return {slots_.data() + ((tail_.load(std::memory_order_relaxed) + k) % rows_) * columns_, columns_};
  }
  /// Gives the first n ready rows' slots back to the producer.
  void release(std::size_t n) {
    tail_.fetch_add(n, std::memory_order_release);
    tail_.notify_one();
  }

 private:
  std::size_t rows_, columns_;
  std::vector<double> slots_;
  // apart, so that the producer's and the consumer's stores do not share a cache line
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
};

}  // namespace graspsim::scenes
