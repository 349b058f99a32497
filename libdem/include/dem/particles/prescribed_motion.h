#pragma once
// Extension point for particles moved by a rule rather than by their forces (blades, pistons).
#include "dem/particles/particle_store.h"

namespace dem {

class PrescribedMotion {
 public:
  virtual ~PrescribedMotion() = default;
  /// Sets position, velocity and angular velocity of the particles it drives at time t.
  virtual void apply(ParticleStore& particles, double time_s) const = 0;
  /// The same for those of its particles whose dense index lies in [first_index, last_index). A
  /// simulation on several threads calls it on each thread for the parts of the store that thread
  /// moves, so that each core writes the cache lines it works on. The default moves all of the
  /// motion's particles in the call whose range starts at index 0.
  virtual void apply_in_range(ParticleStore& particles, double time_s, std::size_t first_index,
                              std::size_t /*last_index*/) const {
    if (first_index == 0) apply(particles, time_s);
  }
};

}  // namespace dem
