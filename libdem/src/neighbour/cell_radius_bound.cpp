#include "dem/neighbour/cell_radius_bound.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace dem {

namespace {
constexpr int bins = 33;  ///< bin j < 32: radius in (largest 2^(-(j+1)/4), largest 2^(-j/4)]; bin 32: the rest

struct RadiusBin {
  double count = 0.0, largest_m = 0.0;
};
}  // namespace

BallBounds ball_bounds(const ParticleStore& p) {
  BallBounds b{p.position_m[0], p.position_m[0], std::numeric_limits<double>::infinity(), 0.0};
  for (std::size_t k = 0; k < p.size(); ++k) {
    b.low_m = b.low_m.cwiseMin(p.position_m[k]);
    b.high_m = b.high_m.cwiseMax(p.position_m[k]);
    b.radius_smallest_m = std::min(b.radius_smallest_m, p.radius_m[k]);
    b.radius_largest_m = std::max(b.radius_largest_m, p.radius_m[k]);
  }
  return b;
}

double cell_radius_bound_m(std::span<const double> radius_m, const BallBounds& bounds, double skin_m) {
  const double radius_largest_m = bounds.radius_largest_m;
  const Vec3 extent_m = bounds.high_m - bounds.low_m;
  if (!(radius_largest_m > std::exp2(0.25) * bounds.radius_smallest_m)) return radius_largest_m;
  std::array<RadiusBin, bins> bin{};
  for (const double r : radius_m) {
    const double x = radius_largest_m / r;  // >= 1
    const int j = x < 256.0 ? std::ilogb(x * x * x * x) : bins - 1;  // floor(4 log2 x), exactly
    RadiusBin& b = bin[static_cast<std::size_t>(j)];
    b.count += 1.0;
    b.largest_m = std::max(b.largest_m, r);
  }
  std::array<double, bins + 1> largest_from{};  // largest radius in bins j.. (0 past the last)
  for (int j = bins - 1; j >= 0; --j) largest_from[j] = std::max(largest_from[j + 1], bin[j].largest_m);

  // Estimated cost of the search with the balls of bins < b split off (b = 0: none), from the
  // mean density n / V of the box, each side grown by a cell, in pair tests of the stencil:
  // - the cells' half stencil: 13.5 cells' worth of balls per ball held;
  // - each split-off ball of radius r tests the held balls in the cells its reach r + t + skin
  //   covers, a cube of side 2 r + 4 t + 3 skin with a cell for the rounding, cut to the box,
  //   and visits those cells (one unit each); r is taken as its bin's largest;
  // - the split-off balls against each other, swept along the box's longest side: the pairs
  //   whose centres lie within 4 r_largest + 2 skin of each other along it.
  // The weights of the last two are measured: a least-squares fit of BM_find_pairs_mixed_sizes'
  // and BM_find_pairs_spread_sizes' times, each with the bound forced to 2 to 4 bins, gave 1.9,
  // 3.6 and 2.4 ns per estimated test of the three kinds. A split must save a tenth, for what
  // the estimate leaves out (binning the radii, sorting the large balls: splits of few balls took
  // up to 1.3 times their estimate; docs/performance-history.md, "Thirty-sixth session").
  constexpr double reach_test_weight = 3.6 / 1.9, sweep_test_weight = 2.4 / 1.9, saving_needed = 0.9;
  const double total = static_cast<double>(radius_m.size());
  double unsplit_cost = 0.0, best_cost = 0.0, best_bound_m = radius_largest_m;
  double split = 0.0;  // balls in bins < b
  for (int b = 0; b < bins; ++b) {
    if (b > 0) {
      const double added = bin[static_cast<std::size_t>(b - 1)].count;
      split += added;
      if (added == 0.0) continue;  // the same split as b - 1
    }
    const double held = total - split;
    if (held == 0.0) break;
    const double t = largest_from[static_cast<std::size_t>(b)];
    const double edge = 2.0 * t + skin_m, edge3 = edge * edge * edge;
    const Vec3 box = extent_m.array() + edge;
    double reach_volume_m3 = 0.0;  // the split-off balls' reaches, with this b's cells
    for (int j = 0; j < b; ++j) {
      const RadiusBin& large = bin[static_cast<std::size_t>(j)];
      const double side = 2.0 * large.largest_m + 4.0 * t + 3.0 * skin_m;
      reach_volume_m3 += large.count * box.cwiseMin(Vec3::Constant(side)).prod();
    }
    const double held_density = held / box.prod();
    const double swept = std::min(1.0, (4.0 * radius_largest_m + 2.0 * skin_m) / box.maxCoeff());
    const double cost = 13.5 * held * held_density * edge3 +
                        reach_test_weight * reach_volume_m3 * (held_density + 1.0 / edge3) +
                        sweep_test_weight * 0.5 * split * split * swept;
    if (b == 0) {
      unsplit_cost = best_cost = cost;
    } else if (cost < best_cost && cost < saving_needed * unsplit_cost) {
      best_cost = cost;
      best_bound_m = t;
    }
  }
  return best_bound_m;
}

}  // namespace dem
