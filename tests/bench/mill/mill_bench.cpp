// dem_mill_bench: wall time of libdem on a scene file, for the side-by-side comparison with
// LIGGGHTS (tests/bench/liggghts_compare.py) and the cost-versus-size curve.
//
//   dem_mill_bench SCENE.json [--set key.path=value ...] [--threads T] [--steps N]
//                  [--split-at STEP] [--state FILE] [--write-state FILE]
//                  [--write-all-state FILE] [--driver DIR]
//                  [--contact-records] [--balance-by-time] [--contested F]
//                  [--speedup-blocks B] [--contested-blocks B]
//
// --threads T     threads of the step (default: OpenMP's default, OMP_NUM_THREADS)
// --steps N       steps to run (default: the scene's duration / dt)
// --split-at S    also time steps 1..S and S+1..N apart (the dense phase of a mill run from 0.1 s)
// --state FILE    start the media from a final_state.csv (by id; time still starts at 0)
// --write-state F write the media's final state (final_state.csv format)
// --write-all-state F  the same with every ball, the blades' too (for another code's input file;
//                 with --steps 0 the scene as loaded, e.g. the blades turned and the media from
//                 --state)
// --driver DIR    run the whole `dem run` driver (the scene's observers and outputs, into DIR;
//                 --set output.energy_balance=false etc. turn them off) instead of bare
//                 Simulation::step() calls; wall_s is then its step loop (summary.json's
//                 run.loop_wall_time_s: observers, time-series rows and snapshots in, the setup and
//                 the final state and summary out, as in LIGGGHTS' "Loop time"), driver_call_wall_s
//                 the whole call; adds the observers' heap bytes per ball
// --contact-records  keep every step's contact records (SimulationSettings::keep_contact_records;
//                 the driver does only with output.collisions); without it the bare steps keep
//                 none, as nothing reads them
// --balance-by-time  split the force pass by the threads' measured speed
//                 (SimulationSettings::balance_threads_by_time; the same run, bitwise)
// --contested F   the fraction of each share's pair items next to a cut that either thread may
//                 take (SimulationSettings::contested_items_fraction; the same run, bitwise), on
//                 every pass: without it the pass times itself with and without the default pool
//                 and uses the faster (SimulationSettings::contested_pool_by_time)
// --speedup-blocks B  the speed-up of --threads T over one thread within this one run: blocks of
//                 B steps on 1 and on T threads in turn (pairs, the order swapped from pair to
//                 pair), after one untimed step (the first neighbour build), --steps in all. The
//                 machine's speed drifts by up to 50% within minutes; two blocks a fraction of a
//                 second apart see the same phase, so the median of the pairs' ratios is steadier
//                 than separate runs' times. After each pair, the machine's own gain from T
//                 threads at that moment and the cost of passing a cache line between two cores
//                 (machine_ceiling.h), so that libdem's speed-up can be read against them.
// --contested-blocks B  the same pairs of blocks on --threads T, one with the library's default
//                 contested fraction and one with --contested F: contested_ratio_median is F's
//                 time over the default's, with the machine's handoff time beside it. With
//                 --driver too, the blocks are those of the driver's loop, its outputs included;
//                 a block ends at the next step's force pass, so P pairs take 2 + 2 P B steps.
// Prints one JSON object: wall times, ns per particle-step, contacts, rebuilds, memory per ball,
// and the force passes on several threads with and without the contested pool.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "dem/core/error.h"
#include "dem/io/scene.h"
#include "dem/io/scene_run.h"
#include "dem/io/state_csv.h"
#include "dem/simulation/contact_pass_observer.h"
#include "machine_ceiling.h"

namespace {

using Clock = std::chrono::steady_clock;

/// Peak and current resident set of this process (kB), from /proc/self/status.
std::pair<long, long> resident_kB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long peak = 0, now = 0;
  while (in >> key) {
    if (key == "VmHWM:") in >> peak;
    else if (key == "VmRSS:") in >> now;
  }
  return {peak, now};
}

struct Options {
  std::string scene_path, state_in, state_out, all_state_out, driver_dir;
  std::vector<std::string> overrides;
  bool contact_records = false, balance_by_time = false;
  int threads = 0;
  double contested = -1.0;  ///< < 0: the library's default
  long long steps = -1, split_at = -1, speedup_blocks = 0, contested_blocks = 0;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw dem::InputError(a + " needs a value");
      return argv[++k];
    };
    if (a == "--set") o.overrides.push_back(value());
    else if (a == "--threads") o.threads = std::stoi(value());
    else if (a == "--steps") {
      o.steps = std::stoll(value());
      if (o.steps < 0) throw dem::InputError("--steps " + std::to_string(o.steps) + ": must be >= 0");
    }
    else if (a == "--split-at") o.split_at = std::stoll(value());
    else if (a == "--state") o.state_in = value();
    else if (a == "--write-state") o.state_out = value();
    else if (a == "--write-all-state") o.all_state_out = value();
    else if (a == "--driver") o.driver_dir = value();
    else if (a == "--contact-records") o.contact_records = true;
    else if (a == "--balance-by-time") o.balance_by_time = true;
    else if (a == "--contested") o.contested = std::stod(value());
    else if (a == "--speedup-blocks") o.speedup_blocks = std::stoll(value());
    else if (a == "--contested-blocks") o.contested_blocks = std::stoll(value());
    else if (!a.empty() && a[0] == '-') throw dem::InputError("unknown option '" + a + "'");
    else if (o.scene_path.empty()) o.scene_path = a;
    else throw dem::InputError("more than one scene file given");
  }
  if (o.scene_path.empty()) throw dem::InputError("no scene file given");
  if (o.speedup_blocks < 0) throw dem::InputError("--speedup-blocks " + std::to_string(o.speedup_blocks) + ": must be > 0");
  if (o.contested_blocks < 0)
    throw dem::InputError("--contested-blocks " + std::to_string(o.contested_blocks) + ": must be > 0");
  if (o.speedup_blocks > 0 && o.contested_blocks > 0)
    throw dem::InputError("--speedup-blocks and --contested-blocks: give one of them");
  if ((o.speedup_blocks > 0 || o.contested_blocks > 0) && (o.threads < 2 || o.split_at > 0))
    throw dem::InputError("--speedup-blocks and --contested-blocks need --threads T with T >= 2, and no --split-at");
  if (o.speedup_blocks > 0 && !o.driver_dir.empty()) throw dem::InputError("--speedup-blocks: not with --driver");
  if (o.contested_blocks > 0 && o.contested < 0.0) throw dem::InputError("--contested-blocks needs --contested F");
  return o;
}

void load_state(dem::ParticleStore& p, const std::string& path) {
  for (const dem::StateRow& row : dem::read_state_csv(path)) {
    if (!p.contains(row.id)) throw dem::InputError(path + ": particle id " + std::to_string(row.id) + " is not in the scene");
    const std::uint32_t k = p.index_of(row.id);
    p.position_m[k] = row.position_m;
    p.velocity_m_per_s[k] = row.velocity_m_per_s;
    p.angular_velocity_rad_per_s[k] = row.angular_velocity_rad_per_s;
  }
}

/// Seconds of each arm's block, pair by pair, with the machine's handoff time after each pair.
struct BlockPairs {
  std::vector<double> arm0_s, arm1_s, handoff_ns;
  /// Block b's arm: the order of the two swapped from pair to pair.
  static int arm_of(long long b) { return (b / 2) % 2 == 0 ? int(b % 2) : 1 - int(b % 2); }
};

/// --contested-blocks with --driver: the driver's loop cannot be cut into blocks from outside, so
/// an observer of its force passes switches the fraction and times the blocks. A fraction set
/// during a pass takes effect at the next pass's plan, so each block's is set one pass before
/// the block begins. Block b holds the passes of steps 2 + b B to 1 + (b + 1) B (the first step,
/// the neighbour build, is untimed); the driver's work after each step counts in its block.
class ContestedBlocksInDriver final : public dem::ContactPassObserver {
 public:
  ContestedBlocksInDriver(dem::Simulation& sim, long long block_steps, std::array<double, 2> fractions,
                          const dem::bench::MachineCeiling& ceiling, BlockPairs& pairs)
      : sim_(sim), block_steps_(block_steps), fractions_(fractions), ceiling_(ceiling), pairs_(pairs) {}
  void start_pass(const dem::Simulation& sim, std::size_t) override {
    const long long k = static_cast<long long>(sim.step_count());  // the pass of step k + 1
    if (k >= 1 && (k - 1) % block_steps_ == 0 && k != last_boundary_) {
      last_boundary_ = k;
      const long long b = (k - 1) / block_steps_;  // block b begins, block b - 1 ends
      if (b >= 1) {
        const double block_s = std::chrono::duration<double>(Clock::now() - block_start_).count();
        if ((b - 1) % 2 == 0) {
          first_of_pair_s_ = block_s;
        } else {
          const bool arm0_first = BlockPairs::arm_of(b - 2) == 0;
          pairs_.arm0_s.push_back(arm0_first ? first_of_pair_s_ : block_s);
          pairs_.arm1_s.push_back(arm0_first ? block_s : first_of_pair_s_);
          pairs_.handoff_ns.push_back(ceiling_.handoff_ns());  // outside the blocks
        }
      }
      block_start_ = Clock::now();
    }
    if (k % block_steps_ == 0) sim_.set_contested_items_fraction(fractions_[BlockPairs::arm_of(k / block_steps_)]);
  }
  void observe_group(const dem::Simulation&, const dem::ObservedContactGroup&) override {}

 private:
  dem::Simulation& sim_;
  long long block_steps_;
  std::array<double, 2> fractions_;
  const dem::bench::MachineCeiling& ceiling_;
  BlockPairs& pairs_;
  long long last_boundary_ = 0;
  Clock::time_point block_start_;
  double first_of_pair_s_ = 0.0;
};

int run(const Options& o) {
  nlohmann::json scene_json = dem::io::read_json_file(o.scene_path);
  for (const std::string& s : o.overrides) dem::io::apply_override(scene_json, s);
  if (!o.driver_dir.empty() && o.steps >= 0)
    scene_json["time"]["duration"] = double(o.steps) * scene_json["time"]["dt"].get<double>();
  dem::io::Scene scene = dem::io::build_scene(std::move(scene_json));
  dem::Simulation& sim = *scene.simulation;
  if (o.threads > 0) sim.set_thread_count(o.threads);
  sim.set_keep_contact_records(o.contact_records);  // run_scene turns them on for its ledger
  sim.set_balance_threads_by_time(o.balance_by_time);
  const double default_contested = sim.settings().contested_items_fraction;
  if (o.contested >= 0.0) {  // a fixed pool, on every pass
    sim.set_contested_items_fraction(o.contested);
    sim.set_contested_pool_by_time(false);
  }
  if (!o.state_in.empty()) load_state(sim.particles(), o.state_in);
  const long long steps = o.steps >= 0 ? o.steps : static_cast<long long>(scene.steps());
  const std::size_t n = sim.particles().size();
  auto write_states = [&] {
    if (!o.state_out.empty()) dem::write_state_csv(o.state_out, sim.particles(), true);
    if (!o.all_state_out.empty()) dem::write_state_csv(o.all_state_out, sim.particles(), false);
  };
  if (steps == 0) {  // the scene as loaded: nothing timed, no neighbour list yet
    write_states();
    fmt::print("{{\"particles\": {}, \"steps\": 0}}\n", n);
    return 0;
  }

  // Block pairs of --speedup-blocks or --contested-blocks: seconds in arm 0 (one thread; the
  // default contested fraction) and in arm 1 (o.threads; --contested F), and the threads used.
  const bool speedup = o.speedup_blocks > 0;
  const long long block_steps = speedup ? o.speedup_blocks : o.contested_blocks;
  BlockPairs pairs;
  // The machine's gain from T threads in the same moments: one thread's time over T threads',
  // per unit of the compute kernel's work and for the memory kernel's whole work.
  std::vector<double> machine_compute_speedup, machine_memory_speedup;
  int threads_used = 0;
  auto timed_block = [&](int arm) {
    if (speedup) sim.set_thread_count(arm == 0 ? 1 : o.threads);
    else sim.set_contested_items_fraction(arm == 0 ? default_contested : o.contested);
    const auto t0 = Clock::now();
    for (long long s = 0; s < block_steps; ++s) sim.step();
    if (!speedup || arm == 1) threads_used = std::max(threads_used, sim.threads_used());
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };

  const auto start = Clock::now();
  auto split_time = start;
  double driver_observer_bytes_per_ball = 0.0, driver_loop_s = 0.0;
  auto run_driver = [&] {
    const nlohmann::json run = dem::io::run_scene(scene, {o.driver_dir, false})["run"];
    driver_observer_bytes_per_ball = run["memory_bytes_per_ball"]["observers"].get<double>();
    driver_loop_s = run["loop_wall_time_s"].get<double>();
  };
  if (block_steps > 0 && !o.driver_dir.empty()) {
    const dem::bench::MachineCeiling ceiling(sim.memory_bytes());
    ContestedBlocksInDriver blocks(sim, block_steps, {default_contested, o.contested}, ceiling, pairs);
    const dem::ScopedContactObserver observed(sim, blocks);
    run_driver();
    threads_used = sim.threads_used();
    if (pairs.arm0_s.empty()) throw dem::InputError("--steps must be more than 1 + 2 x the blocks' steps");
    sim.set_contested_items_fraction(o.contested);
  } else if (block_steps > 0) {
    sim.step();  // the first neighbour build, outside the blocks
    const dem::bench::MachineCeiling ceiling(sim.memory_bytes());
    for (long long pair = 0; (pair + 1) * 2 * block_steps < steps; ++pair) {
      const bool arm0_first = BlockPairs::arm_of(2 * pair) == 0;
      const double a = timed_block(arm0_first ? 0 : 1), b = timed_block(arm0_first ? 1 : 0);
      pairs.arm0_s.push_back(arm0_first ? a : b);
      pairs.arm1_s.push_back(arm0_first ? b : a);
      if (speedup) {
        auto ratio_of = [&](auto&& kernel_s) {  // one thread's time over T threads', in the same order as the blocks
          const double first = kernel_s(arm0_first ? 1 : o.threads), second = kernel_s(arm0_first ? o.threads : 1);
          return arm0_first ? first / second : second / first;
        };
        machine_compute_speedup.push_back(ratio_of([&](int t) { return ceiling.compute_s(t); }));
        machine_memory_speedup.push_back(ratio_of([&](int t) { return ceiling.memory_s(t); }));
      }
      pairs.handoff_ns.push_back(ceiling.handoff_ns());
    }
    if (pairs.arm0_s.empty()) throw dem::InputError("--steps must be more than 2 x the blocks' steps");
    sim.set_thread_count(o.threads);
    if (!speedup) sim.set_contested_items_fraction(o.contested);
  } else if (!o.driver_dir.empty()) {
    run_driver();
  } else {
    for (long long s = 1; s <= steps; ++s) {
      sim.step();
      if (s == o.split_at) split_time = Clock::now();
    }
  }
  const auto end = Clock::now();
  const double call_s = std::chrono::duration<double>(end - start).count();
  const double wall_s = o.driver_dir.empty() ? call_s : driver_loop_s;
  write_states();

  const auto [peak_kB, now_kB] = resident_kB();
  const dem::ContactTotals& c = sim.contact_totals();
  std::string json = fmt::format(
      "{{\"particles\": {}, \"steps\": {}, \"threads\": {}, \"driver\": {}, \"contact_records\": {}, "
      "\"balance_by_time\": {}, \"contested_fraction\": {}, \"wall_s\": {:.6g}, "
      "\"ns_per_particle_step\": {:.5g}, \"particle_steps_per_s\": {:.5g}, \"neighbour_rebuilds\": {}, "
      "\"pair_candidates\": {}, \"pair_contacts\": {}, \"wall_contacts\": {}, \"library_bytes_per_ball\": {:.1f}, "
      "\"store_bytes_per_ball\": {:.1f}, \"neighbour_list_bytes_per_ball\": {:.1f}, \"peak_rss_bytes_per_ball\": {:.1f}, "
      "\"force_pass_on_threads_s\": {:.6g}, \"barrier_wait_s\": [{:.4g}], \"contested_pool_by_time\": {}, "
      "\"passes_with_pool\": {}, \"passes_without_pool\": {}, \"light_steps_on_one_thread\": {}, "
      "\"light_steps_on_several\": {}, \"steps_with_inexact_force_sums\": {}",
      n, sim.step_count(), sim.thread_count(), o.driver_dir.empty() ? "false" : "true",
      sim.settings().keep_contact_records ? "true" : "false", sim.settings().balance_threads_by_time ? "true" : "false",
      sim.settings().contested_items_fraction, wall_s,
      1e9 * wall_s / (double(n) * double(sim.step_count())), double(n) * double(sim.step_count()) / wall_s,
      sim.neighbours().rebuild_count(), sim.neighbours().pairs().size(), c.pair_contacts, c.wall_contacts,
      double(sim.memory_bytes()) / double(n), double(sim.particles().memory_bytes()) / double(n),
      double(sim.neighbours().memory_bytes()) / double(n), 1024.0 * double(peak_kB) / double(n),
      sim.thread_waits().force_pass_s, fmt::join(sim.thread_waits().barrier_wait_s, ", "),
      sim.settings().contested_pool_by_time ? "true" : "false", sim.thread_waits().passes_with_pool,
      sim.thread_waits().passes_without_pool, sim.thread_waits().light_steps_on_one_thread,
      sim.thread_waits().light_steps_on_several, sim.steps_with_inexact_sums());
  if (!o.driver_dir.empty())
    json += fmt::format(", \"driver_observer_bytes_per_ball\": {:.1f}, \"driver_call_wall_s\": {:.6g}",
                        driver_observer_bytes_per_ball, call_s);
  if (o.split_at > 0 && o.split_at < steps && o.driver_dir.empty()) {
    const double first_s = std::chrono::duration<double>(split_time - start).count();
    const double second_s = wall_s - first_s;
    json += fmt::format(
        ", \"split_at\": {}, \"first_wall_s\": {:.6g}, \"second_wall_s\": {:.6g}, \"second_ns_per_particle_step\": {:.5g}",
        o.split_at, first_s, second_s, 1e9 * second_s / (double(n) * double(steps - o.split_at)));
  }
  if (!pairs.arm0_s.empty()) {
    auto quantile = [](std::vector<double> v, double q) {
      std::sort(v.begin(), v.end());
      return v[static_cast<std::size_t>(q * double(v.size() - 1) + 0.5)];
    };
    auto quartiles = [&](const std::string& key, const std::vector<double>& v) {
      return fmt::format("\"{0}_median\": {1:.4g}, \"{0}_q1\": {2:.4g}, \"{0}_q3\": {3:.4g}", key,
                         quantile(v, 0.5), quantile(v, 0.25), quantile(v, 0.75));
    };
    std::vector<double> ratio;  // the speed-up (arm 0's time over arm 1's), or F's time over the default's
    const std::vector<double>&arm0_s = pairs.arm0_s, &arm1_s = pairs.arm1_s;
    for (std::size_t k = 0; k < arm0_s.size(); ++k) ratio.push_back(speedup ? arm0_s[k] / arm1_s[k] : arm1_s[k] / arm0_s[k]);
    const double per_step = 1e9 / (double(n) * double(block_steps));
    json += fmt::format(", \"{}\": {}, \"block_pairs\": {}, \"threads_used\": {}, ", speedup ? "speedup_blocks" : "contested_blocks",
                        block_steps, ratio.size(), threads_used);
    if (speedup)
      json += fmt::format(
          "{}, \"one_thread_ns_per_particle_step_median\": {:.5g}, \"threads_ns_per_particle_step_median\": {:.5g}, "
          "{}, {}, ",
          quartiles("speedup", ratio), per_step * quantile(arm0_s, 0.5), per_step * quantile(arm1_s, 0.5),
          quartiles("machine_compute_speedup", machine_compute_speedup),
          quartiles("machine_memory_speedup", machine_memory_speedup));
    else
      json += fmt::format(
          "\"default_contested_fraction\": {}, {}, \"default_ns_per_particle_step_median\": {:.5g}, "
          "\"contested_ns_per_particle_step_median\": {:.5g}, ",
          default_contested, quartiles("contested_ratio", ratio), per_step * quantile(arm0_s, 0.5),
          per_step * quantile(arm1_s, 0.5));
    json += quartiles("machine_handoff_ns", pairs.handoff_ns);
  }
  std::cout << json << "}" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_mill_bench: %s\n", e.what());
    return 1;
  }
}
