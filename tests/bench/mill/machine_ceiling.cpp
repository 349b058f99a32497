#include "machine_ceiling.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dem::bench {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int chains = 16;  // enough independent chains to keep the multiply-add units busy
constexpr long compute_iterations = 4'000'000;  // about 5 ms on one core of the project's machine
constexpr std::size_t memory_bytes_per_run = std::size_t{64} << 20;
constexpr long handoffs = 20'000;  // about 5 ms at the project machine's 250 ns
constexpr double chain_factor = 0.999999, chain_offset = 1e-6;

// x_{k+1} = a x_k + b from x_0 = 2: x_n = 2 a^n + b (1 - a^n) / (1 - a), each chain the same
// (the fixed point b / (1 - a) is 1, so x_n tells how many steps ran).
double run_chains(long iterations) {
  double x[chains];
  for (double& v : x) v = 2.0;
  for (long k = 0; k < iterations; ++k)
    for (double& v : x) v = v * chain_factor + chain_offset;
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / chains;
}

double chain_closed_form(long iterations) {
  const double a_n = std::pow(chain_factor, static_cast<double>(iterations));
  return 2.0 * a_n + chain_offset * (1.0 - a_n) / (1.0 - chain_factor);
}

double sum_range(const double* first, const double* last) {
  double s[8] = {};
  const double* at = first;
  for (; at + 8 <= last; at += 8)
    for (int k = 0; k < 8; ++k) s[k] += at[k];
  double sum = 0.0;
  for (; at < last; ++at) sum += *at;
  for (double v : s) sum += v;
  return sum;
}

void check(bool ok, const std::string& kernel, double got, double expected) {
  if (!ok)
    throw std::runtime_error("machine ceiling: the " + kernel + " kernel gave " + std::to_string(got) + ", expected " +
                             std::to_string(expected) + " (work dropped or miscompiled)");
}

template <class F>
double timed_on(int threads, F&& work) {
  const auto start = Clock::now();
#pragma omp parallel num_threads(threads)
  {
#ifdef _OPENMP
    work(omp_get_thread_num(), omp_get_num_threads());
#else
    static_cast<void>(threads);
    work(0, 1);
#endif
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

MachineCeiling::MachineCeiling(std::size_t buffer_bytes)
    : buffer_(std::max<std::size_t>(buffer_bytes / sizeof(double), 1024), 1.0),
      passes_(static_cast<int>(std::max<std::size_t>(1, memory_bytes_per_run / (buffer_.size() * sizeof(double))))) {}

double MachineCeiling::compute_s(int threads) const {
  std::vector<double> result(threads, 0.0);
  int team_seen = 1;  // fewer than asked without OpenMP
  const double seconds = timed_on(threads, [&](int t, int team) {
    if (t == 0) team_seen = team;
    result[t] = run_chains(compute_iterations);
  });
  const double expected = chain_closed_form(compute_iterations);
  for (int t = 0; t < team_seen; ++t) check(std::abs(result[t] - expected) <= 1e-9 * expected, "compute", result[t], expected);
  return seconds / team_seen;
}

double MachineCeiling::memory_s(int threads) const {
  std::vector<double> result(threads, 0.0);
  const std::size_t n = buffer_.size();
  const double seconds = timed_on(threads, [&](int t, int team) {
    const double* first = buffer_.data() + n * t / team;
    const double* last = buffer_.data() + n * (t + 1) / team;
    for (int pass = 0; pass < passes_; ++pass) result[t] += sum_range(first, last);
  });
  double total = 0.0;
  for (double r : result) total += r;
  const double expected = static_cast<double>(n) * passes_;  // every entry is 1: exact in double
  check(total == expected, "memory", total, expected);
  return seconds;
}

double MachineCeiling::handoff_ns() const {
  // Thread t waits for an even (t = 0) or odd (t = 1) count, then bumps it: each bump moves the
  // counter's line to the other core.
  alignas(64) std::atomic<long> counter{0};
  int team_seen = 1;
  const double seconds = timed_on(2, [&](int t, int team) {
    if (t == 0) team_seen = team;
    if (team < 2) return;
    for (long next = t; next < handoffs; next += 2) {
      // Yield now and then: on a loaded machine the other thread may be off its core.
      for (int spins = 1; counter.load(std::memory_order_acquire) != next; ++spins)
        if (spins % 4096 == 0) std::this_thread::yield();
      counter.store(next + 1, std::memory_order_release);
    }
  });
  if (team_seen < 2) return 0.0;
  check(counter.load() == handoffs, "handoff", static_cast<double>(counter.load()), static_cast<double>(handoffs));
  return 1e9 * seconds / static_cast<double>(handoffs);
}

}  // namespace dem::bench
