#pragma once
// How wide a CellGrid's cells are when the balls are not all of one size. Cells as wide as the
// largest ball put many balls in each cell when a few balls are much larger than the rest, and
// the search tests every pair of balls in neighbouring cells: twenty balls ten times larger in a
// packing of 20,000 took the search 164 times as long (docs/performance.md, "Balls of mixed
// sizes"). The cells are sized instead for the balls up to a bound, and each ball above it is
// searched on its own over the cells its reach covers (CellGrid::find_pairs).
#include <span>

#include "dem/core/vector.h"
#include "dem/particles/particle_store.h"

namespace dem {

/// The box of a store's centres and the range of its radii.
struct BallBounds {
  Vec3 low_m, high_m;
  double radius_smallest_m, radius_largest_m;
};
/// Of a store that is not empty.
BallBounds ball_bounds(const ParticleStore& particles);

/// The radius the cells are sized for: the largest radius of the balls they hold, chosen among
/// the radii down to 1/256 of the largest (in steps of 2^(1/4)) for the least estimated cost of
/// the search; the largest radius (every ball in the cells) unless splitting off the largest
/// balls saves a tenth of it. Balls within 2^(1/4) of one size are never split.
double cell_radius_bound_m(std::span<const double> radius_m, const BallBounds& bounds, double skin_m);

}  // namespace dem
