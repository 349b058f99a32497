#pragma once
// Sums that do not depend on the order of their terms. Doubles that are whole multiples of one
// power of two, the unit, add exactly as long as every partial sum stays below 2^53 units: no
// addition rounds, so any order and any grouping of the same terms give the same bits. The
// force pass rounds each contact's loads onto such a grid, so a particle's force is the same
// whichever thread, share or split added its contacts.
//
// The unit follows the largest term: headroom_bits above it, 53 - headroom_bits - 1 bits below
// it (a term's rounding error is at most half a unit, about 2^-37 of the largest term).
#include <algorithm>
#include <cmath>

#include "dem/core/vector.h"

namespace dem {

class SumGrid {
 public:
  /// Room above the largest term the grid was made for: 2^headroom_bits of them in one sum, or
  /// terms that many times larger.
  static constexpr int headroom_bits = 16;

  /// No grid: terms are added as they come, rounding as usual.
  SumGrid() = default;
  /// The grid for terms up to about `largest` (> 0 and finite; anything else gives no grid).
  static SumGrid for_terms_up_to(double largest) {
    SumGrid grid;
    if (!(largest > 0.0) || !std::isfinite(largest)) return grid;
    // 2^53 units = 2^(headroom_bits + 1 + ilogb(largest)) > 2^headroom_bits x largest.
    grid.unit_ = std::ldexp(1.0, std::max(std::ilogb(largest) + 1 + headroom_bits - 53, -1000));
    grid.shift_ = 0x1.8p52 * grid.unit_;
    return grid;
  }

  /// The grid's spacing (0: no grid).
  double unit() const { return unit_; }
  /// x rounded to the nearest multiple of the unit (to even on a tie; x itself without a grid).
  /// Adding 1.5 x 2^52 units leaves the unit as the last bit of the sum (for |x| < 2^51 units),
  /// and subtracting it again is exact (rounding by a large constant, as in Muller et al.,
  /// Handbook of Floating-Point Arithmetic, 2nd ed., 2018). Needs strict IEEE evaluation: no
  /// -ffast-math, which would fold the two operations away.
  double round(double x) const { return (x + shift_) - shift_; }
  /// Each component rounded, as one vector expression (kept in registers, not rebuilt from
  /// three scalars through the stack).
  Vec3 round(const Vec3& v) const { return ((v.array() + shift_) - shift_).matrix(); }
  /// Whether terms up to `largest` sum exactly on this grid when a sum holds at most 2^6 of them
  /// at that size (a particle's contacts): the bound the force pass checks each step.
  bool exact_for(double largest) const {
    return largest == 0.0 || (unit_ > 0.0 && largest <= std::ldexp(unit_, 53 - 6));
  }

 private:
  double unit_ = 0.0, shift_ = 0.0;
};

}  // namespace dem
