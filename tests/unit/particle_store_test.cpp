// The particle store's reorder (the spatial sort): every property moves with its particle, and
// the id-to-index map follows.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>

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
