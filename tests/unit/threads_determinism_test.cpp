// Threads change nothing: a small mill-like scene (a pot, a turning blade of prescribed balls,
// frictional Hertz contacts, gravity, spatial sorting switched on) run for a few hundred steps
// with 1 and with 2 threads gives bitwise the same state, forces and contact totals. The work
// items form shares, each adding its contacts into its own buffer, and each particle adds the
// shares; every contact's loads are rounded onto a grid on which these sums are exact
// (Simulation::force_sum_grid), so the order and grouping do not matter and no tolerance is
// needed; a difference in the last bit would grow and show here. So 3 and 4 threads (3 and 4
// shares, cut elsewhere) and the split by the threads' measured speed (balance_threads_by_time)
// give the same run too, sums over the contacts included: the work items, and so the contact
// groups, do not depend on the split (the wall items are fixed chunks of each wall's list). And
// since 1 and 2 threads would agree even if both lost a contact the same way, every particle's
// force and torque is checked against the sum of the kept contact records, to within the grid's
// rounding (with 1 to 4 threads). Without contact records (each thread's scratch batch reused
// item after item) the run is bitwise the same again. The threads' waits at the force pass's
// barrier are accounted (Simulation::thread_waits). The energy ledger and the time-step error
// estimate, which read the contacts on the threads of the step, are bitwise the same on 1, 2 and
// 3 threads, split either way; so are the contact statistics and the layer velocities, whose
// samples run on those threads too. Asking for the partners' data ahead of the kinematics
// (SimulationSettings::prefetch_partners_min_particles) changes nothing either.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <random>

#include "dem/accounting/contact_statistics.h"
#include "dem/accounting/energy_ledger.h"
#include "dem/accounting/layer_velocity_profile.h"
#include "dem/accounting/timestep_error_estimate.h"
#include "dem/contact/contact_law_spec.h"
#include "dem/core/error.h"
#include "dem/geometry/rotating_body.h"
#include "dem/neighbour/pair_search.h"
#include "dem/particles/prescribed_motion.h"
#include "dem/simulation/contact_pass_observer.h"
#include "support/accounting_scenes.h"
#include "support/scenes.h"

using namespace dem;

namespace {

struct Outcome {
  std::vector<ParticleId> id;
  std::vector<Vec3> x, v, w, f;
  ContactTotals totals;
  std::size_t rebuilds = 0;
  int threads_used = 0;
  double contact_force_sum_N = 0.0;
  std::size_t inexact_sum_steps = 0;
};

/// Particles whose position, velocity, spin or force differ in any bit.
std::size_t differing(const Outcome& a, const Outcome& b) {
  std::size_t count = 0;
  for (std::size_t k = 0; k < a.x.size(); ++k)
    count += a.x[k] != b.x[k] || a.v[k] != b.v[k] || a.w[k] != b.w[k] || a.f[k] != b.f[k];
  return count;
}

/// Where mill_like_scene puts its large balls, above the blade's plane.
const Vec3 large_ball_centres_m[] = {{0.012, 0.0, 0.02}, {-0.012, 0.0, 0.02}, {0.0, 0.014, 0.02}};

/// 2,600 balls of 1.5 mm in a pot of 30 mm radius: a simple cubic lattice pressed by 1 um at
/// every contact (and onto the floor), with random velocities and spins, around a blade of 9
/// prescribed balls turning at 600 rpm; with large_ball_radius_m > 0, three balls of that radius
/// in the lattice's place, moving down into it at 0.5 m/s.
std::unique_ptr<Simulation> mill_like_scene(int threads, Integrator integrator, bool records = true,
                                            bool balance_by_time = false,
                                            std::size_t prefetch_min_particles = SimulationSettings{}.prefetch_partners_min_particles,
                                            double large_ball_radius_m = 0.0) {
  ContactLawSpec law;
  law.normal.incremental = true;
  law.tangential = {TangentialModel::linear_ratio, 0.2};
  law.damping.rule = DampingRule::study;
  law.friction_coefficient = 0.2;
  SimulationSettings settings{2e-6, integrator, {0, 0, -9.81}, 3e-4};
  settings.threads = threads;
  settings.spatial_sort_every_rebuilds = 2;
  settings.spatial_sort_min_particles = 1000;
  settings.keep_contact_records = records;
  settings.balance_threads_by_time = balance_by_time;
  settings.prefetch_partners_min_particles = prefetch_min_particles;
  settings.min_work_per_thread = 0;  // a light scene, on every thread asked for
  auto sim = test::one_material(settings, law);
  test::add_pot(*sim, 0.03, 0.1);
  const double r = 1.5e-3, pitch = 2 * r - 1e-6, blade_z = r + 3 * pitch;
  std::vector<double> radii;
  for (int k = 0; k < 9; ++k) radii.push_back(0.004 + 0.003 * k);
  test::add_blade(*sim, radii, blade_z, r, RotationSchedule{600.0, 0.0});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double density = sim->interactions().materials()[0].density_kg_per_m3;
  for (int k = 0; sim->particles().size() < 2609; ++k) {
    const int i = k % 19, j = (k / 19) % 19, l = k / 361;
    const Vec3 x(pitch * (i - 9), pitch * (j - 9), r - 1e-6 + pitch * l);
    if (std::hypot(x.x(), x.y()) > 0.0285) continue;
    bool clear = true;
    for (double b : radii) clear = clear && (x - Vec3(b, 0, blade_z)).norm() > 2 * r + 5e-5;
    if (large_ball_radius_m > 0.0)
      for (const Vec3& c : large_ball_centres_m) clear = clear && (x - c).norm() > large_ball_radius_m + r - 1e-6;
    if (!clear) continue;
    sim->particles().add({-1, 0, r, density, x, Vec3(u(rng), u(rng), u(rng)) * 0.3, Vec3(u(rng), u(rng), u(rng)) * 50.0});
  }
  if (large_ball_radius_m > 0.0)
    for (const Vec3& c : large_ball_centres_m)
      sim->particles().add({-1, 0, large_ball_radius_m, density, c, Vec3(0.0, 0.0, -0.5), Vec3(0.0, 0.0, 0.0)});
  return sim;
}

/// Runs `steps` steps and returns the outcome, by stable id.
Outcome run_steps(Simulation& sim, int steps, bool records) {
  for (int s = 0; s < steps; ++s) sim.step();

  Outcome out;
  const ParticleStore& p = sim.particles();
  // By stable id: the store is reordered by the spatial sort.
  for (ParticleId id = 0; id < static_cast<ParticleId>(p.size()); ++id) {
    const std::uint32_t k = p.index_of(id);
    out.id.push_back(id);
    out.x.push_back(p.position_m[k]);
    out.v.push_back(p.velocity_m_per_s[k]);
    out.w.push_back(p.angular_velocity_rad_per_s[k]);
    out.f.push_back(p.force_N[k]);
  }
  out.totals = sim.contact_totals();
  out.rebuilds = sim.neighbours().rebuild_count();
  out.threads_used = sim.threads_used();
  out.inexact_sum_steps = sim.steps_with_inexact_sums();
  if (records) out.contact_force_sum_N = test::contact_force_sum(sim);
  return out;
}

Outcome run(int threads, Integrator integrator, int steps, bool records = true, bool balance_by_time = false,
            std::size_t prefetch_min_particles = SimulationSettings{}.prefetch_partners_min_particles) {
  auto sim = mill_like_scene(threads, integrator, records, balance_by_time, prefetch_min_particles);
  return run_steps(*sim, steps, records);
}

/// How a run splits its work: on how many threads, and whether by measured speed.
struct Split {
  int threads;
  bool balance_by_time;
};

/// A run with the work split otherwise than `one`'s: the same trajectory, bitwise, from exact
/// force sums, and the same sums over the contacts, bitwise: the work items, and so the contact
/// groups, do not depend on the split (the wall items are fixed chunks of each wall's list).
void check_same_run(const Outcome& one, const Outcome& other) {
  CHECK(other.rebuilds == one.rebuilds);
  CHECK(other.totals.pair_contacts == one.totals.pair_contacts);
  CHECK(other.totals.wall_contacts == one.totals.wall_contacts);
  CHECK(other.totals.elastic_energy_J == one.totals.elastic_energy_J);
  CHECK(other.totals.friction_power_W == one.totals.friction_power_W);
  CHECK(other.contact_force_sum_N == one.contact_force_sum_N);
  CHECK(differing(one, other) == 0);
  // Every pass's loads fitted its grid, so the sums were exact (Simulation::force_sum_grid).
  CHECK(one.inexact_sum_steps == 0);
  CHECK(other.inexact_sum_steps == 0);
}

}  // namespace

TEST_CASE("Threads: 1 and 2 threads give bitwise the same run", "[simulation][threads]") {
  for (Integrator integrator : {Integrator::velocity_verlet, Integrator::forward_euler}) {
    INFO(to_string(integrator));
    const Outcome one = run(1, integrator, 300), two = run(2, integrator, 300);
    // The run must have done what the test is about: many contacts, rebuilds and sorts.
    REQUIRE(one.totals.pair_contacts > 500);
    REQUIRE(one.totals.wall_contacts > 50);
    REQUIRE(one.rebuilds >= 3);
    REQUIRE(one.threads_used == 1);
    REQUIRE(two.threads_used == 2);
    check_same_run(one, two);
  }
}

TEST_CASE("Threads: the partners' data asked for ahead of the kinematics change nothing, bitwise",
          "[simulation][threads]") {
  // 2,609 particles: below the default threshold, so `plain` asks for nothing ahead.
  REQUIRE(SimulationSettings{}.prefetch_partners_min_particles > 2609);
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    const Outcome plain = run(threads, Integrator::velocity_verlet, 300);
    const Outcome asked = run(threads, Integrator::velocity_verlet, 300, true, false, 0);
    REQUIRE(plain.totals.pair_contacts > 500);
    REQUIRE(plain.rebuilds >= 3);
    check_same_run(plain, asked);
  }
}

TEST_CASE("Threads: with three large balls searched outside the cells, 1, 2 and 3 threads give bitwise the same run",
          "[simulation][threads]") {
  // Balls of 6 mm among those of 1.5 mm: the cell grid sizes its cells for the small ones and
  // searches the large ones on their own (cell_radius_bound.h), so their candidates come with
  // the cells of their centres and reach far along the store.
  const double large_radius_m = 6e-3;
  auto scene = [&](int threads) {
    return mill_like_scene(threads, Integrator::velocity_verlet, true, false,
                           SimulationSettings{}.prefetch_partners_min_particles, large_radius_m);
  };
  {
    auto sim = scene(1);
    CellGrid grid;
    std::vector<IndexPair> pairs;
    grid.find_pairs(sim->particles(), sim->settings().skin_m, pairs);
    REQUIRE(grid.held_radius_bound_m() == 1.5e-3);
  }
  auto one_sim = scene(1);
  const Outcome one = run_steps(*one_sim, 300, true);
  REQUIRE(one.totals.pair_contacts > 500);
  REQUIRE(one.rebuilds >= 3);
  // Each large ball lies in the bed, touching many small ones.
  std::size_t large_contacts = 0;
  const std::vector<double>& radius = one_sim->particles().radius_m;
  one_sim->for_each_contact([&](const ContactRef& c, const ContactKinematics&, const ContactResult&) {
    large_contacts += c.wall == ContactRef::no_wall && (radius[c.i] == large_radius_m || radius[c.j] == large_radius_m);
  });
  INFO("large contacts " << large_contacts);
  CHECK(large_contacts > 15);
  for (int threads : {2, 3}) {
    INFO(threads << " threads");
    auto sim = scene(threads);
    const Outcome more = run_steps(*sim, 300, true);
    REQUIRE(more.threads_used == threads);
    check_same_run(one, more);
  }
}

TEST_CASE("Threads: 3 and 4 threads (3 and 4 shares, on a team of 2) give bitwise the same run as 1",
          "[simulation][threads]") {
  // More shares cut the items elsewhere and add each particle's parts in another grouping; on
  // the grid (Simulation::force_sum_grid) every grouping gives the same sum.
  const Outcome one = run(1, Integrator::velocity_verlet, 300);
  REQUIRE(one.totals.pair_contacts > 500);
  for (int threads : {3, 4}) {
    INFO(threads << " threads");
    const Outcome more = run(threads, Integrator::velocity_verlet, 300);
    REQUIRE(more.threads_used == threads);
    check_same_run(one, more);
  }
}

TEST_CASE("Threads: split by measured speed, two threads give bitwise the same run as one", "[simulation][threads]") {
  // The split follows the threads' timing, so where it falls changes from step to step, and
  // with it which share adds which of a particle's contacts: on the grid, the same sums.
  const Outcome one = run(1, Integrator::velocity_verlet, 300),
                balanced = run(2, Integrator::velocity_verlet, 300, true, true);
  REQUIRE(balanced.threads_used == 2);
  check_same_run(one, balanced);
}

TEST_CASE("Threads: any contested fraction gives bitwise the same run as one thread", "[simulation][threads]") {
  // The pool either thread may take at the cut changes which share adds which item's loads:
  // none and the largest allowed (half of each share's items); the default's run is the first test's.
  const Outcome one = run(1, Integrator::velocity_verlet, 300);
  REQUIRE(one.totals.pair_contacts > 500);
  for (double fraction : {0.0, 0.5}) {
    INFO("contested fraction " << fraction);
    auto sim = mill_like_scene(2, Integrator::velocity_verlet);
    sim->set_contested_items_fraction(fraction);
    sim->set_contested_pool_by_time(false);  // that pool on every pass
    REQUIRE(sim->settings().contested_items_fraction == fraction);
    const Outcome two = run_steps(*sim, 300, true);
    REQUIRE(two.threads_used == 2);
    check_same_run(one, two);
  }
}

TEST_CASE("Threads: the pool is tried with and without on two threads, and the run is bitwise that of one", "[simulation][threads]") {
  // contested_pool_by_time (the default): trials of 100 passes with the pool and 100 without, then
  // 2,000 with the faster. Which one the trial picks depends on the machine, not the run.
  const int steps = 250;
  const Outcome one = run(1, Integrator::velocity_verlet, steps);
  auto chosen = mill_like_scene(2, Integrator::velocity_verlet);
  REQUIRE(chosen->settings().contested_pool_by_time);
  const Outcome two = run_steps(*chosen, steps, true);
  REQUIRE(two.threads_used == 2);
  check_same_run(one, two);
  const Simulation::ThreadWaits& w = chosen->thread_waits();
  CHECK(w.passes_with_pool + w.passes_without_pool == steps + 1);  // velocity Verlet's first pass at the start
  CHECK(w.passes_with_pool >= 100);
  CHECK(w.passes_without_pool >= 100);
  // Off: the pool on every pass.
  auto fixed = mill_like_scene(2, Integrator::velocity_verlet);
  fixed->set_contested_pool_by_time(false);
  for (int s = 0; s < 20; ++s) fixed->step();
  CHECK(fixed->thread_waits().passes_with_pool == 21);
  CHECK(fixed->thread_waits().passes_without_pool == 0);
  // One thread runs no parallel pass: none counted.
  auto single = mill_like_scene(1, Integrator::velocity_verlet);
  for (int s = 0; s < 5; ++s) single->step();
  CHECK(single->thread_waits().passes_with_pool + single->thread_waits().passes_without_pool == 0);
}

TEST_CASE("Threads: a contested fraction outside [0, 0.5] is refused, named with its value", "[simulation][threads]") {
  using Catch::Matchers::Contains;
  for (double fraction : {-0.01, 0.51, std::nan("")}) {
    INFO(fraction);
    SimulationSettings settings;
    settings.contested_items_fraction = fraction;
    CHECK_THROWS_WITH(Simulation(settings), Contains("must be in [0, 0.5]"));
    Simulation sim(SimulationSettings{});
    CHECK_THROWS_AS(sim.set_contested_items_fraction(fraction), InputError);
    CHECK(sim.settings().contested_items_fraction == SimulationSettings{}.contested_items_fraction);
  }
  Simulation sim(SimulationSettings{});
  CHECK_THROWS_WITH(sim.set_contested_items_fraction(0.75), Contains("contested_items_fraction = 0.750000: must be in [0, 0.5]"));
}

TEST_CASE("Threads: every particle's force and torque is the sum of its contacts' records", "[simulation][threads]") {
  // The force pass adds each contact into the buffer of its share, which covers only the particles
  // the share's items reach; the sum adds the buffers that cover a particle. Summed here instead in
  // one loop over the kept contact records, particle by particle: a contact lost or added twice by
  // a share's window, its region or the sum would show as a difference of a whole contact force.
  // 4 threads: four regions and three late zones between them, threads 1 and 2 in two zones each.
  for (const Split c : {Split{1, false}, Split{2, false}, Split{3, false}, Split{4, false}, Split{2, true}}) {
    INFO(c.threads << " threads" << (c.balance_by_time ? ", split by measured speed" : ""));
    auto sim = mill_like_scene(c.threads, Integrator::velocity_verlet, true, c.balance_by_time);
    for (int s = 0; s < 200; ++s) sim->step();  // past rebuilds and a spatial sort
    REQUIRE(sim->neighbours().rebuild_count() >= 3);
    CHECK(sim->threads_used() == c.threads);
    const ParticleStore& p = sim->particles();
    std::vector<Vec3> force(p.size(), Vec3::Zero()), torque(p.size(), Vec3::Zero());
    std::vector<int> contacts(p.size(), 0);
    double largest_load_N = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.motion[k] == Motion::integrated) force[k] = p.mass_kg[k] * Vec3(0, 0, -9.81);
    std::size_t walls = 0;
    sim->for_each_contact([&](const ContactRef& ref, const ContactKinematics& kin, const ContactResult& r) {
      const Vec3 f = r.normal_force_N * kin.normal + r.tangential_force_N;
      // The force acts at the contact point, lever_i along -n from i and lever_j along +n from j.
      const Vec3 t_i = (-ref.lever_i_m * kin.normal).cross(f) + r.extra_torque_on_i_N_m;
      largest_load_N = std::max(largest_load_N, f.cwiseAbs().maxCoeff());
      force[ref.i] += f;
      torque[ref.i] += t_i;
      ++contacts[ref.i];
      if (ref.wall != ContactRef::no_wall) {
        ++walls;
        return;
      }
      force[ref.j] -= f;
      torque[ref.j] += (ref.lever_j_m * kin.normal).cross(-f) - r.extra_torque_on_i_N_m;
      ++contacts[ref.j];
    });
    REQUIRE(walls > 50);
    REQUIRE(sim->contact_totals().pair_contacts > 500);
    // Each load went onto the pass's grid (Simulation::force_sum_grid), off by at most half a
    // unit per component; beyond that, the round-off of this loop's own sums of about ten terms.
    const double force_unit_N = sim->force_sum_grid().unit(), torque_unit_N_m = sim->torque_sum_grid().unit();
    double largest_N = 0.0, largest_N_m = 0.0, worst_N = 0.0, worst_N_m = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      largest_N = std::max(largest_N, force[k].cwiseAbs().maxCoeff());
      largest_N_m = std::max(largest_N_m, torque[k].cwiseAbs().maxCoeff());
    }
    for (std::size_t k = 0; k < p.size(); ++k) {
      // In units of what the grid and round-off allow: above 1, a load is lost or added twice.
      const double room_N = 0.5 * contacts[k] * force_unit_N + 1e-14 * largest_N;
      const double room_N_m = 0.5 * contacts[k] * torque_unit_N_m + 1e-14 * largest_N_m;
      worst_N = std::max(worst_N, (p.force_N[k] - force[k]).cwiseAbs().maxCoeff() / room_N);
      worst_N_m = std::max(worst_N_m, (p.torque_N_m[k] - torque[k]).cwiseAbs().maxCoeff() / room_N_m);
    }
    INFO("force: largest component " << largest_N << " N, grid unit " << force_unit_N
                                     << " N, worst difference / room " << worst_N << "; torque: largest "
                                     << largest_N_m << " N m, unit " << torque_unit_N_m << " N m, worst " << worst_N_m);
    REQUIRE(largest_N > 0.1);
    REQUIRE(largest_N_m > 0.0);
    // The grid's unit is a power of two of 2^-37 to 2^-36 of a bound on the largest load of the
    // pass before (|F_n| + |F_t|_1, up to 3.5 times the largest component; 2^16 of headroom),
    // whose loads differ little from this pass's.
    CHECK(std::ldexp(1.0, std::ilogb(force_unit_N)) == force_unit_N);
    CHECK(force_unit_N <= std::ldexp(largest_load_N, -33));
    CHECK(force_unit_N >= std::ldexp(largest_load_N, -38));
    CHECK(worst_N <= 1.0);
    CHECK(worst_N_m <= 1.0);
  }
}

TEST_CASE("Threads: a light scene runs on one thread, a heavier one on the two asked for", "[simulation][threads]") {
  // 200 balls apart from each other: the force sum and moves of a few hundred particles are less
  // work than a parallel region costs.
  ContactLawSpec law;
  SimulationSettings settings{1e-6, Integrator::velocity_verlet, {0, 0, -9.81}, 1e-4};
  settings.threads = 2;  // and the default min_work_per_thread
  auto sim = test::one_material(settings, law);
  const double density = sim->interactions().materials()[0].density_kg_per_m3;
  for (int k = 0; k < 200; ++k) sim->particles().add({-1, 0, 1e-3, density, Vec3(0.01 * k, 0, 0), Vec3::Zero(), Vec3::Zero()});
  sim->step();
  CHECK(sim->thread_count() == 2);
  CHECK(sim->threads_used() == 1);
  // 20,000 more balls, still apart: their sums and moves (about 100,000 units) pay for two.
  for (int k = 0; k < 20000; ++k)
    sim->particles().add({-1, 0, 1e-3, density, Vec3(0.01 * (k % 100), 0.01 * (k / 100 + 1), 0), Vec3::Zero(), Vec3::Zero()});
  sim->step();
  CHECK(sim->threads_used() == 2);
}

TEST_CASE("Threads: a scene between one and two threads' worth of work is timed both ways, bitwise the same",
          "[simulation][threads]") {
  // 2,000 balls resting on a floor, 0.3 mm apart in a square, sliding and spinning on it: each
  // holds two pair candidates, a wall candidate and a wall contact, about 48,000 units of
  // estimated work (2 + 5 + 12 + 5 a ball), which the default min_work_per_thread (30,000)
  // alone would put on one thread. With
  // light_threads_by_time (the default) the steps run in trials of 100 on two threads and 100 on
  // one, then 2,000 on the faster.
  auto floor_scene = [](int threads, bool by_time) {
    ContactLawSpec law;
    law.tangential = {TangentialModel::linear_ratio, 0.2};
    law.damping.rule = DampingRule::study;
    law.friction_coefficient = 0.3;
    SimulationSettings settings{2e-6, Integrator::velocity_verlet, {0, 0, -9.81}, 3e-4};
    settings.threads = threads;
    settings.light_threads_by_time = by_time;
    REQUIRE(settings.min_work_per_thread == 30000);
    auto sim = test::one_material(settings, law);
    test::add_floor(*sim);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double r = 1.5e-3, density = sim->interactions().materials()[0].density_kg_per_m3;
    for (int k = 0; k < 2000; ++k)
      sim->particles().add({-1, 0, r, density, Vec3(3.3e-3 * (k % 45), 3.3e-3 * (k / 45), r - 1e-6),
                            Vec3(u(rng), u(rng), 0.0) * 0.1, Vec3(u(rng), u(rng), u(rng)) * 50.0});
    return sim;
  };
  const int steps = 250;
  auto single = floor_scene(1, true);
  const Outcome one = run_steps(*single, steps, true);
  REQUIRE(one.totals.wall_contacts == 2000);
  REQUIRE(one.totals.pair_contacts == 0);
  CHECK(single->thread_waits().light_steps_on_one_thread + single->thread_waits().light_steps_on_several == 0);
  auto timed = floor_scene(2, true);
  const Outcome two = run_steps(*timed, steps, true);
  check_same_run(one, two);
  const Simulation::ThreadWaits& w = timed->thread_waits();
  CHECK(w.light_steps_on_several >= 100);
  CHECK(w.light_steps_on_one_thread >= 100);
  // Every step but the first, whose estimate knows no contacts yet (5 a ball: 10,000).
  CHECK(w.light_steps_on_several + w.light_steps_on_one_thread == steps - 1);
  // Off: one thread by the work alone, nothing timed.
  auto by_work = floor_scene(2, false);
  const Outcome two_by_work = run_steps(*by_work, 20, true);
  CHECK(two_by_work.threads_used == 1);
  CHECK(by_work->thread_waits().light_steps_on_one_thread + by_work->thread_waits().light_steps_on_several == 0);
}

TEST_CASE("Threads: a thread count below zero is refused", "[simulation][threads]") {
  SimulationSettings settings;
  settings.threads = -1;
  CHECK_THROWS_AS(Simulation(settings), InputError);
  Simulation sim(SimulationSettings{});
  CHECK_THROWS_AS(sim.set_thread_count(-2), InputError);
  sim.set_thread_count(2);
  CHECK(sim.thread_count() == 2);
}

TEST_CASE("Threads: without contact records the run is bitwise the same and keeps its totals", "[simulation][threads]") {
  for (Integrator integrator : {Integrator::velocity_verlet, Integrator::forward_euler}) {
    INFO(to_string(integrator));
    const Outcome kept = run(1, integrator, 300);
    for (int threads : {1, 2}) {
      INFO(threads << " threads without records");
      const Outcome bare = run(threads, integrator, 300, false);
      REQUIRE(kept.totals.pair_contacts > 500);
      REQUIRE(bare.threads_used == threads);
      CHECK(bare.rebuilds == kept.rebuilds);
      CHECK(bare.totals.pair_contacts == kept.totals.pair_contacts);
      CHECK(bare.totals.wall_contacts == kept.totals.wall_contacts);
      CHECK(bare.totals.elastic_energy_J == kept.totals.elastic_energy_J);
      CHECK(bare.totals.normal_damping_power_W == kept.totals.normal_damping_power_W);
      CHECK(bare.totals.tangential_damping_power_W == kept.totals.tangential_damping_power_W);
      CHECK(bare.totals.friction_power_W == kept.totals.friction_power_W);
      std::size_t differing = 0;
      for (std::size_t k = 0; k < kept.x.size(); ++k)
        differing += kept.x[k] != bare.x[k] || kept.v[k] != bare.v[k] || kept.w[k] != bare.w[k] || kept.f[k] != bare.f[k];
      CHECK(differing == 0);
    }
  }
}

TEST_CASE("Threads: the contact totals are the sums of the contact records", "[simulation][threads]") {
  // Tallied item by item in the force pass, so checked here against the records themselves.
  auto sim = mill_like_scene(2, Integrator::velocity_verlet);
  for (int s = 0; s < 200; ++s) sim->step();
  std::size_t pairs = 0, walls = 0;
  double elastic_J = 0.0, normal_W = 0.0, tangential_W = 0.0, friction_W = 0.0;
  sim->for_each_contact([&](const ContactRef& ref, const ContactKinematics&, const ContactResult& r) {
    ++(ref.wall == ContactRef::no_wall ? pairs : walls);
    elastic_J += r.elastic_energy_J;
    normal_W += r.normal_damping_power_W;
    tangential_W += r.tangential_damping_power_W;
    friction_W += r.friction_power_W;
  });
  const ContactTotals& t = sim->contact_totals();
  REQUIRE(pairs > 500);
  REQUIRE(walls > 50);
  REQUIRE(friction_W > 0.0);  // some contacts slide
  CHECK(t.pair_contacts == pairs);
  CHECK(t.wall_contacts == walls);
  // Sums of the same terms grouped by item: round-off only.
  CHECK(t.elastic_energy_J == Approx(elastic_J).epsilon(1e-12));
  CHECK(t.normal_damping_power_W == Approx(normal_W).epsilon(1e-12));
  CHECK(t.tangential_damping_power_W == Approx(tangential_W).epsilon(1e-12));
  CHECK(t.friction_power_W == Approx(friction_W).epsilon(1e-12));
}

TEST_CASE("Threads: for_each_contact after a step without records is refused, and works once they are back",
          "[simulation][threads]") {
  auto sim = mill_like_scene(1, Integrator::velocity_verlet, false);
  sim->step();
  REQUIRE(sim->contact_totals().pair_contacts > 500);
  try {
    sim->for_each_contact([](const ContactRef&, const ContactKinematics&, const ContactResult&) {});
    FAIL("for_each_contact ran without records");
  } catch (const SimulationError& e) {
    CHECK_THAT(e.what(), Catch::Contains("keep_contact_records = false"));
  }
  sim->set_keep_contact_records(true);
  sim->step();
  std::size_t seen = 0;
  sim->for_each_contact([&](const ContactRef&, const ContactKinematics&, const ContactResult&) { ++seen; });
  CHECK(seen == sim->contact_totals().pair_contacts + sim->contact_totals().wall_contacts);
}

TEST_CASE("Threads: the contact groups on the threads are each visited once, all of them", "[simulation][threads]") {
  // for_each_contact_group_on_threads hands each thread the groups of the items it evaluated,
  // the contested items at the cut included (whichever thread took them).
  for (bool by_time : {false, true}) {
    auto sim = mill_like_scene(2, Integrator::velocity_verlet, true, by_time);
    for (int s = 0; s < 30; ++s) sim->step();
    REQUIRE(sim->threads_used() == 2);
    const std::size_t groups = sim->contact_group_count();
    std::vector<std::atomic<int>> visits(groups);
    std::atomic<std::size_t> contacts{0};
    sim->for_each_contact_group_on_threads([&](std::size_t g) {
      ++visits[g];
      std::size_t n = 0;
      sim->for_each_contact_in_group(g, [&](const ContactRef&, const ContactKinematics&, const ContactResult&) { ++n; });
      contacts += n;
    });
    std::size_t once = 0;
    for (const auto& v : visits) once += v == 1;
    CHECK(once == groups);
    CHECK(contacts == sim->contact_totals().pair_contacts + sim->contact_totals().wall_contacts);
  }
}

TEST_CASE("Threads: the particle blocks on the threads are each visited once, all of them", "[simulation][threads]") {
  // for_each_particle_block_on_threads hands each thread the blocks whose first particle lies in
  // the regions it moved; blocks that straddle a region's boundary included.
  for (int threads : {1, 2, 3}) {
    auto sim = mill_like_scene(threads, Integrator::forward_euler);
    for (int s = 0; s < 30; ++s) sim->step();
    REQUIRE(sim->threads_used() == threads);
    const std::size_t n = sim->particles().size();
    for (std::size_t block : {std::size_t{64}, std::size_t{1000}, n}) {
      INFO(threads << " threads, blocks of " << block);
      const std::size_t blocks = (n + block - 1) / block;
      std::vector<std::atomic<int>> visits(blocks);
      sim->for_each_particle_block_on_threads(block, [&](std::size_t b) { ++visits[b]; });
      std::size_t once = 0;
      for (const auto& v : visits) once += v == 1;
      CHECK(once == blocks);
    }
  }
}

namespace {
/// An observer that finishes in the pass: what it saw there of each block and group, and when.
class FinishProbe final : public ContactPassObserver {
 public:
  void start_pass(const Simulation& sim, std::size_t groups) override {
    const std::size_t n = sim.particles().size(), block = Simulation::observer_block_particles;
    block_visits = std::vector<std::atomic<int>>((n + block - 1) / block);
    group_visits = std::vector<std::atomic<int>>(groups);
    group_contacts.assign(groups, 0);
    groups_before_last_block = 0;
    blocks_done = 0;
    velocity_m_per_s.assign(n, Vec3::Zero());
  }
  void observe_group(const Simulation&, const ObservedContactGroup& group) override {
    group_contacts[group.index] = group.size;
  }
  bool finishes_in_pass() const override { return true; }
  void finish_block(const Simulation& sim, std::size_t b) override {
    const ParticleStore& p = sim.particles();
    const std::size_t first = b * Simulation::observer_block_particles;
    for (std::size_t k = first; k < std::min(p.size(), first + Simulation::observer_block_particles); ++k)
      velocity_m_per_s[k] = p.velocity_m_per_s[k];
    ++block_visits[b];
    ++blocks_done;
  }
  void finish_group(const Simulation&, std::size_t group) override {
    ++group_visits[group];
    if (blocks_done != block_visits.size()) ++groups_before_last_block;
  }
  std::vector<std::atomic<int>> block_visits, group_visits;
  std::vector<std::size_t> group_contacts;
  std::atomic<std::size_t> blocks_done{0}, groups_before_last_block{0};
  std::vector<Vec3> velocity_m_per_s;  ///< every body's, as finish_block saw it
};

std::size_t visited_once(const std::vector<std::atomic<int>>& visits) {
  std::size_t once = 0;
  for (const auto& v : visits) once += v == 1;
  return once;
}
}  // namespace

TEST_CASE("Threads: an observer's finish in the pass sees every body moved, each block once, then each group once",
          "[simulation][threads]") {
  // Forward Euler moves the media in the pass and the blade after it: at the finish the media
  // are at t + dt and the blade balls still at t.
  for (int threads : {1, 2, 3}) {
    INFO(threads << " threads");
    auto sim = mill_like_scene(threads, Integrator::forward_euler, false);
    FinishProbe probe;
    sim->add_contact_observer(probe);
    sim->step();  // the first step starts the simulation, which sets the blade's velocities
    for (int s = 0; s < 30; ++s) {
      const ParticleStore& p = sim->particles();
      std::vector<Vec3> before(p.size());  // by stable id: the step may reorder the store
      for (std::size_t k = 0; k < p.size(); ++k) before[p.id[k]] = p.velocity_m_per_s[k];
      sim->step();
      std::size_t as_after = 0, integrated = 0, blade_as_before = 0;
      for (std::size_t k = 0; k < p.size(); ++k) {
        const bool media = p.motion[k] == Motion::integrated;
        integrated += media;
        as_after += media && probe.velocity_m_per_s[k] == p.velocity_m_per_s[k];
        const Vec3& v_before = before[p.id[k]];
        blade_as_before += !media && probe.velocity_m_per_s[k] == v_before && v_before != p.velocity_m_per_s[k];
      }
      CHECK(as_after == integrated);
      CHECK(blade_as_before == p.size() - integrated);
      CHECK(visited_once(probe.block_visits) == probe.block_visits.size());
      CHECK(visited_once(probe.group_visits) == probe.group_visits.size());
      CHECK(probe.groups_before_last_block == 0);
      std::size_t contacts = 0;
      for (std::size_t n : probe.group_contacts) contacts += n;
      CHECK(contacts == sim->contact_totals().pair_contacts + sim->contact_totals().wall_contacts);
    }
    CHECK(sim->threads_used() == threads);
  }
}

namespace {
/// A user's motion that moves one ball along x at 0.1 m/s and counts its calls. It has only
/// apply(), which moves all of its balls, so the simulation's threads must call it once per step
/// (PrescribedMotion::apply_in_range's default), not once per thread.
class CountingPush final : public PrescribedMotion {
 public:
  explicit CountingPush(ParticleId id) : id_(id) {}
  void apply(ParticleStore& p, double time_s) const override {
    ++calls;
    const std::uint32_t k = p.index_of(id_);
    p.position_m[k] = Vec3(0.1 * time_s, 0.0, 0.05);
    p.velocity_m_per_s[k] = Vec3(0.1, 0.0, 0.0);
  }
  mutable std::atomic<int> calls{0};

 private:
  ParticleId id_;
};
}  // namespace

TEST_CASE("Threads: prescribed motions move each ball once per step, part by part on the threads",
          "[simulation][threads]") {
  SECTION("a blade moved part by part is where it is moved as a whole, bitwise") {
    auto sim = mill_like_scene(1, Integrator::forward_euler);
    ParticleStore whole = sim->particles(), parts = sim->particles();
    std::vector<Vec3> before = parts.position_m;
    // The scene's blade balls, ids 0-8 (test::add_blade adds them first), turned by a body of
    // this test's on two copies of the store, not yet reordered (index = id).
    auto blade = std::make_unique<RotatingBody>("blade", whole, std::vector<ParticleId>{0, 1, 2, 3, 4, 5, 6, 7, 8},
                                                Vec3::Zero(), Vec3::UnitZ(), RotationSchedule{600.0, 0.0});
    const double t = 3.7e-3;
    blade->apply(whole, t);
    const std::uint32_t middle = parts.index_of(4);
    blade->apply_in_range(parts, t, 0, middle);
    CHECK(parts.position_m[parts.index_of(4)] == before[middle]);  // not yet moved: outside the range
    blade->apply_in_range(parts, t, middle, parts.size());
    CHECK(parts.position_m == whole.position_m);
    CHECK(parts.velocity_m_per_s == whole.velocity_m_per_s);
    CHECK(parts.angular_velocity_rad_per_s == whole.angular_velocity_rad_per_s);
    CHECK(whole.position_m[whole.index_of(4)] != before[middle]);  // the blade did turn
  }
  SECTION("a motion that moves its balls only as a whole is applied once per step on two threads") {
    auto sim = mill_like_scene(2, Integrator::forward_euler);
    const ParticleId pushed = sim->particles().id[sim->particles().add(
        {-1, 0, 1.5e-3, 3600.0, {0.0, 0.0, 0.05}, Vec3::Zero(), Vec3::Zero(), Motion::prescribed})];
    auto push = std::make_unique<CountingPush>(pushed);
    const CountingPush& counter = *push;
    sim->add_motion(std::move(push));
    for (int s = 0; s < 40; ++s) sim->step();
    REQUIRE(sim->threads_used() == 2);
    CHECK(counter.calls == 41);  // at the start (t = 0), then after each step's move
    const ParticleStore& p = sim->particles();
    CHECK(p.position_m[p.index_of(pushed)].x() == Approx(0.1 * sim->time_s()).epsilon(1e-12));
  }
  SECTION("a motion that throws on the threads throws from the step") {
    struct FailsLater final : PrescribedMotion {
      void apply(ParticleStore&, double time_s) const override {
        if (time_s > 1e-5) throw InputError("FailsLater: no pose after 10 us");
      }
    };
    auto sim = mill_like_scene(2, Integrator::forward_euler);
    sim->add_motion(std::make_unique<FailsLater>());
    for (int s = 0; s < 4; ++s) sim->step();  // 8 us
    REQUIRE(sim->threads_used() == 2);
    CHECK_THROWS_WITH([&] { for (int s = 0; s < 4; ++s) sim->step(); }(), "FailsLater: no pose after 10 us");
  }
}

TEST_CASE("Threads: records kept every third step are those of a run that keeps them at every step",
          "[simulation][threads]") {
  // A pass without records leaves the last records' memory in place for the next pass that
  // keeps them (as the driver does between its statistics samples): what that pass records must
  // not depend on it.
  struct Record {
    ContactRef ref;
    double overlap_m, normal_force_N;
    Vec3 tangential_force_N;
    bool operator==(const Record& o) const {
      return ref.i == o.ref.i && ref.j == o.ref.j && ref.wall == o.ref.wall && ref.lever_i_m == o.ref.lever_i_m &&
             overlap_m == o.overlap_m && normal_force_N == o.normal_force_N && tangential_force_N == o.tangential_force_N;
    }
  };
  auto records = [](const Simulation& sim) {
    std::vector<Record> out;
    sim.for_each_contact([&](const ContactRef& ref, const ContactKinematics& k, const ContactResult& r) {
      out.push_back({ref, k.overlap_m, r.normal_force_N, r.tangential_force_N});
    });
    return out;
  };
  auto every = mill_like_scene(2, Integrator::velocity_verlet);
  auto some = mill_like_scene(2, Integrator::velocity_verlet);
  std::size_t compared = 0;
  for (int s = 1; s <= 90; ++s) {
    some->set_keep_contact_records(s % 3 == 0);
    every->step();
    some->step();
    if (s % 3 != 0) continue;
    const std::vector<Record> a = records(*every), b = records(*some);
    REQUIRE(a.size() > 500);
    CHECK(a == b);
    compared += a.size();
  }
  CHECK(every->neighbours().rebuild_count() > 1);  // the items changed under the kept records
  CHECK(compared > 15000);
}

TEST_CASE("Threads: the waits at the force pass's barrier are accounted per thread", "[simulation][threads]") {
  // Per pass, each thread waits for the slowest one: its wait is the slowest thread's items and
  // early sums less its own, so the waits are never negative, and together never longer than
  // the pass (the slowest thread waits for nobody).
  auto two = mill_like_scene(2, Integrator::velocity_verlet);
  for (int s = 0; s < 50; ++s) two->step();
  REQUIRE(two->threads_used() == 2);
  const Simulation::ThreadWaits& w = two->thread_waits();
  REQUIRE(w.barrier_wait_s.size() == 2);
  CHECK(w.force_pass_s > 0.0);
  CHECK(w.barrier_wait_s[0] >= 0.0);
  CHECK(w.barrier_wait_s[1] >= 0.0);
  CHECK(w.barrier_wait_s[0] + w.barrier_wait_s[1] <= w.force_pass_s);
  // One thread runs no parallel region: nothing to wait for, nothing accounted.
  auto one = mill_like_scene(1, Integrator::velocity_verlet);
  for (int s = 0; s < 5; ++s) one->step();
  CHECK(one->thread_waits().force_pass_s == 0.0);
  CHECK(one->thread_waits().barrier_wait_s.empty());
}

TEST_CASE("Threads: the energy ledger and the time-step error estimate are the same on 1, 2 and 3 threads, bitwise",
          "[simulation][threads][energy]") {
  // Their sums and searches run on the step's threads, in blocks of particles and groups of
  // contacts fixed by the store and the work items, then in order: no tolerance is needed, with
  // the split by estimate or by measured speed, on any number of threads.
  // The kinetic energy the ledger books is checked against the simulation's own sum in one loop
  // (another order).
  struct Observed {
    EnergyBalance balance;
    FastestImpact fastest;
  };
  auto observe = [](int threads, bool balance_by_time) {
    auto sim = mill_like_scene(threads, Integrator::velocity_verlet, true, balance_by_time);
    EnergyLedger ledger;
    sim->add_contact_observer(ledger);
    TimestepErrorEstimate timestep_error;
    sim->add_contact_observer(timestep_error);
    double first_J = 0.0;
    for (int s = 0; s < 150; ++s) {
      sim->step();
      ledger.observe(*sim);
      timestep_error.observe(*sim);
      if (s == 0) first_J = sim->kinetic_energy_J();  // Verlet's first sample: after the first step
    }
    REQUIRE(sim->threads_used() == threads);
    const EnergyBalance b = ledger.total();
    const double change_J = sim->kinetic_energy_J() - first_J;
    CHECK(std::abs(b.translational_kinetic_change_J + b.rotational_kinetic_change_J - change_J) <=
          1e-12 * sim->kinetic_energy_J());
    const std::optional<FastestImpact> fastest = timestep_error.fastest(*sim);
    REQUIRE(fastest);
    return Observed{b, *fastest};
  };
  const Observed one_run = observe(1, false);
  const EnergyBalance& one = one_run.balance;
  const FastestImpact& f1 = one_run.fastest;
  REQUIRE(one.stirrer_work_J != 0.0);
  REQUIRE(one.normal_damping_J > 0.0);
  REQUIRE(one.friction_J > 0.0);
  CHECK(f1.approach_speed_m_per_s > 0.0);
  for (const Split c : {Split{2, false}, Split{2, true}, Split{3, false}}) {
    INFO(c.threads << " threads" << (c.balance_by_time ? ", split by measured speed" : ""));
    const Observed other = observe(c.threads, c.balance_by_time);
    const FastestImpact& f2 = other.fastest;
    CHECK(f2.interaction == f1.interaction);
    CHECK(f2.kind == f1.kind);
    using F = FastestImpact;
    for (double F::*field : {&F::time_s, &F::approach_speed_m_per_s, &F::effective_mass_kg, &F::effective_radius_m,
                             &F::contact_time_s})
      CHECK(f2.*field == f1.*field);
    const EnergyBalance& two = other.balance;
    using B = EnergyBalance;
    for (double B::*field : {&B::stirrer_work_J, &B::gravity_work_J, &B::contact_work_J,
                             &B::translational_kinetic_change_J, &B::rotational_kinetic_change_J, &B::elastic_change_J,
                             &B::normal_damping_J, &B::tangential_damping_J, &B::friction_J})
      CHECK(two.*field == one.*field);
  }
}

TEST_CASE("Threads: the contact statistics and the layer velocities are the same on 1, 2 and 3 threads, bitwise",
          "[simulation][threads][statistics]") {
  // Their samples run on the step's threads: the statistics' sums by contact group and their
  // histograms' counts by thread, the layer velocities' sums by block of particles, then in order.
  struct Observed {
    ContactCounts counts;
    std::vector<double> means;
    std::vector<std::vector<std::uint64_t>> histogram_counts;
    std::vector<double> blade_sums;
    std::vector<LayerVelocity> layers;
  };
  auto observe = [](int threads, bool balance_by_time) {
    auto sim = mill_like_scene(threads, Integrator::forward_euler, false, balance_by_time);
    ContactStatisticsSettings stats_settings;
    stats_settings.schedule = {3, 0.0, 1.0};
    stats_settings.blade_radius_edges_m = linear_edges(2.5e-3, 29.5e-3, 9);
    ContactStatistics statistics(stats_settings);
    sim->add_contact_observer(statistics);
    LayerVelocityProfile layers({stats_settings.schedule, StirrerAxis{}, {0.0, 0.006, 0.012, 0.03}});
    for (int s = 0; s < 90; ++s) {
      sim->step();
      statistics.observe(*sim);
      layers.observe(*sim);
    }
    REQUIRE(sim->threads_used() == threads);
    REQUIRE(statistics.samples() == 30);
    Observed o;
    o.counts = statistics.counts();
    o.means = {statistics.mean_contacts_per_ball(), statistics.mean_normal_force_N(),
               statistics.mean_tangential_force_N(), statistics.mean_force_ratio(),
               statistics.mean_normal_force_N(ContactKind::ball_blade),
               statistics.mean_tangential_force_N(ContactKind::ball_wall)};
    for (const Histogram* h : {&statistics.normal_force(), &statistics.tangential_force(), &statistics.force_ratio()}) {
      o.histogram_counts.push_back(h->counts());
      o.histogram_counts.push_back({h->underflow(), h->overflow()});
    }
    REQUIRE(statistics.blade_normal_force());
    o.blade_sums = statistics.blade_normal_force()->sums();
    for (std::size_t l = 0; l < layers.layers(); ++l) o.layers.push_back(layers.layer(l));
    return o;
  };
  const Observed one = observe(1, false);
  REQUIRE(one.counts.ball_ball > 1000);
  REQUIRE(one.counts.ball_blade > 0);
  REQUIRE(one.counts.ball_wall > 100);
  REQUIRE(one.layers[0].ball_samples > 1000);
  for (const Split c : {Split{2, false}, Split{2, true}, Split{3, false}}) {
    INFO(c.threads << " threads" << (c.balance_by_time ? ", split by measured speed" : ""));
    const Observed other = observe(c.threads, c.balance_by_time);
    CHECK(other.counts.ball_ball == one.counts.ball_ball);
    CHECK(other.counts.ball_blade == one.counts.ball_blade);
    CHECK(other.counts.ball_wall == one.counts.ball_wall);
    CHECK(other.means == one.means);
    CHECK(other.histogram_counts == one.histogram_counts);
    CHECK(other.blade_sums == one.blade_sums);
    for (std::size_t l = 0; l < one.layers.size(); ++l) {
      INFO("layer " << l);
      CHECK(other.layers[l].ball_samples == one.layers[l].ball_samples);
      for (auto field : {&LayerVelocity::mean_m_per_s, &LayerVelocity::rms_m_per_s})
        for (auto component : {&CylindricalComponents::radial, &CylindricalComponents::circumferential,
                               &CylindricalComponents::axial})
          CHECK((other.layers[l].*field).*component == (one.layers[l].*field).*component);
    }
  }
}
