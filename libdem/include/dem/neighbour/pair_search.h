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
  /// The particles in cell order: a permutation for ParticleStore::reorder that puts spatial
  /// neighbours next to each other in memory. It also chooses the order of the cells' axes
  /// (slowest: the one across which the particles' layers are thinnest, pair_search.cpp), which
  /// find_pairs keeps until the next cell_order, so that the pairs come in the store's order
  /// (before the first: z slowest, then y, then x).
  void cell_order(const ParticleStore& particles, double skin_m, std::vector<std::uint32_t>& out);
  std::size_t memory_bytes() const;

 private:
  /// Sorts the particles into cells of edge >= largest diameter + skin, in the order of axes_,
  /// which it chooses first when choose_axes.
  void bin(const ParticleStore& particles, double skin_m, bool choose_axes);
  void choose_axis_order(const Eigen::Vector3i& dims, const std::vector<Eigen::Vector3i>& cell_coordinates);

  /// Appends the pairs of cells [first, last) (cell index in the order of axes_) to out.
  void find_pairs_in_cells(const ParticleStore& particles, double skin_m, std::size_t first, std::size_t last,
                           std::vector<IndexPair>& out) const;

  int axes_[3] = {0, 1, 2};  ///< the cells' axes, fastest to slowest
  int dims_[3] = {0, 0, 0};   ///< cells along axes_[0], axes_[1], axes_[2]
  std::vector<std::uint32_t> cell_start_, sorted_;
  std::vector<std::vector<IndexPair>> found_by_thread_;  ///< threads 1.. (thread 0 writes the output); emptied
};

}  // namespace dem
