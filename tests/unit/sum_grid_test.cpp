// The sum grid (dem/core/sum_grid.h): its unit is the power of two the header states, rounding
// gives the nearest multiple of it, and sums of rounded terms are exact, so every order and
// grouping of the same terms gives the same bits, equal to the sum of the terms' whole numbers of
// units computed in integers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "dem/core/sum_grid.h"

using namespace dem;

TEST_CASE("Sum grid: the unit is a power of two, 2^-37 to 2^-36 of the largest term", "[core][sum_grid]") {
  for (double largest : {1e-9, 5.5e-4, 1.0, 3.0, 4.0, 7.9e5}) {
    INFO("largest term " << largest);
    const SumGrid grid = SumGrid::for_terms_up_to(largest);
    const double unit = grid.unit();
    CHECK(std::ldexp(1.0, std::ilogb(unit)) == unit);
    CHECK(unit > std::ldexp(largest, -37));
    CHECK(unit <= std::ldexp(largest, -36));
    // 2^53 units, the room of an exact sum, is more than 2^16 such terms.
    CHECK(std::ldexp(unit, 53) > std::ldexp(largest, SumGrid::headroom_bits));
  }
  // No scale, no grid: terms pass unchanged.
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const SumGrid none = SumGrid::for_terms_up_to(bad);
    CHECK(none.unit() == 0.0);
    CHECK(none.round(0.1) == 0.1);
    CHECK_FALSE(none.exact_for(1.0));
    CHECK(none.exact_for(0.0));
  }
}

TEST_CASE("Sum grid: rounding gives the nearest multiple of the unit", "[core][sum_grid]") {
  const SumGrid grid = SumGrid::for_terms_up_to(2.0);
  const double unit = grid.unit();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 10000; ++k) {
    const double x = std::ldexp(u(rng), -(k % 60));  // from 1 down to far below the unit
    const double rounded = grid.round(x);
    // Independently: the nearest whole number of units, in long double division.
    const auto units = static_cast<long long>(std::nearbyint(static_cast<long double>(x) / unit));
    CHECK(rounded == static_cast<double>(units) * unit);
    CHECK(std::abs(rounded - x) <= 0.5 * unit);
  }
  const Vec3 v(0.3, -1.7, 1e-13);
  const Vec3 r = grid.round(v);
  CHECK(r.x() == grid.round(0.3));
  CHECK(r.y() == grid.round(-1.7));
  CHECK(r.z() == grid.round(1e-13));
}

TEST_CASE("Sum grid: sums of rounded terms are the same in every order and grouping", "[core][sum_grid]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double largest = 10.0;
  const SumGrid grid = SumGrid::for_terms_up_to(largest);
  for (int trial = 0; trial < 200; ++trial) {
    // 64 terms of very different sizes, as a particle's contacts: a blade impact among light touches.
    std::vector<double> terms(64);
    for (double& t : terms) t = grid.round(largest * u(rng) * std::pow(10.0, -6.0 * std::abs(u(rng))));
    REQUIRE(grid.exact_for(largest));
    std::int64_t units = 0;
    for (double t : terms) units += static_cast<std::int64_t>(t / grid.unit());  // exact: t is a multiple
    const double exact = static_cast<double>(units) * grid.unit();
    // In order, shuffled, and in two halves added apart (two shares' buffers).
    double in_order = 0.0;
    for (double t : terms) in_order += t;
    std::shuffle(terms.begin(), terms.end(), rng);
    double shuffled = 0.0, low = 0.0, high = 0.0;
    for (double t : terms) shuffled += t;
    const std::size_t cut = static_cast<std::size_t>(rng() % terms.size());
    for (std::size_t k = 0; k < terms.size(); ++k) (k < cut ? low : high) += terms[k];
    CHECK(in_order == exact);
    CHECK(shuffled == exact);
    CHECK(low + high == exact);
  }
  // The same terms unrounded do depend on the order (the reason for the grid): found in a few tries.
  bool order_mattered = false;
  for (int trial = 0; trial < 100 && !order_mattered; ++trial) {
    std::vector<double> terms(64);
    for (double& t : terms) t = largest * u(rng) * std::pow(10.0, -6.0 * std::abs(u(rng)));
    double forward = 0.0, backward = 0.0;
    for (double t : terms) forward += t;
    for (auto t = terms.rbegin(); t != terms.rend(); ++t) backward += *t;
    order_mattered = forward != backward;
  }
  CHECK(order_mattered);
}
