#pragma once
// The torque about its axis of every blade's loads at the end of a step, summed on the step's
// threads: each ball on the thread that summed its forces, by blocks of particles fixed by the
// store, added in block order (the same on any number of threads). The blades' balls are written
// by the threads that own them; read on one thread every step, here and in the energy ledger,
// they cost the two-thread driver about 2% of its time (docs/performance-history.md, "Twentieth
// session").
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/geometry/rotating_body.h"
#include "dem/simulation/simulation.h"

namespace dem {

class BladeTorques {
 public:
  explicit BladeTorques(std::vector<const RotatingBody*> blades);

  /// Each blade's RotatingBody::torque_about_axis_N_m now (N m), in the blades' order; the same
  /// sum in another order, so equal to it to within round-off.
  const std::vector<double>& measure(const Simulation& sim);
  /// Heap bytes of its tables (8 B per blade ball, 8 B per blade and block of the store).
  std::size_t memory_bytes() const;

 private:
  struct BladeBall {
    std::uint32_t index, blade;
  };
  std::vector<const RotatingBody*> blades_;
  std::vector<BladeBall> balls_;  ///< by index in the store, of layout layout_
  std::uint64_t layout_ = ~std::uint64_t{0};
  std::vector<double> block_torques_N_m_;  ///< scratch: by block of particles, then blade
  std::vector<double> torques_N_m_;
};

}  // namespace dem
