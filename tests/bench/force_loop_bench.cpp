// (a) The force loop per contact law on the dense packing, and (b) a user-defined law against the
// built-in law with the same arithmetic. Two views: the law's own pass over a batch of the
// packing's contacts, and a whole Simulation::step() (gather, law, scatter, kick, drift) without
// contact records, and with them for one law; and (c) the step against the number of balls at the
// same packing structure, alone (`BM_step_size`) and against the 20,000-ball packing in
// alternating blocks (`BM_step_size_ratio`).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "scenes.h"

namespace dem::bench {
namespace {

PackedScene& scene(LawCase law) {
  return cached(law, [law] { return std::make_unique<PackedScene>(force_loop_particles, law); });
}

void set_per_contact_counters(benchmark::State& state, std::size_t contacts) {
  state.counters["contacts"] = static_cast<double>(contacts);
  state.counters["time_per_contact"] = benchmark::Counter(
      static_cast<double>(contacts), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_contact_law(benchmark::State& state, LawCase law_case) {
  const ContactLaw& law = scene(law_case).sim->interactions().law(0);
  ContactBatch& batch = scene(law_case).contacts;
  law.evaluate(batch);  // sizes the results outside the timing
  if (law_case == LawCase::user_linear) {
    // Same arithmetic as the built-in linear law: the results must agree bit for bit.
    ContactBatch reference = batch;
    scene(LawCase::linear_none).sim->interactions().law(0).evaluate(reference);
    for (std::size_t k = 0; k < batch.size(); ++k)
      if (batch.result(k).normal_force_N != reference.result(k).normal_force_N ||
          batch.result(k).normal_damping_power_W != reference.result(k).normal_damping_power_W ||
          batch.result(k).elastic_energy_J != reference.result(k).elastic_energy_J) {
        state.SkipWithError("user_linear differs from the built-in linear law");
        return;
      }
  }
  for (auto _ : state) {
    law.evaluate(batch);
    benchmark::DoNotOptimize(batch[ContactField::normal_force_N]);
    benchmark::ClobberMemory();
  }
  set_per_contact_counters(state, batch.size());
  // The kinematics stay frozen, so tangential springs grow until their contact slides.
  std::size_t sliding = 0;
  for (std::size_t k = 0; k < batch.size(); ++k) sliding += batch.result(k).sliding;
  state.counters["sliding_fraction"] = static_cast<double>(sliding) / static_cast<double>(batch.size());
}

/// Times Simulation::step() of s. Every step starts from the same state, so the packing neither
/// relaxes nor triggers a neighbour rebuild; the restore is not timed.
void time_steps(benchmark::State& state, PackedScene& s) {
  for (auto _ : state) {
    s.sim->step();
    state.PauseTiming();
    s.restore();
    state.ResumeTiming();
  }
  set_per_contact_counters(state, s.sim->contact_totals().pair_contacts);
}

void BM_step(benchmark::State& state, LawCase law_case) { time_steps(state, scene(law_case)); }

/// BM_step of the study's law keeping every contact's record, as a run that reads them does
/// (the driver's energy ledger): what the records cost.
void BM_step_contact_records(benchmark::State& state) {
  PackedScene& s = cached(force_loop_particles, [] {
    auto made = std::make_unique<PackedScene>(force_loop_particles, LawCase::hertz_ratio);
    made->sim->set_keep_contact_records(true);
    return made;
  });
  time_steps(state, s);
}

/// The dense packing of n balls with the study's law, built once per n.
PackedScene& sized_scene(std::size_t n) {
  return cached(n, [n] { return std::make_unique<PackedScene>(n, LawCase::hertz_ratio); });
}

/// The step of the study's law on packings of 2,000 to 500,000 balls (first argument), on 1 or 2
/// threads (second): the same structure (contacts per ball) at every size, so that the cost per
/// particle-step shows what the size alone does. Run with --benchmark_enable_random_interleaving
/// to compare the thread counts side by side.
void BM_step_size(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  PackedScene& s = sized_scene(n);
  s.sim->set_thread_count(static_cast<int>(state.range(1)));
  time_steps(state, s);
  state.counters["time_per_particle"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["contacts_per_particle"] =
      static_cast<double>(s.sim->contact_totals().pair_contacts) / static_cast<double>(n);
}

/// Wall time of `steps` steps of s, each from the kept state (restores untimed), after one untimed
/// step that brings the scene back into the cache.
double block_s(PackedScene& s, int threads, int steps) {
  s.sim->set_thread_count(threads);
  s.restore();
  s.sim->step();
  double total_s = 0.0;
  for (int k = 0; k < steps; ++k) {
    s.restore();
    const auto start = std::chrono::steady_clock::now();
    s.sim->step();
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return total_s;
}

/// BM_step_size's cost per particle-step at n balls over that at 20,000, from blocks of steps of
/// the two sizes in turn (about 20 ms of steps each): the two blocks of an iteration see the same
/// machine phase, which on this project's machine drifts by up to 50% within minutes, and the
/// median over the iterations (`cost_vs_20000`) is what the size alone costs. Time: n's blocks.
void BM_step_size_ratio(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  PackedScene& sized = sized_scene(n);
  PackedScene& reference = sized_scene(force_loop_particles);
  auto steps_for = [](std::size_t balls) { return static_cast<int>(std::max<std::size_t>(1, 200000 / balls)); };
  std::vector<double> ratios;
  for (auto _ : state) {
    const double sized_s = block_s(sized, threads, steps_for(n)) / static_cast<double>(steps_for(n) * n);
    const double reference_s = block_s(reference, threads, steps_for(force_loop_particles)) /
                               static_cast<double>(steps_for(force_loop_particles) * force_loop_particles);
    ratios.push_back(sized_s / reference_s);
    state.SetIterationTime(sized_s * static_cast<double>(steps_for(n) * n));
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  const double cost_ratio = ratios[ratios.size() / 2];
  state.counters["cost_vs_20000"] = cost_ratio;
  // The small packings have a larger surface share, fewer contacts per ball (4.83 at 2,000 balls
  // against 5.21 at 20,000): the same ratio per pair contact separates that from the size. (Each
  // step starts from the same state, so the counts are those of every timed step.)
  auto contacts_per_ball = [](const PackedScene& s, std::size_t balls) {
    return static_cast<double>(s.sim->contact_totals().pair_contacts) / static_cast<double>(balls);
  };
  const double contacts_ratio = contacts_per_ball(sized, n) / contacts_per_ball(reference, force_loop_particles);
  state.counters["contacts_per_ball_vs_20000"] = contacts_ratio;
  state.counters["cost_per_contact_vs_20000"] = cost_ratio / contacts_ratio;
}

BENCHMARK_CAPTURE(BM_contact_law, hertz_ratio, LawCase::hertz_ratio);
BENCHMARK_CAPTURE(BM_contact_law, hertz_frictionless, LawCase::hertz_frictionless);
BENCHMARK_CAPTURE(BM_contact_law, hertz_mindlin, LawCase::hertz_mindlin);
BENCHMARK_CAPTURE(BM_contact_law, linear_none, LawCase::linear_none);
BENCHMARK_CAPTURE(BM_contact_law, user_linear, LawCase::user_linear);
BENCHMARK_CAPTURE(BM_step, hertz_ratio, LawCase::hertz_ratio)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_step, hertz_frictionless, LawCase::hertz_frictionless)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_step, hertz_mindlin, LawCase::hertz_mindlin)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_step, linear_none, LawCase::linear_none)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_step, user_linear, LawCase::user_linear)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_step_contact_records)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_step_size)
    ->ArgsProduct({{2000, 6000, 20000, 60000, 200000, 500000}, {1, 2}})
    ->UseRealTime()  // two threads: the main thread's CPU time is not the step's
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_step_size_ratio)
    ->ArgsProduct({{2000, 6000, 60000, 200000, 500000}, {1, 2}})
    ->UseManualTime()
    ->Iterations(31)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dem::bench
