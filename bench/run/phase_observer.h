#pragma once
// Told of every phase the bench loop enters, on the loop's own thread, right after it entered it (the
// phase's first cycle is the one the call is made in). For what must see the loop from inside its
// thread: a test's no-allocation window around the gait (tests/bench/run/bench_loop_allocation_test.cpp).
// Production runs have none; then the loop pays one null check per phase change.

#include <cstdint>

#include <legbench/bench/run/run_phase.h>

namespace legbench::bench {

class PhaseObserver {
 public:
  virtual ~PhaseObserver() = default;
  // Must not block, lock or allocate: it runs inside the cycle.
  virtual void entered(RunPhase phase, std::uint64_t cycle) noexcept = 0;
};

}  // namespace legbench::bench
