#pragma once
// Candidate pairs for contact detection: every pair (i < j, dense indices) whose surfaces are
// closer than `skin_m`, except pairs of two prescribed particles (they never interact).
// Implementations share this signature so tests can hold each one against brute force.
#include <cstdint>
#include <vector>

#include "dem/particles/particle_store.h"

namespace dem {

struct IndexPair {
  std::uint32_t i, j;
};

/// O(N^2) reference.
void find_pairs_brute_force(const ParticleStore& particles, double skin_m, std::vector<IndexPair>& out);

/// Uniform cell grid (cell edge >= largest diameter + skin) with a counting sort into cells;
/// O(N). Keeps its buffers between calls.
class CellGrid {
 public:
  /// The pairs come out in cell order whatever the number of threads (each thread searches a
  /// contiguous range of cells; the ranges are joined in order).
  void find_pairs(const ParticleStore& particles, double skin_m, std::vector<IndexPair>& out, int threads = 1);
  /// The particles in cell order (cells z-major, then y, then x): a permutation for
  /// ParticleStore::reorder that puts spatial neighbours next to each other in memory.
  void cell_order(const ParticleStore& particles, double skin_m, std::vector<std::uint32_t>& out);
  std::size_t memory_bytes() const;

 private:
  /// Sorts the particles into cells of edge >= largest diameter + skin.
  void bin(const ParticleStore& particles, double skin_m);

  /// Appends the pairs of cells [first, last) (z-major index) to out.
  void find_pairs_in_cells(const ParticleStore& particles, double skin_m, std::size_t first, std::size_t last,
                           std::vector<IndexPair>& out) const;

  int dims_[3] = {0, 0, 0};
  std::vector<std::uint32_t> cell_start_, sorted_;
  std::vector<std::vector<IndexPair>> found_by_thread_;  ///< threads 1.. (thread 0 writes the output); emptied
};

}  // namespace dem
