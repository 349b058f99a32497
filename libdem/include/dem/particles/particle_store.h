#pragma once
// Spheres as a structure of arrays: one array per property, indexed by a dense index that
// may change when the store is reordered; the stable id of a particle never changes.
#include <cstdint>
#include <vector>

#include "dem/core/vector.h"
#include "dem/particles/id_index.h"

namespace dem {

/// How a particle moves: integrated from its forces, or moved by a prescribed motion
/// (for example a ball of a rotating blade), whose forces are only recorded.
enum class Motion : std::uint8_t { integrated, prescribed };

struct ParticleSpec {
  ParticleId id = -1;  ///< -1: the store assigns the next free id
  int material = 0;    ///< index into the scene's material list
  double radius_m = 0.0;
  double density_kg_per_m3 = 0.0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_m_per_s = Vec3::Zero();
  Vec3 angular_velocity_rad_per_s = Vec3::Zero();
  Motion motion = Motion::integrated;
};

class ParticleStore {
 public:
  /// Adds a sphere; throws InputError on a non-positive radius or density or a duplicate id.
  /// Returns its dense index.
  std::uint32_t add(const ParticleSpec& spec);

  std::size_t size() const { return id.size(); }
  bool empty() const { return id.empty(); }
  /// Dense index of a stable id; throws std::out_of_range when unknown.
  std::uint32_t index_of(ParticleId particle_id) const { return index_of_id_.at(particle_id); }
  bool contains(ParticleId particle_id) const { return index_of_id_.contains(particle_id); }

  /// Reorders every array by `new_order` (new_order[k] = old index of the particle now at k)
  /// and rebuilds the id-to-index map.
  void reorder(const std::vector<std::uint32_t>& new_order);

  std::size_t integrated_count() const;
  /// 1/m of an integrated particle, 0 of a prescribed one (it moves as if of infinite mass).
  double inverse_mass_per_kg(std::size_t k) const { return motion[k] == Motion::integrated ? 1.0 / mass_kg[k] : 0.0; }
  /// m* = 1 / (1/m_i + 1/m_j), a prescribed body counting as infinitely heavy; one division
  /// when both are integrated (every contact of every step asks).
  double effective_mass_kg(std::size_t i, std::size_t j) const {
    const bool free_i = motion[i] == Motion::integrated, free_j = motion[j] == Motion::integrated;
    if (free_i && free_j) return mass_kg[i] * mass_kg[j] / (mass_kg[i] + mass_kg[j]);
    return 1.0 / (inverse_mass_per_kg(i) + inverse_mass_per_kg(j));
  }
  /// Heap bytes held by the store (its arrays and the id-to-index map), room for more included.
  std::size_t memory_bytes() const;
  /// Gives back the arrays' room beyond their size (Simulation::start calls it: a store filled
  /// ball by ball holds up to twice its size, which memory_bytes() would count).
  void shrink_to_fit();
  /// Changes whenever a particle is added or the store is reordered, so that a user of dense
  /// indices (the neighbour list) can tell its indices are stale.
  std::uint64_t layout_version() const { return layout_version_; }

  // Per-particle arrays (public for the hot loops; sizes always equal size()).
  std::vector<ParticleId> id;
  std::vector<int> material;
  std::vector<Motion> motion;
  std::vector<double> radius_m;
  std::vector<double> mass_kg;
  std::vector<double> moment_of_inertia_kg_m2;  ///< solid sphere, 2/5 m r^2
  std::vector<Vec3> position_m;
  std::vector<Vec3> velocity_m_per_s;
  std::vector<Vec3> angular_velocity_rad_per_s;
  std::vector<Vec3> force_N;
  std::vector<Vec3> torque_N_m;

 private:
  IdIndex index_of_id_;
  ParticleId next_id_ = 0;
  std::uint64_t layout_version_ = 0;
};

}  // namespace dem
