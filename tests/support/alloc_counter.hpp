#pragma once
// Counts global operator new calls, so tests can assert that a tick allocates nothing after
// warm-up (docs/architecture.md: nothing allocates in the tick). Linking graspsim_test_support
// replaces operator new.
#include <cstddef>

namespace graspsim::test {

// Number of operator new calls made by this process so far (all threads).
std::size_t allocation_count();

// Counts the allocations made between construction and count().
class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()) {}
  std::size_t count() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace graspsim::test
