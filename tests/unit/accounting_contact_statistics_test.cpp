// Contact statistics and layer velocities on hand-built configurations whose values are known:
// linear springs at set overlaps, one forward Euler step so the forces are those of the
// configuration as built.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <random>
#include <utility>

#include "dem/accounting/contact_statistics.h"
#include "dem/accounting/layer_velocity_profile.h"
#include "dem/core/error.h"
#include "dem/particles/lattice_fill.h"
#include "support/accounting_scenes.h"
#include "support/scenes.h"

using namespace dem;

namespace {
constexpr double r = 1.5e-3, d = 2 * r, dt = 1e-6;
constexpr double k_n = 1e4, k_t = 5e3;  // N/m

// Linear springs, k_t = k_n / 2, no damping, mu = 1 (never reached here).
std::unique_ptr<Simulation> linear_scene() {
  ContactLawSpec law;
  law.normal = {NormalModel::linear, k_n};
  law.tangential = {TangentialModel::linear_ratio, k_t / k_n};
  law.friction_coefficient = 1.0;
  return test::one_material({dt, Integrator::forward_euler, Vec3::Zero(), 0.0}, law);
}

// Three blade balls on the x axis at 3, 6, 9 mm from the z axis; media ball A on the 3 mm one
// (overlap 10 um, sliding along x at 0.1 m/s), B on the 9 mm one (20 um, at rest); C and D
// touching each other (30 um, 0.2 m/s relative slip) far above; E on a floor (40 um).
// Forces F_n = k_n delta: A 0.1 N, B 0.2 N, CD 0.3 N, E 0.4 N; |F_t| = k_t |v_t| dt: A 5e-4 N,
// CD 1e-3 N, B and E 0.
std::unique_ptr<Simulation> hand_built() {
  auto sim = linear_scene();
  ParticleStore& p = sim->particles();
  const double rho = 3600.0;
  for (double x : {3e-3, 6e-3, 9e-3}) p.add({-1, 0, r, rho, {x, 0, 0}, Vec3::Zero(), Vec3::Zero(), Motion::prescribed});
  p.add({-1, 0, r, rho, {3e-3, 0, d - 10e-6}, {0.1, 0, 0}});    // A
  p.add({-1, 0, r, rho, {9e-3, 0, d - 20e-6}});                 // B
  p.add({-1, 0, r, rho, {0, 0, 20e-3}, {0, 0.1, 0}});           // C
  p.add({-1, 0, r, rho, {d - 30e-6, 0, 20e-3}, {0, -0.1, 0}});  // D
  p.add({-1, 0, r, rho, {20e-3, 20e-3, -10e-3 + r - 40e-6}});   // E
  sim->add_wall(std::make_unique<PlaneWall>("floor", 0, Vec3(0, 0, -10e-3), Vec3::UnitZ()));
  return sim;
}

ContactStatisticsSettings exact_bins() {
  ContactStatisticsSettings s;
  s.normal_force_edges_N = linear_edges(0.05, 0.45, 4);  // one force in the middle of each bin
  s.tangential_force_edges_N = {0.0, 2.5e-4, 7.5e-4, 1.25e-3};
  s.force_ratio_edges = linear_edges(0.0, 8e-3, 4);
  s.blade_radius_edges_m = {1.5e-3, 4.5e-3, 7.5e-3, 10.5e-3};
  return s;
}
}  // namespace

TEST_CASE("Contact statistics: counts, means and distributions of a hand-built configuration",
          "[accounting][statistics]") {
  auto sim = hand_built();
  ContactStatistics stats(exact_bins());
  sim->add_contact_observer(stats);
  sim->step();
  const ContactCounts now = count_contacts(*sim);
  CHECK(now.ball_ball == 1);
  CHECK(now.ball_blade == 2);
  CHECK(now.ball_wall == 1);
  // (2 x 1 ball-ball + 2 ball-blade + 1 ball-wall) / 5 media balls.
  CHECK(now.per_ball(sim->particles().integrated_count()) == Approx(1.0));

  stats.observe(*sim);
  REQUIRE(stats.samples() == 1);
  CHECK(stats.mean_contacts_per_ball() == Approx(1.0));
  CHECK(stats.mean_normal_force_N() == Approx(0.25).epsilon(1e-9));
  CHECK(stats.mean_tangential_force_N() == Approx(3.75e-4).epsilon(1e-9));
  CHECK(stats.mean_normal_force_N(ContactKind::ball_blade) == Approx(0.15).epsilon(1e-9));
  CHECK(stats.mean_tangential_force_N(ContactKind::ball_blade) == Approx(2.5e-4).epsilon(1e-9));
  CHECK(stats.mean_normal_force_N(ContactKind::ball_ball) == Approx(0.3).epsilon(1e-9));
  CHECK(stats.mean_tangential_force_N(ContactKind::ball_ball) == Approx(1e-3).epsilon(1e-9));
  CHECK(stats.mean_normal_force_N(ContactKind::ball_wall) == Approx(0.4).epsilon(1e-9));
  CHECK(stats.mean_tangential_force_N(ContactKind::ball_wall) == 0.0);
  // |F_t| / F_n: 5e-3 (A), 0 (B), 1e-3 / 0.3 (CD), 0 (E).
  CHECK(stats.mean_force_ratio() == Approx((5e-3 + 1e-3 / 0.3) / 4).epsilon(1e-9));

  CHECK(stats.normal_force().counts() == std::vector<std::uint64_t>{1, 1, 1, 1});
  CHECK(stats.tangential_force().counts() == std::vector<std::uint64_t>{2, 1, 1});
  CHECK(stats.force_ratio().counts() == std::vector<std::uint64_t>{2, 1, 1, 0});
  CHECK(stats.normal_force().underflow() + stats.normal_force().overflow() == 0);

  REQUIRE(stats.blade_normal_force());
  const Histogram& blade = *stats.blade_normal_force();
  CHECK(blade.counts() == std::vector<std::uint64_t>{1, 0, 1});
  CHECK(blade.mean(0) == Approx(0.1).epsilon(1e-9));
  CHECK(blade.mean(2) == Approx(0.2).epsilon(1e-9));
  CHECK(blade.mean(1) == 0.0);
}

TEST_CASE("Contact statistics: samples every k-th step inside the window", "[accounting][statistics]") {
  auto sim = hand_built();
  ContactStatisticsSettings settings = exact_bins();
  settings.schedule = {3, 0.0, 1.0};
  ContactStatistics every_third(settings);
  settings.schedule = {3, 5e-6, 1.0};
  ContactStatistics late(settings);
  sim->add_contact_observer(every_third);
  sim->add_contact_observer(late);
  for (int k = 0; k < 10; ++k) {
    sim->step();
    every_third.observe(*sim);
    late.observe(*sim);
  }
  CHECK(every_third.samples() == 3);  // steps 3, 6, 9
  CHECK(late.samples() == 2);         // steps 6, 9
  CHECK(every_third.counts().ball_blade == 6);
  CHECK(every_third.counts().ball_ball == 3);
  CHECK(every_third.mean_contacts_per_ball() == Approx(1.0));
  CHECK(every_third.normal_force().total() == 12);
  every_third.clear();
  CHECK(every_third.samples() == 0);
  CHECK(every_third.normal_force().total() == 0);
  CHECK(every_third.mean_normal_force_N() == 0.0);
}

TEST_CASE("Contact statistics: a group with blade contacts at one sample and none at the next adds them once",
          "[accounting][statistics]") {
  // The force pass calls no observer for a group without contacts, so the blade profile must not
  // keep a group's blade contacts from one kept pass to the next (it did: the reference mill's
  // profile counted 146.90 blade contacts per sample against the 146.45 counted by kind).
  auto sim = hand_built();
  ContactStatistics stats(exact_bins());
  sim->add_contact_observer(stats);
  sim->step();
  stats.observe(*sim);
  REQUIRE(stats.counts().ball_blade == 2);
  // A, B, C and D lifted or pushed 1 mm clear: the pair item's one group is then empty (E's
  // contact with the floor is a wall item's).
  ParticleStore& p = sim->particles();
  for (std::size_t k : {3u, 4u}) p.position_m[k].z() += 1e-3;
  p.position_m[6].x() += 1e-3;
  sim->step();
  stats.observe(*sim);
  REQUIRE(stats.samples() == 2);
  CHECK(count_contacts(*sim).ball_blade == 0);
  CHECK(stats.counts().ball_blade == 2);
  CHECK(stats.counts().ball_ball == 1);
  REQUIRE(stats.blade_normal_force());
  CHECK(stats.blade_normal_force()->counts() == std::vector<std::uint64_t>{1, 0, 1});
  CHECK(stats.blade_normal_force()->mean(0) == Approx(0.1).epsilon(1e-9));
}

TEST_CASE("Contact statistics: tensile contacts land in the underflow and out of the ratio",
          "[accounting][statistics]") {
  // A dashpot pulling two separating balls: F_n = k delta - c v < 0.
  ContactLawSpec law;
  law.normal = {NormalModel::linear, k_n};
  law.damping.rule = DampingRule::coefficients;
  law.damping.normal_coefficient_N_s_per_m = 10.0;
  auto sim = test::one_material({dt, Integrator::forward_euler, Vec3::Zero(), 0.0}, law);
  sim->particles().add({-1, 0, r, 3600.0, {0, 0, 0}, {-0.5, 0, 0}});
  sim->particles().add({-1, 0, r, 3600.0, {d - 1e-6, 0, 0}, {0.5, 0, 0}});  // F_n = 0.01 - 10 N
  ContactStatistics stats(exact_bins());
  sim->add_contact_observer(stats);
  sim->step();
  stats.sample(*sim);
  CHECK(stats.mean_normal_force_N() == Approx(k_n * 1e-6 - 10.0).epsilon(1e-9));
  CHECK(stats.normal_force().underflow() == 1);
  CHECK(stats.force_ratio().total() == 0);
  CHECK(stats.mean_force_ratio() == 0.0);
}

TEST_CASE("Layer velocity: radial, circumferential and axial components per layer", "[accounting][statistics]") {
  auto sim = linear_scene();
  ParticleStore& p = sim->particles();
  const double rho = 3600.0, s = std::sqrt(0.5);
  // Layer 1 (4 to 8 mm): (v_r, v_theta, v_z) = (1, 2, 3), (1, 2, 3) and (3, -1, 0).
  p.add({-1, 0, r, rho, {10e-3, 0, 5e-3}, {1, 2, 3}});
  p.add({-1, 0, r, rho, {0, 10e-3, 6e-3}, {-2, 1, 3}});
  p.add({-1, 0, r, rho, {-7e-3, -7e-3, 5.5e-3}, {-3 * s - s, -3 * s + s, 0}});
  // Layer 2 (8 to 12 mm): one ball moving down.
  p.add({-1, 0, r, rho, {5e-3, 0, 10e-3}, {0, 0, -1}});
  // Left out: above the layers, on the axis, a blade ball.
  p.add({-1, 0, r, rho, {5e-3, 0, 20e-3}, {9, 9, 9}});
  p.add({-1, 0, r, rho, {0, 0, 7e-3}, {9, 9, 9}});
  p.add({-1, 0, r, rho, {-20e-3, 0, 5e-3}, {9, 9, 9}, Vec3::Zero(), Motion::prescribed});

  LayerVelocitySettings settings;
  settings.layer_edges_m = {0.0, 4e-3, 8e-3, 12e-3};
  LayerVelocityProfile profile(settings);
  profile.observe(*sim);  // before any step: positions and velocities exactly as built
  REQUIRE(profile.samples() == 1);
  REQUIRE(profile.layers() == 3);
  CHECK(profile.layer(0).ball_samples == 0);
  const LayerVelocity one = profile.layer(1);
  CHECK(one.ball_samples == 3);
  CHECK(one.mean_m_per_s.radial == Approx(5.0 / 3).epsilon(1e-12));
  CHECK(one.mean_m_per_s.circumferential == Approx(1.0).epsilon(1e-12));
  CHECK(one.mean_m_per_s.axial == Approx(2.0).epsilon(1e-12));
  CHECK(one.rms_m_per_s.radial == Approx(std::sqrt(11.0 / 3)).epsilon(1e-12));
  CHECK(one.rms_m_per_s.circumferential == Approx(std::sqrt(3.0)).epsilon(1e-12));
  CHECK(one.rms_m_per_s.axial == Approx(std::sqrt(6.0)).epsilon(1e-12));
  const LayerVelocity two = profile.layer(2);
  CHECK(two.ball_samples == 1);
  CHECK(two.mean_m_per_s.axial == Approx(-1.0));
  CHECK(two.mean_m_per_s.radial == Approx(0.0).margin(1e-15));
}

TEST_CASE("Layer velocity: a ball turning with a blade about a shifted, tilted axis is purely circumferential",
          "[accounting][statistics]") {
  // Blade axis along (0, 1, 1) through (1, 2, 3) mm; the blade ball's velocity omega x r is
  // circumferential by construction, so a media ball given that velocity has v_r = v_z = 0.
  auto sim = linear_scene();
  ParticleStore& p = sim->particles();
  const Vec3 point(1e-3, 2e-3, 3e-3), axis = Vec3(0, 1, 1).normalized();
  p.add({-1, 0, r, 3600.0, point + Vec3(10e-3, 0, 0), Vec3::Zero(), Vec3::Zero(), Motion::prescribed});
  const RotatingBody body("blade", p, {0}, point, Vec3(0, 1, 1), {60.0, 0.0});
  body.apply(p, 0.0);
  const Vec3 x = point + Vec3(-6e-3, 4e-3, -4e-3), omega = 2 * M_PI * axis;
  p.add({-1, 0, r, 3600.0, x, omega.cross(x - point)});
  LayerVelocitySettings settings;
  settings.axis = StirrerAxis::of(body);
  settings.layer_edges_m = {-10e-3, 10e-3};
  LayerVelocityProfile profile(settings);
  profile.sample(*sim);
  const LayerVelocity layer = profile.layer(0);
  REQUIRE(layer.ball_samples == 1);
  const double radius_from_axis = settings.axis.radial_distance_m(x);
  CHECK(radius_from_axis == Approx(std::sqrt(36e-6 + 32e-6)).epsilon(1e-12));
  CHECK(layer.mean_m_per_s.circumferential == Approx(2 * M_PI * radius_from_axis).epsilon(1e-12));
  CHECK(layer.mean_m_per_s.radial == Approx(0.0).margin(1e-15));
  CHECK(layer.mean_m_per_s.axial == Approx(0.0).margin(1e-15));
}

TEST_CASE("Histogram: every value lands in the bin of the binary search, on even and uneven edges",
          "[accounting][statistics]") {
  // The histogram guesses the bin from the spacing of its edges (for log spacing from a rough
  // log2 of the value's bits); the reference is bin_index's binary search. Values at the edges,
  // one ulp either side, and spread over the range: the contact statistics' edges, 100 bins a
  // decade over 16 decades, and edges that start among the subnormal numbers (where the rough
  // log2 is wrong and only the correction finds the bin).
  const std::vector<std::vector<double>> edge_sets{log_edges(1e-5, 1e2, 70),       linear_edges(0.0, 1.0, 50),
                                                   linear_edges(-3.0, 7.0, 1),     {0.0, 0.1, 0.5, 0.51, 3.0, 10.0},
                                                   log_edges(1e-8, 1e8, 1600),     log_edges(4e-320, 1e-300, 12)};
  std::mt19937 rng(3);
  for (const std::vector<double>& edges : edge_sets) {
    std::vector<double> xs{edges.front() - 1.0, edges.back() + 1.0, std::nan("")};
    for (double e : edges)
      for (double x : {e, std::nextafter(e, -INFINITY), std::nextafter(e, INFINITY)}) xs.push_back(x);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const bool logarithmic = edges.front() > 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double t = u(rng);
      xs.push_back(logarithmic ? edges.front() * std::pow(edges.back() / edges.front(), t)
                               : edges.front() + t * (edges.back() - edges.front()));
    }
    Histogram h("test", edges);
    std::vector<std::uint64_t> expected(edges.size() - 1, 0);
    std::uint64_t outside = 0;
    for (double x : xs) {
      h.add(x);
      if (const auto b = bin_index(edges, x)) ++expected[*b];
      else ++outside;
    }
    CHECK(h.counts() == expected);
    CHECK(h.underflow() + h.overflow() == outside);
  }
}

TEST_CASE("Histogram: tallies counted apart and added give the counts of adding every value",
          "[accounting][statistics]") {
  // Three tallies take every third value, out-of-range ones included; added to a histogram in
  // reverse order, they give the counts of one that added every value itself, and leave its sums.
  const std::vector<double> edges = log_edges(1e-3, 1e1, 12);
  Histogram direct("direct", edges), tallied("tallied", edges);
  tallied.add(0.5, 7.0);  // a sum of its own, which the tallies must leave alone
  direct.add(0.5);
  std::vector<HistogramTally> tallies(3, tallied.empty_tally());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> exponent(-4.0, 2.0);
  for (int k = 0; k < 3000; ++k) {
    const double x = k % 97 == 0 ? std::nan("") : std::pow(10.0, exponent(rng));
    direct.add(x);
    const std::size_t bin = tallied.count(x, tallies[k % 3]);
    CHECK(bin == (bin_index(edges, x) ? *bin_index(edges, x) : tallied.bins()));
  }
  for (int t = 2; t >= 0; --t) tallied.add(tallies[t]);
  CHECK(tallied.counts() == direct.counts());
  CHECK(tallied.underflow() == direct.underflow());
  CHECK(tallied.overflow() == direct.overflow());
  REQUIRE(direct.underflow() > 100);
  REQUIRE(direct.overflow() > 100);
  CHECK(tallied.sums()[bin_index(edges, 0.5).value()] == 7.0);
  tallies[0].clear();
  CHECK(tallies[0].counts == std::vector<std::uint64_t>(12, 0));
  CHECK(tallies[0].underflow + tallies[0].overflow == 0);
  CHECK_THROWS_WITH(tallied.add(Histogram("other", {0.0, 1.0}).empty_tally()),
                    Catch::Contains("tallied: a tally of 1 bins added to 12"));
}

TEST_CASE("Histogram: bins, edges and bad input", "[accounting][statistics]") {
  Histogram h("test", {0.0, 1.0, 2.0});
  for (double x : {-0.5, 0.0, 0.5, 1.0, 2.0, 2.5, std::nan("")}) h.add(x, 2 * x);
  CHECK(h.counts() == std::vector<std::uint64_t>{2, 2});  // 0, 0.5 | 1, 2 (last edge closed)
  CHECK(h.sums()[1] == Approx(6.0));
  CHECK(h.mean(0) == Approx(0.5));
  CHECK(h.underflow() == 2);  // -0.5 and NaN
  CHECK(h.overflow() == 1);
  const std::vector<double> log = log_edges(1e-3, 1e1, 4);
  REQUIRE(log.size() == 5);
  CHECK(log[1] == Approx(1e-2));
  CHECK(log[3] == Approx(1.0));
  CHECK_THROWS_AS(Histogram("bad", {1.0, 1.0}), InputError);
  CHECK_THROWS_WITH(Histogram("contact_statistics.normal_force", {0.0}),
                    Catch::Contains("contact_statistics.normal_force.edges"));
  CHECK_THROWS_AS(log_edges(0.0, 1.0, 3), InputError);
  CHECK_THROWS_AS(linear_edges(0.0, 1.0, 0), InputError);
  ContactStatisticsSettings settings;
  settings.schedule.every_steps = 0;
  CHECK_THROWS_WITH(ContactStatistics(settings), Catch::Contains("every_steps"));
  CHECK_THROWS_AS(StirrerAxis(Vec3::Zero(), Vec3::Zero()), InputError);
  CHECK_THROWS_WITH(LayerVelocityProfile(LayerVelocitySettings{}), Catch::Contains("layer_velocity.layers"));
}

TEST_CASE("Contact statistics: the force pass's samples are those of the records, contact by contact, on two threads",
          "[accounting][statistics]") {
  // A lattice of balls, slightly overlapping, settling in a pot around a turning blade: ball-ball,
  // ball-blade and ball-wall contacts in many groups, on two threads. The reference adds each
  // sampled step's records group by group (Simulation::for_each_contact_in_group), then the
  // groups' sums in group order, as the statistics do.
  SimulationSettings settings{1e-6, Integrator::forward_euler, {0, 0, -9.81}, 0.0};
  settings.threads = 2;
  settings.min_work_per_thread = 0;
  ContactLawSpec law;
  law.normal.incremental = true;
  law.tangential = {TangentialModel::linear_ratio, 0.2};
  law.damping.rule = DampingRule::study;
  law.friction_coefficient = 0.2;
  auto sim = test::one_material(settings, law);
  test::add_pot(*sim, 22e-3, 30e-3);
  const double pitch = d - 2e-6, z0 = r - 1e-6;  // the blade on lattice sites: its neighbours touch it
  test::add_blade(*sim, {2 * pitch, 3 * pitch, 4 * pitch, 5 * pitch}, z0, r, {300.0, 0.0});
  LatticeFill fill;
  fill.pitch_m = pitch;
  fill.origin_m = {0, 0, z0};
  fill.region.radius_m = 22e-3 - r + 1e-6;
  fill.region.z_max_m = 27e-3;
  fill.obstacle_clearance_m = pitch;
  fill.count = 1200;  // more than a wall item's block of 1,024 (Simulation::plan_work)
  std::vector<Vec3> blade;
  for (std::size_t k = 0; k < sim->particles().size(); ++k) blade.push_back(sim->particles().position_m[k]);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> speed(-0.05, 0.05);
  for (const Vec3& x : fill_lattice(fill, blade))
    sim->particles().add({-1, 0, r, 3600.0, x, {speed(random), speed(random), speed(random)}});

  ContactStatisticsSettings stats_settings = exact_bins();
  stats_settings.normal_force_edges_N = log_edges(1e-5, 1e2, 70);
  stats_settings.tangential_force_edges_N = log_edges(1e-7, 1e1, 70);
  stats_settings.force_ratio_edges = linear_edges(0.0, 0.25, 50);
  stats_settings.blade_radius_edges_m = linear_edges(3e-3, 18e-3, 5);
  stats_settings.schedule = {4, 10e-6, 1.0};
  ContactStatistics in_pass(stats_settings);
  sim->add_contact_observer(in_pass);

  std::uint64_t samples = 0;
  ContactCounts counts;
  double normal_by_kind[3] = {}, tangential_by_kind[3] = {}, ratio_sum = 0.0;
  std::uint64_t ratios = 0;
  Histogram normal("n", stats_settings.normal_force_edges_N), tangential("t", stats_settings.tangential_force_edges_N),
      ratio("r", stats_settings.force_ratio_edges), blade_force("b", stats_settings.blade_radius_edges_m);
  for (int s = 0; s < 60; ++s) {
    sim->step();
    in_pass.observe(*sim);
    if (!stats_settings.schedule.due(*sim)) continue;
    ++samples;
    const ParticleStore& p = sim->particles();
    for (std::size_t g = 0; g < sim->contact_group_count(); ++g) {
      double group_normal[3] = {}, group_tangential[3] = {}, group_ratio = 0.0;
      sim->for_each_contact_in_group(g, [&](const ContactRef& ref, const ContactKinematics&, const ContactResult& res) {
        const ContactKind kind = contact_kind(p, ref);
        (kind == ContactKind::ball_ball ? counts.ball_ball : kind == ContactKind::ball_blade ? counts.ball_blade
                                                                                            : counts.ball_wall)++;
        const double fn = res.normal_force_N, ft = res.tangential_force_N.norm();
        group_normal[int(kind)] += fn;
        group_tangential[int(kind)] += ft;
        normal.add(fn);
        tangential.add(ft);
        if (fn > 0.0) {
          ratio.add(ft / fn);
          group_ratio += ft / fn;
          ++ratios;
        }
        if (kind == ContactKind::ball_blade) {
          const std::uint32_t b = p.motion[ref.i] == Motion::prescribed ? ref.i : ref.j;
          blade_force.add(stats_settings.axis.radial_distance_m(p.position_m[b]), fn);
        }
      });
      for (int kind = 0; kind < 3; ++kind) {
        normal_by_kind[kind] += group_normal[kind];
        tangential_by_kind[kind] += group_tangential[kind];
      }
      ratio_sum += group_ratio;
    }
  }
  REQUIRE(sim->threads_used() == 2);
  REQUIRE(sim->contact_group_count() > 4 * sim->interactions().size());
  REQUIRE(samples == 13);  // steps 12, 16, ..., 60: the window opens at 10 us
  REQUIRE(counts.ball_ball > 500);
  REQUIRE(counts.ball_blade > 10);
  REQUIRE(counts.ball_wall > 100);
  CHECK(in_pass.samples() == samples);
  CHECK(in_pass.counts().ball_ball == counts.ball_ball);
  CHECK(in_pass.counts().ball_blade == counts.ball_blade);
  CHECK(in_pass.counts().ball_wall == counts.ball_wall);
  // The means of all kinds add the kinds' sums in kind order.
  const double contacts = double(counts.total());
  const double normal_sum = 0.0 + normal_by_kind[0] + normal_by_kind[1] + normal_by_kind[2];
  const double tangential_sum = 0.0 + tangential_by_kind[0] + tangential_by_kind[1] + tangential_by_kind[2];
  CHECK(in_pass.mean_normal_force_N() == normal_sum / contacts);
  CHECK(in_pass.mean_tangential_force_N() == tangential_sum / contacts);
  CHECK(in_pass.mean_normal_force_N(ContactKind::ball_blade) == normal_by_kind[1] / double(counts.ball_blade));
  CHECK(in_pass.mean_force_ratio() == ratio_sum / double(ratios));
  // The distributions' counts, added thread by thread (HistogramTally), and their out-of-range ones.
  for (const auto& [kept, reference] : {std::pair{&in_pass.normal_force(), &normal},
                                        std::pair{&in_pass.tangential_force(), &tangential},
                                        std::pair{&in_pass.force_ratio(), &ratio}}) {
    INFO(reference->name());
    CHECK(kept->counts() == reference->counts());
    CHECK(kept->underflow() == reference->underflow());
    CHECK(kept->overflow() == reference->overflow());
    CHECK(kept->sums() == reference->sums());
  }
  REQUIRE(normal.total() > 1000);
  REQUIRE(in_pass.blade_normal_force());
  CHECK(in_pass.blade_normal_force()->counts() == blade_force.counts());
  CHECK(in_pass.blade_normal_force()->sums() == blade_force.sums());
}

TEST_CASE("Contact statistics: a sample of a pass they did not keep is refused", "[accounting][statistics]") {
  auto sim = hand_built();
  ContactStatisticsSettings settings = exact_bins();
  ContactStatistics not_added(settings);
  sim->step();
  CHECK_THROWS_WITH(not_added.sample(*sim), Catch::Contains("did not keep the force pass of step 1") &&
                                                Catch::Contains("add_contact_observer"));
  settings.schedule = {2, 0.0, 1.0};
  ContactStatistics every_second(settings);
  sim->add_contact_observer(every_second);
  sim->step();  // step 2: kept
  every_second.observe(*sim);
  CHECK(every_second.samples() == 1);
  sim->step();  // step 3: not kept
  CHECK_THROWS_WITH(every_second.sample(*sim), Catch::Contains("step 3"));
}
