#pragma once
// Verlet list with a skin: candidate particle pairs and particle-wall pairs, each with its
// contact history. Rebuilt when the largest displacement since the last build exceeds half the
// skin; histories of touching contacts survive a rebuild, matched by the partners' stable ids.
#include <cstdint>
#include <memory>
#include <vector>

#include "dem/contact/contact_state.h"
#include "dem/core/huge_page_allocator.h"
#include "dem/geometry/wall.h"
#include "dem/neighbour/pair_history_blocks.h"
#include "dem/neighbour/pair_search.h"

namespace dem {

/// A candidate pair (dense indices, i < j). Whether it touched at the last force evaluation, and
/// its history, are in NeighbourList::pair_histories(): the force pass streams the indices of every
/// candidate each step, and the histories only of those that touch (a quarter of them in the
/// reference mill).
using PairCandidate = IndexPair;

struct WallCandidate {
  std::uint32_t i;  ///< dense particle index
  bool touching = false;
  ContactHistory history;  ///< whole, whatever the laws use: wall candidates are few beside the pairs
};

class NeighbourList {
 public:
  /// Throws InputError when the skin is not > 0.
  explicit NeighbourList(double skin_m);

  double skin_m() const { return skin_m_; }
  /// True when a particle moved more than half the skin since the last build, or the store was
  /// reordered (or grown) since.
  bool needs_rebuild(const ParticleStore& particles) const;
  /// Whether the list was built on the store's current layout (no reorder or growth since).
  bool matches_layout(const ParticleStore& particles) const {
    return layout_version_at_build_ == particles.layout_version();
  }
  /// Whether particle k, now at x, has moved more than half the skin since the last build
  /// (only meaningful while matches_layout()).
  bool moved_too_far(std::uint32_t k, const Vec3& x_m) const {
    return (x_m - position_at_build_m_[k]).squaredNorm() > 0.25 * skin_m_ * skin_m_;
  }
  /// Rebuilds the candidate lists and carries the histories of touching contacts over.
  void rebuild(const ParticleStore& particles, const std::vector<std::unique_ptr<Wall>>& walls, double time_s,
               int threads = 1);

  const std::vector<PairCandidate>& pairs() const { return pairs_; }
  /// The touching pairs of the last force evaluation and their histories, seen from each pair's
  /// i, by blocks of pairs() (a contact that begins starts from zero).
  PairHistoryBlocks& pair_histories() { return histories_; }
  const PairHistoryBlocks& pair_histories() const { return histories_; }
  /// Which parts of the pairs' histories the list keeps: the union over the scene's laws
  /// (ContactLaw::fields_used; PairHistoryBlocks::keep). Both are kept until told otherwise.
  void keep_history(bool tangential_spring, bool normal_history) { histories_.keep(tangential_spring, normal_history); }
  /// wall_candidates()[w]: particles near wall w.
  std::vector<std::vector<WallCandidate>>& wall_candidates() { return wall_candidates_; }
  const std::vector<std::vector<WallCandidate>>& wall_candidates() const { return wall_candidates_; }
  std::size_t rebuild_count() const { return rebuild_count_; }

  /// Cell order of the particles: the permutation for ParticleStore::reorder that puts particles
  /// of one grid cell next to each other (cache locality of the force loops).
  std::vector<std::uint32_t> spatial_order(const ParticleStore& particles);

  /// Heap bytes held by the list.
  std::size_t memory_bytes() const;

 private:
  void carry_pair_histories(const ParticleStore& p, const std::vector<std::uint32_t>& now_index, int threads);
  void build_wall_candidates(const ParticleStore& p, const std::vector<std::unique_ptr<Wall>>& walls, double time_s,
                             const std::vector<std::uint32_t>& now_index, int threads);

  double skin_m_;
  CellGrid grid_;
  std::vector<PairCandidate> pairs_;
  PairHistoryBlocks histories_;
  std::vector<std::vector<WallCandidate>> wall_candidates_;
  std::vector<Vec3> position_at_build_m_;
  std::vector<ParticleId> id_at_build_;  ///< who was at each dense index at the last build
  std::uint64_t layout_version_at_build_ = ~std::uint64_t{0};
  std::size_t rebuild_count_ = 0;
  // Scratch of a build: kept_start_ and wall_flag_ (4 and 1 B per ball) are kept between builds,
  // kept_ is given back (see rebuild).
  std::vector<std::uint32_t> kept_start_;
  struct Kept {
    std::uint32_t partner;
    ContactHistory history;  ///< seen from the first partner now
  };
  std::vector<Kept, HugePageAllocator<Kept>> kept_;
  std::vector<std::uint8_t> wall_flag_;  ///< per particle: a candidate of the wall being built
};

}  // namespace dem
