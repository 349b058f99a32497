#pragma once
// What the machine itself gains from T threads at a given moment, for dem_mill_bench
// --speedup-blocks: three kernels timed beside libdem's blocks. The first two share nothing
// between the threads, run on one thread and on T in turn; their ratios bound what any code gets
// from T threads in the same phase of the machine, whose cores share a host with other tenants.
// The third measures what sharing costs:
// - compute: independent multiply-add chains in registers (no memory traffic);
// - memory: sums over a buffer of the simulation's size, split between the threads (the caches
//   and memory bandwidth the threads share);
// - handoff: the time one cache line takes to pass from one core to the other, which a
//   parallel step pays where two threads read what the other wrote (the particles at the
//   boundary between their regions, the force buffers summed across it).
// Each kernel checks its own result, so a compiler that dropped part of the work fails the run.
#include <cstddef>
#include <vector>

namespace dem::bench {

class MachineCeiling {
 public:
  /// buffer_bytes: the memory kernel's working set (the simulation's memory_bytes()).
  explicit MachineCeiling(std::size_t buffer_bytes);
  /// The compute kernel's fixed work done once by each of `threads` threads at the same time:
  /// the wall time over the threads that ran (seconds per unit of work; fewer threads than asked
  /// without OpenMP).
  double compute_s(int threads) const;
  /// Seconds of the memory kernel's fixed work (passes over the whole buffer), shared out
  /// equally between `threads` threads.
  double memory_s(int threads) const;
  /// Nanoseconds per handoff of a cache line between two threads (bumping a shared counter in
  /// turn); 0 without a second thread.
  double handoff_ns() const;

 private:
  std::vector<double> buffer_;
  int passes_;
};

}  // namespace dem::bench
