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

/// Uniform cell grid with a counting sort into cells; O(N). A cell's edge is at least the diameter
/// plus the skin of every ball it holds; balls much larger than most (cell_radius_bound.h) are
/// held in no cell, and each is tested against the balls of the cells its reach covers and
/// against the other large balls. Keeps its buffers between calls.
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
  /// The largest radius of a ball the cells held at the last find_pairs or cell_order: the
  /// balls wider than it were searched outside the cells.
  double held_radius_bound_m() const { return bound_radius_m_; }

 private:
  /// Sorts the particles into cells of edge >= 2 bound_radius_m_ + skin, in the order of axes_,
  /// which it chooses first when choose_axes. With split_large, the balls wider than the bound go
  /// to large_ instead of the cells; without, every ball goes into the cell of its centre.
  void bin(const ParticleStore& particles, double skin_m, bool choose_axes, bool split_large);
  void choose_axis_order(const Eigen::Vector3i& dims, const std::vector<Eigen::Vector3i>& cell_coordinates);

  /// Appends the pairs of cells [first, last) (cell index in the order of axes_) to out, cell by
  /// cell: those of the large balls whose centres it holds, then those of the balls it holds.
  void find_pairs_in_cells(const ParticleStore& particles, double skin_m, std::size_t first, std::size_t last,
                           std::vector<IndexPair>& out) const;
  /// Lists the large balls in large_by_sweep_ by their coordinate along sweep_axis_, lowest
  /// first, and each one's place there in sweep_rank_.
  void sort_large_for_sweep(const ParticleStore& particles);

  int axes_[3] = {0, 1, 2};  ///< the cells' axes, fastest to slowest
  int dims_[3] = {0, 0, 0};   ///< cells along axes_[0], axes_[1], axes_[2]
  std::vector<std::uint32_t> cell_start_, sorted_;
  double bound_radius_m_ = 0.0;   ///< the largest radius of a ball held in a cell
  double largest_radius_m_ = 0.0;  ///< of every ball, the large ones included
  Vec3 origin_m_ = Vec3::Zero();  ///< the grid's low corner
  double inverse_edge_per_m_ = 0.0;
  /// The large balls (radius > bound_radius_m_, after a bin with split_large) by cell, then
  /// index; their cells; and, for their pairs with each other, their indices in the order of
  /// their coordinates along the box's longest side, with each one's place in that order.
  std::vector<std::uint32_t> large_, large_cell_, large_by_sweep_, sweep_rank_;
  int sweep_axis_ = 0;
  std::vector<std::vector<IndexPair>> found_by_thread_;  ///< threads 1.. (thread 0 writes the output); emptied
};

}  // namespace dem
