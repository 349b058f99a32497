// Contact detection: the cell grid finds exactly the brute-force candidate pairs, and the
// neighbour list carries contact histories (the tangential spring) over rebuilds by stable ids.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>

#include "dem/contact/hertz_impact.h"
#include "dem/geometry/cylinder_wall.h"
#include "dem/geometry/plane_wall.h"
#include "dem/neighbour/neighbour_list.h"
#include "dem/neighbour/pair_search.h"
#include "support/impact.h"
#include "support/scenes.h"

using namespace dem;

namespace {
std::vector<std::pair<std::uint32_t, std::uint32_t>> sorted(const std::vector<IndexPair>& pairs) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const IndexPair& p : pairs) out.emplace_back(p.i, p.j);
  std::sort(out.begin(), out.end());
  return out;
}

/// n spheres with radii in [0.5, 2] mm, centres uniform in `box` (overlaps allowed), every
/// fifth one prescribed; `outliers` of them scattered over a cube of 1 m instead; every
/// `large_every`-th one from the fourth (0: none) `large_radius_m` wide instead, the other balls
/// where they would be without it.
ParticleStore random_packing(unsigned seed, std::size_t n, const Vec3& box, std::size_t outliers,
                             std::size_t large_every = 0, double large_radius_m = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleStore p;
  for (std::size_t k = 0; k < n; ++k) {
    ParticleSpec s;
    s.radius_m = 0.5e-3 + 1.5e-3 * u(rng);
    if (large_every > 0 && k % large_every == 3) s.radius_m = large_radius_m;
    s.density_kg_per_m3 = 3600;
    const Vec3 extent = k < outliers ? Vec3(1.0, 1.0, 1.0) : box;
    s.position_m = Vec3(extent.x() * u(rng), extent.y() * u(rng), extent.z() * u(rng));
    s.motion = k % 5 == 0 ? Motion::prescribed : Motion::integrated;
    p.add(s);
  }
  return p;
}
}  // namespace

TEST_CASE("CellGrid finds exactly the brute-force pairs", "[neighbour]") {
  struct Packing {
    const char* name;
    std::size_t n;
    Vec3 box;
    std::size_t outliers;
    std::size_t large_every = 0;
    double large_radius_m = 0.0;
    bool large_outside_cells = false;
  };
  // With far outliers the grid grows its cells past 60 mm (it makes at most 8 cells per ball), so
  // balls of 20 mm stay in them.
  const Packing packings[] = {{"dense cube", 1500, {0.02, 0.02, 0.02}, 0},
                              {"flat layer", 600, {0.05, 0.05, 0.0}, 0},
                              {"cluster and far outliers (grid edge grows)", 400, {0.01, 0.01, 0.01}, 8},
                              {"column", 400, {0.004, 0.004, 0.1}, 0},
                              {"a few balls of 8 mm", 1500, {0.03, 0.03, 0.03}, 0, 150, 8e-3, true},
                              {"balls of 6 mm in a flat layer", 800, {0.06, 0.06, 0.0}, 0, 40, 6e-3, true},
                              {"a ball of 1 m", 600, {0.02, 0.02, 0.02}, 0, 600, 1.0, true},
                              {"balls of 20 mm and far outliers", 600, {0.02, 0.02, 0.02}, 8, 100, 20e-3, false}};
  CellGrid grid;
  std::vector<IndexPair> fast, reference;
  for (const Packing& packing : packings)
    for (unsigned seed : {1u, 2u, 3u}) {
      const ParticleStore p =
          random_packing(seed, packing.n, packing.box, packing.outliers, packing.large_every, packing.large_radius_m);
      for (double skin : {1e-4, 1e-3}) {
        grid.find_pairs(p, skin, fast);
        find_pairs_brute_force(p, skin, reference);
        const auto f = sorted(fast), r = sorted(reference);
        INFO(packing.name << ", seed " << seed << ", skin " << skin << ": grid " << f.size() << " pairs, brute force "
                          << r.size());
        CHECK(std::adjacent_find(f.begin(), f.end()) == f.end());  // no pair twice
        CHECK(f == r);
        CHECK((grid.held_radius_bound_m() < packing.large_radius_m) == packing.large_outside_cells);
        // Split over threads, the same pairs in the same order (the force sums follow it).
        for (int threads : {2, 3}) {
          std::vector<IndexPair> split;
          grid.find_pairs(p, skin, split, threads);
          CHECK(std::equal(split.begin(), split.end(), fast.begin(), fast.end(),
                           [](IndexPair a, IndexPair b) { return a.i == b.i && a.j == b.j; }));
        }
        // The definition of pair_search.h, checked here too: surfaces closer than the skin,
        // not both prescribed.
        std::size_t expected = 0;
        for (std::uint32_t i = 0; i < p.size(); ++i)
          for (std::uint32_t j = i + 1; j < p.size(); ++j)
            expected += (p.position_m[i] - p.position_m[j]).norm() < p.radius_m[i] + p.radius_m[j] + skin &&
                        !(p.motion[i] == Motion::prescribed && p.motion[j] == Motion::prescribed);
        CHECK(r.size() == expected);
        CHECK(r.size() > packing.n);  // many pairs to find
      }
    }
}

TEST_CASE("CellGrid sizes its cells for the many small balls, not for a few large ones", "[neighbour]") {
  // The cost estimate of cell_radius_bound.h splits off a few large balls, and keeps balls of one
  // size, or half of them large, in the cells.
  const double skin = 1e-4;
  CellGrid grid;
  std::vector<IndexPair> pairs;
  auto bound_after_search = [&](const ParticleStore& p) {
    grid.find_pairs(p, skin, pairs);
    return grid.held_radius_bound_m();
  };
  auto largest_radius_below = [](const ParticleStore& p, double limit_m) {
    double largest = 0.0;
    for (double r : p.radius_m)
      if (r < limit_m) largest = std::max(largest, r);
    return largest;
  };
  const Vec3 box(0.03, 0.03, 0.03);
  const ParticleStore few_large = random_packing(4u, 1500, box, 0, 150, 8e-3);  // 10 balls of 8 mm
  CHECK(bound_after_search(few_large) == largest_radius_below(few_large, 8e-3));
  const ParticleStore one_huge = random_packing(5u, 600, box, 0, 600, 1.0);
  CHECK(bound_after_search(one_huge) == largest_radius_below(one_huge, 1.0));

  ParticleStore one_size = random_packing(6u, 1500, box, 0);
  for (double& r : one_size.radius_m) r = 1e-3;
  CHECK(bound_after_search(one_size) == 1e-3);
  ParticleStore half_large = one_size;
  for (std::size_t k = 0; k < half_large.size(); k += 2) half_large.radius_m[k] = 2e-3;
  CHECK(bound_after_search(half_large) == 2e-3);
  // The order puts every ball, the large ones too, into the cells of the same bound.
  std::vector<std::uint32_t> order;
  grid.cell_order(few_large, skin, order);
  CHECK(grid.held_radius_bound_m() == largest_radius_below(few_large, 8e-3));
  std::vector<std::uint32_t> seen(order);
  std::sort(seen.begin(), seen.end());
  std::vector<std::uint32_t> every(few_large.size());
  std::iota(every.begin(), every.end(), 0u);
  CHECK(seen == every);
}

TEST_CASE("The default skin is 0.4 x the largest radius of the balls the cells hold", "[neighbour]") {
  // Balls of 1 mm on a lattice of pitch 2.5 mm (none touching), and in its place, where asked,
  // balls of `large_radius_m`.
  auto skin_chosen = [](double large_radius_m, std::size_t large_count, bool every_other_double) {
    SimulationSettings settings;
    settings.time_step_s = 1e-7;
    auto sim = test::one_material(settings, ContactLawSpec{});
    const double pitch = 2.5e-3;
    std::vector<Vec3> large_at;
    for (std::size_t k = 0; k < large_count; ++k) large_at.push_back(Vec3(0.01 + 0.02 * double(k), 0.015, 0.015));
    for (int k = 0; k < 20 * 12 * 12; ++k) {
      const Vec3 x(pitch * (k % 20), pitch * (k / 20 % 12), pitch * (k / 240));
      bool clear = true;
      for (const Vec3& c : large_at) clear = clear && (x - c).norm() > large_radius_m + 1.1e-3;
      const double r = every_other_double && k % 2 == 0 ? 1.2e-3 : 1e-3;
      if (clear) sim->particles().add({-1, 0, r, 3600.0, x, {}, {}});
    }
    for (const Vec3& c : large_at) sim->particles().add({-1, 0, large_radius_m, 3600.0, c, {}, {}});
    // The first step builds the list: before it there is none to read (a crash, before).
    CHECK_THROWS_WITH(sim->neighbours(), Catch::Matchers::Contains("no step has run yet"));
    sim->step();
    return sim->neighbours().skin_m();
  };
  CHECK(skin_chosen(0.0, 0, false) == Approx(0.4e-3).epsilon(1e-15));
  // Two balls of 6 mm are searched on their own: the skin follows the small balls.
  CHECK(skin_chosen(6e-3, 2, false) == Approx(0.4e-3).epsilon(1e-15));
  // Half the balls 1.2 mm: splitting off half the balls would cost more, so all stay in the
  // cells and the skin follows 1.2 mm.
  CHECK(skin_chosen(0.0, 0, true) == Approx(0.48e-3).epsilon(1e-15));
}

TEST_CASE("CellGrid's cell order runs slowest across a box's longest side, and the pairs follow it", "[neighbour]") {
  // Balls in a box 10 times longer along one axis. Each cell's edge is here at most the largest
  // diameter plus the skin (4 mm + 1 mm; less when the largest balls are searched on their own,
  // cell_radius_bound.h), so in layers across the long axis no particle of the order lies more
  // than that behind the furthest one before it along that axis;
  // along a short axis (the layers of the old z-major order, for z) the order sweeps back and
  // forth over the whole box.
  const double skin = 1e-3, edge = 4e-3 + skin, long_side = 0.1, short_side = 0.01;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 box = Vec3::Constant(short_side);
    box[axis] = long_side;
    const ParticleStore p = random_packing(7u + unsigned(axis), 2000, box, 0);
    CellGrid grid;
    std::vector<std::uint32_t> order;
    grid.cell_order(p, skin, order);
    REQUIRE(order.size() == p.size());
    std::vector<std::uint32_t> seen(order);
    std::sort(seen.begin(), seen.end());
    std::vector<std::uint32_t> every(p.size());
    std::iota(every.begin(), every.end(), 0u);
    CHECK(seen == every);  // a permutation
    auto furthest_fallback = [&](int a) {
      double furthest = -1.0, fallback = 0.0;
      for (std::uint32_t k : order) {
        furthest = std::max(furthest, p.position_m[k][a]);
        fallback = std::max(fallback, furthest - p.position_m[k][a]);
      }
      return fallback;
    };
    INFO("long axis " << axis);
    CHECK(furthest_fallback(axis) <= edge);
    for (int a = 0; a < 3; ++a)
      if (a != axis) CHECK(furthest_fallback(a) > 0.5 * short_side);
    // The pairs found after the order was chosen are still exactly the brute-force ones.
    std::vector<IndexPair> fast, reference;
    grid.find_pairs(p, skin, fast);
    find_pairs_brute_force(p, skin, reference);
    CHECK(sorted(fast) == sorted(reference));
    CHECK(fast.size() > p.size());
  }
}

namespace {
// A history whose every field identifies the pair and the orientation (first partner id `a`).
ContactHistory tagged_history(ParticleId a, ParticleId b) {
  const double sign = a < b ? 1.0 : -1.0;
  const auto low = static_cast<double>(std::min(a, b)), high = static_cast<double>(std::max(a, b));
  ContactHistory h;
  h.tangential_displacement_m = sign * 1e-9 * Vec3(low + 1, high + 1, low * high + 1);
  h.normal_force_N = 1000 * low + high;
  h.overlap_m = 1e-9 * (low + high);
  return h;
}

/// A row of spheres in three touching groups of four; the first group touches the floor z = 0.
struct Row {
  ParticleStore particles;
  std::vector<std::unique_ptr<Wall>> walls;
  Row() {
    walls.push_back(std::make_unique<PlaneWall>("floor", 0, Vec3::Zero(), Vec3::UnitZ()));
    const double r = 1e-3;
    double x = 0.0;
    for (int k = 0; k < 12; ++k) {
      x += k % 4 == 0 ? 2.5 * r : 1.99 * r;
      particles.add({-1, 0, r, 3600, {x, 0.0, k < 4 ? 0.99 * r : 1.2 * r}});
    }
  }
};

void tag_touching(const ParticleStore& p, NeighbourList& list) {
  for (std::size_t u = 0; u < list.pairs().size(); ++u) {
    const PairCandidate& c = list.pairs()[u];
    if ((p.position_m[c.i] - p.position_m[c.j]).norm() < p.radius_m[c.i] + p.radius_m[c.j])
      list.pair_histories().set(static_cast<std::uint32_t>(u), tagged_history(p.id[c.i], p.id[c.j]));
  }
  for (WallCandidate& c : list.wall_candidates()[0]) {
    c.touching = p.position_m[c.i].z() < p.radius_m[c.i];
    c.history = c.touching ? tagged_history(p.id[c.i], -1) : ContactHistory{};
  }
}

/// Puts the store in a random order (as a spatial sort would, moving every particle).
void shuffle(ParticleStore& p, unsigned seed) {
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  p.reorder(order);
}

/// Every touching pair and wall contact holds its own history, seen from its current first partner
/// (the parts of the pairs' histories the list keeps; the others read as zero).
void check_histories(const ParticleStore& p, const NeighbourList& list, bool springs = true, bool normals = true) {
  std::size_t touching = 0;
  for (std::size_t u = 0; u < list.pairs().size(); ++u) {
    const PairCandidate& c = list.pairs()[u];
    const bool should = (p.position_m[c.i] - p.position_m[c.j]).norm() < p.radius_m[c.i] + p.radius_m[c.j];
    INFO("pair of ids " << p.id[c.i] << ", " << p.id[c.j]);
    const std::optional<std::size_t> record = list.pair_histories().find(static_cast<std::uint32_t>(u));
    CHECK(record.has_value() == should);
    if (!should || !record) continue;
    ++touching;
    const ContactHistory expected = tagged_history(p.id[c.i], p.id[c.j]);
    const ContactHistory h = list.pair_histories().history(list.pair_histories().block_of(u), *record);
    CHECK(h.tangential_displacement_m == (springs ? expected.tangential_displacement_m : Vec3::Zero()));
    CHECK(h.normal_force_N == (normals ? expected.normal_force_N : 0.0));
    CHECK(h.overlap_m == (normals ? expected.overlap_m : 0.0));
  }
  for (const WallCandidate& c : list.wall_candidates()[0]) {
    const bool should = p.position_m[c.i].z() < p.radius_m[c.i];
    INFO("wall contact of id " << p.id[c.i]);
    CHECK(c.touching == should);
    if (should) CHECK(c.history.tangential_displacement_m == tagged_history(p.id[c.i], -1).tangential_displacement_m);
  }
  CHECK(touching == 9);
}
}  // namespace

TEST_CASE("Neighbour list keeps contact histories across a forced rebuild", "[neighbour][history]") {
  Row row;
  NeighbourList list(2e-4);
  list.rebuild(row.particles, row.walls, 0.0);
  tag_touching(row.particles, list);
  list.rebuild(row.particles, row.walls, 0.0);
  check_histories(row.particles, list);
}

// The list remembers the ids it was built with, so a reorder of the store between builds keeps
// every history on its pair, with the spring's sign following the pair's order.
TEST_CASE("Neighbour list keeps contact histories across a reorder of the store", "[neighbour][history]") {
  Row row;
  NeighbourList list(2e-4);
  list.rebuild(row.particles, row.walls, 0.0);
  tag_touching(row.particles, list);
  shuffle(row.particles, 5);
  list.rebuild(row.particles, row.walls, 0.0);
  check_histories(row.particles, list);
}

// A scene whose laws keep no normal history (or no spring) stores none: the list holds only the
// parts it is told to keep, carries them over a reorder, and the others read as zero.
TEST_CASE("Neighbour list keeps only the history parts its scene's laws use", "[neighbour][history]") {
  for (const auto [springs, normals] : {std::pair{true, false}, std::pair{false, true}, std::pair{false, false}}) {
    INFO("springs kept " << springs << ", normal histories kept " << normals);
    Row row;
    NeighbourList full(2e-4), part(2e-4);
    full.rebuild(row.particles, row.walls, 0.0);
    part.rebuild(row.particles, row.walls, 0.0);
    part.keep_history(springs, normals);
    tag_touching(row.particles, full);
    tag_touching(row.particles, part);
    shuffle(row.particles, 11);
    full.rebuild(row.particles, row.walls, 0.0);
    part.rebuild(row.particles, row.walls, 0.0);
    check_histories(row.particles, part, springs, normals);
    // 24 B per touching pair for the spring, 16 B for the normal force and overlap (and the same
    // share of the blocks' room to grow: an eighth more, and 16 records).
    const std::size_t saved = (springs ? 0 : 24) + (normals ? 0 : 16), touching = 9;
    REQUIRE(part.pair_histories().block_count() == 1);
    CHECK(full.memory_bytes() - part.memory_bytes() >= saved * touching);
    CHECK(full.memory_bytes() - part.memory_bytes() <= saved * (touching + touching / 8 + 16));
    // Taken up again, a part starts from zero; the other keeps its values.
    part.keep_history(true, true);
    const PairHistoryBlocks& histories = part.pair_histories();
    REQUIRE(histories.touching(0).size() == touching);
    for (std::size_t r = 0; r < touching; ++r) {
      if (!springs) CHECK(histories.history(0, r).tangential_displacement_m == Vec3::Zero());
      if (!normals) CHECK(histories.history(0, r).normal_force_N == 0.0);
    }
    check_histories(row.particles, part, springs, normals);
  }
}

TEST_CASE("Rebuilding the neighbour list during contacts does not change the motion", "[neighbour][history]") {
  // The same oblique impacts (a pair, and a sphere on a wall), frictional with a tangential
  // spring, once with a skin so large the list is never rebuilt during the contacts and once with
  // a skin so small it is rebuilt almost every step. The histories carried over must make the two
  // runs identical.
  const Material mat = test::alumina_study();
  const double r = 1.5e-3, mass = test::sphere_mass_kg(mat, r);
  const double dt = hertz_impact(0.5 * mass, 0.5 * r, effective_youngs_modulus_Pa(mat, mat), 1.0).duration_s / 100;
  ContactLawSpec law;
  law.tangential.model = TangentialModel::mindlin;
  law.friction_coefficient = 0.5;
  law.damping.rule = DampingRule::restitution;
  law.damping.restitution = 0.8;
  struct Run {
    std::unique_ptr<Simulation> sim;
    std::size_t rebuilds_in_contact = 0, pair_contact_steps = 0, wall_contact_steps = 0;
  };
  auto run = [&](double skin_m) {
    Run out{test::one_material({dt, Integrator::velocity_verlet, Vec3::Zero(), skin_m}, law, mat)};
    Simulation& sim = *out.sim;
    test::add_floor(sim);
    test::add_ball_above_floor(sim, r, 1e-6, {0.3, 0.1, -0.5}, {0, 100, 0});
    const double x = std::sqrt(4.0 - 0.36) * r + 1e-6;  // touching after ~1 um at 0.6 r offset
    sim.particles().add({1, 0, r, mat.density_kg_per_m3, {0.01, 0, 0.01}, {0.5, 0, 0}, {0, 0, 200}});
    sim.particles().add({2, 0, r, mat.density_kg_per_m3, {0.01 + x, 0.6 * r, 0.01}, {-0.5, 0, 0}});
    for (int s = 0; s < 500; ++s) {
      const std::size_t before = s == 0 ? 0 : sim.neighbours().rebuild_count();
      sim.step();
      const ContactTotals& t = sim.contact_totals();
      out.pair_contact_steps += t.pair_contacts;
      out.wall_contact_steps += t.wall_contacts;
      if (s > 0 && t.pair_contacts + t.wall_contacts > 0) out.rebuilds_in_contact += sim.neighbours().rebuild_count() - before;
    }
    REQUIRE(sim.contact_totals().pair_contacts + sim.contact_totals().wall_contacts == 0);
    return out;
  };
  const Run still = run(0.01), busy = run(1e-8);
  INFO("rebuilds during contacts: large skin " << still.rebuilds_in_contact << ", small skin " << busy.rebuilds_in_contact
                                               << "; contact steps: pair " << still.pair_contact_steps << ", wall "
                                               << still.wall_contact_steps);
  CHECK(still.rebuilds_in_contact == 0);
  CHECK(busy.rebuilds_in_contact > 20);
  CHECK(still.pair_contact_steps > 20);
  CHECK(still.wall_contact_steps > 20);
  const ParticleStore &a = still.sim->particles(), &b = busy.sim->particles();
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("particle " << k);
    CHECK(a.velocity_m_per_s[k] == b.velocity_m_per_s[k]);
    CHECK(a.angular_velocity_rad_per_s[k] == b.angular_velocity_rad_per_s[k]);
    CHECK(a.position_m[k] == b.position_m[k]);
  }
}

// The wall candidates are found in chunks of the store on the threads: more particles than one
// chunk, near two walls, with 1, 2 and 3 threads, against the definition (surface within the
// skin, not prescribed; each list in index order), and their histories kept across a reorder.
TEST_CASE("Wall candidates over several chunks: the definition, in index order, for any number of threads",
          "[neighbour][history]") {
  ParticleStore p = random_packing(7, 5000, {0.04, 0.04, 0.04}, 0);
  std::vector<std::unique_ptr<Wall>> walls;
  walls.push_back(std::make_unique<PlaneWall>("floor", 0, Vec3(0, 0, 0.004), Vec3::UnitZ()));
  walls.push_back(std::make_unique<CylinderWall>("pot", 0, Vec3(0.02, 0.02, 0.0), 0.019));
  const double skin_m = 5e-4;
  auto distance_m = [&](std::size_t w, std::uint32_t k) {
    return w == 0 ? p.position_m[k].z() - 0.004
                  : 0.019 - std::hypot(p.position_m[k].x() - 0.02, p.position_m[k].y() - 0.02);
  };
  auto expected = [&](std::size_t w) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t k = 0; k < p.size(); ++k)
      if (p.motion[k] != Motion::prescribed && distance_m(w, k) < p.radius_m[k] + skin_m) out.push_back(k);
    return out;
  };
  for (int threads : {1, 2, 3}) {
    INFO(threads << " thread(s)");
    NeighbourList list(skin_m);
    list.rebuild(p, walls, 0.0, threads);
    for (std::size_t w = 0; w < walls.size(); ++w) {
      std::vector<std::uint32_t> found;
      for (const WallCandidate& c : list.wall_candidates()[w]) found.push_back(c.i);
      INFO("wall " << walls[w]->name());
      CHECK(found == expected(w));
      CHECK(found.size() > 400);  // several chunks contribute
      // Tag the touching ones by id; a reorder of the store must keep each on its particle.
      for (WallCandidate& c : list.wall_candidates()[w]) {
        c.touching = distance_m(w, c.i) < p.radius_m[c.i];
        c.history = c.touching ? tagged_history(p.id[c.i], -1 - static_cast<ParticleId>(w)) : ContactHistory{};
      }
    }
    ParticleStore shuffled = p;
    shuffle(shuffled, static_cast<unsigned>(threads));
    list.rebuild(shuffled, walls, 0.0, threads);
    std::size_t touching = 0;
    for (std::size_t w = 0; w < walls.size(); ++w)
      for (const WallCandidate& c : list.wall_candidates()[w]) {
        const Vec3& x = shuffled.position_m[c.i];
        const double d = w == 0 ? x.z() - 0.004 : 0.019 - std::hypot(x.x() - 0.02, x.y() - 0.02);
        const bool should = d < shuffled.radius_m[c.i];
        INFO("wall " << w << ", particle id " << shuffled.id[c.i]);
        REQUIRE(c.touching == should);
        if (!should) continue;
        ++touching;
        const ContactHistory h = tagged_history(shuffled.id[c.i], -1 - static_cast<ParticleId>(w));
        CHECK(c.history.normal_force_N == h.normal_force_N);
        CHECK(c.history.tangential_displacement_m == h.tangential_displacement_m);
      }
    CHECK(touching > 200);
  }
}
