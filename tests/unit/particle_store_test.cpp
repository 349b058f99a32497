// The particle store's reorder (the spatial sort): every property moves with its particle, and
// the id-to-index map follows; the map itself (IdIndex) against a std::map; shrinking the store.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>

#include "dem/particles/particle_store.h"

using namespace dem;

TEST_CASE("Reordering the store moves every property with its particle", "[particles]") {
  ParticleStore p;
  constexpr int n = 200;
  for (int k = 0; k < n; ++k) {
    const double x = k;
    p.add({1000 + 7 * k, k % 3, 1e-3 * (1 + k % 5), 2000.0 + k, Vec3(x, 2 * x, 3 * x), Vec3(-x, 0.5, 1),
           Vec3(0, x, -x), k % 4 == 0 ? Motion::prescribed : Motion::integrated});
    p.force_N.back() = Vec3(x, x + 1, x + 2);
    p.torque_N_m.back() = Vec3(-x, -x - 1, -x - 2);
  }
  const ParticleStore before = p;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  const std::uint64_t layout = p.layout_version();
  p.reorder(order);

  CHECK(p.layout_version() != layout);
  REQUIRE(p.size() == std::size_t(n));
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t old = order[k];
    CHECK(p.id[k] == before.id[old]);
    CHECK(p.index_of(p.id[k]) == k);
    CHECK(p.material[k] == before.material[old]);
    CHECK(p.motion[k] == before.motion[old]);
    CHECK(p.radius_m[k] == before.radius_m[old]);
    CHECK(p.mass_kg[k] == before.mass_kg[old]);
    CHECK(p.moment_of_inertia_kg_m2[k] == before.moment_of_inertia_kg_m2[old]);
    CHECK(p.position_m[k] == before.position_m[old]);
    CHECK(p.velocity_m_per_s[k] == before.velocity_m_per_s[old]);
    CHECK(p.angular_velocity_rad_per_s[k] == before.angular_velocity_rad_per_s[old]);
    CHECK(p.force_N[k] == before.force_N[old]);
    CHECK(p.torque_N_m[k] == before.torque_N_m[old]);
  }
  CHECK(p.integrated_count() == before.integrated_count());
  // A new particle still gets a fresh id after the reorder.
  const std::uint32_t added = p.add({-1, 0, 1e-3, 2000.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Motion::integrated});
  CHECK(p.id[added] == before.id[n - 1] + 1);
  CHECK(p.index_of(p.id[added]) == added);
}

TEST_CASE("The id index finds every id, dense or sparse, after inserts and moves", "[particles]") {
  // Against a std::map of the same ids: the store's own 0 .. n-1, ids far beyond the count (a
  // user's numbering, kept in the hash map), and ids that the table grew past after they came.
  IdIndex index;
  std::map<ParticleId, std::uint32_t> reference;
  std::mt19937_64 rng(5);
  std::vector<ParticleId> ids;
  for (ParticleId id = 0; id < 3000; ++id) ids.push_back(id);
  for (int k = 0; k < 300; ++k) ids.push_back(1'000'000'000'000 + static_cast<ParticleId>(rng() % 1'000'000'000));
  std::shuffle(ids.begin(), ids.end(), rng);
  ids.insert(ids.begin(), 1500);  // first: beyond the table's bound then, inside the table later
  for (ParticleId id : ids) {
    if (reference.count(id)) continue;
    const auto k = static_cast<std::uint32_t>(reference.size());  // dense indices, as the store's
    index.insert(id, k);
    reference[id] = k;
  }
  REQUIRE(index.size() == reference.size());
  auto found = [&] {
    std::size_t n = 0;
    for (const auto& [id, k] : reference) n += index.contains(id) && index.at(id) == k;
    return n;
  };
  CHECK(found() == reference.size());
  for (auto& [id, k] : reference) {  // a reorder: every id to another index
    k = static_cast<std::uint32_t>(reference.size()) - 1 - k;
    index.move(id, k);
  }
  CHECK(found() == reference.size());
  for (ParticleId absent : {ParticleId{3000}, ParticleId{-1}, ParticleId{1'000'000'000'000 - 1}}) {
    CHECK_FALSE(index.contains(absent));
    CHECK_THROWS_AS(index.at(absent), std::out_of_range);
    CHECK_THROWS_AS(index.move(absent, 0), std::out_of_range);
  }
  // The dense ids cost the table's 4 B each, not a hash map's node (at most 4 table entries a
  // particle, and the 300 sparse ids' nodes).
  CHECK(index.memory_bytes() < 4 * (4 * reference.size() + 1024) + 300 * 64);
}

TEST_CASE("Shrinking the store keeps every particle and gives back the room", "[particles]") {
  ParticleStore p;
  for (int k = 0; k < 1000; ++k) p.add({-1, 0, 1e-3, 2500.0, Vec3(k, 0, 0)});
  const ParticleStore before = p;
  const std::size_t grown = p.memory_bytes();
  p.shrink_to_fit();
  CHECK(p.memory_bytes() < grown);
  CHECK(p.position_m.capacity() == p.size());
  std::size_t same = 0;
  for (std::uint32_t k = 0; k < p.size(); ++k)
    same += p.id[k] == before.id[k] && p.index_of(p.id[k]) == k && p.position_m[k] == before.position_m[k];
  CHECK(same == p.size());
}
