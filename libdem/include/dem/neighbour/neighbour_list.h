#pragma once
// Verlet list with a skin: candidate particle pairs and particle-wall pairs, each with its
// contact history. Rebuilt when the largest displacement since the last build exceeds half the
// skin; histories of touching contacts survive a rebuild, matched by the partners' stable ids.
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "dem/contact/contact_state.h"
#include "dem/core/huge_page_allocator.h"
#include "dem/geometry/wall.h"
#include "dem/neighbour/pair_search.h"

namespace dem {

struct ContactColumns;

/// A candidate pair (dense indices, i < j). Its state is in NeighbourList::pair_touching() and
/// pair_history() at the same index: the force pass streams the indices of every candidate each
/// step, and touches the histories only of those that touch (a quarter of them in a dense packing).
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
  /// pair_touching()[u]: whether pairs()[u] touched at the last force evaluation (0 or 1).
  std::vector<std::uint8_t>& pair_touching() { return pair_touching_; }
  const std::vector<std::uint8_t>& pair_touching() const { return pair_touching_; }
  /// Which parts of the pairs' histories the list keeps: the union over the scene's laws
  /// (ContactLaw::fields_used). A part not kept takes no memory and reads as zero; a part taken
  /// up again starts from zero. Both are kept until told otherwise.
  void keep_history(bool tangential_spring, bool normal_history);
  /// f(spring, normal), each a std::bool_constant: whether the list keeps the spring and the
  /// normal history, as constants for code that runs per contact (the force pass is compiled
  /// once per layout). The *_kept functions below are valid only for the layout given.
  template <class F>
  decltype(auto) with_history_layout(F&& f) const {
    using Kept = std::true_type;
    using Not = std::false_type;
    if (keeps_spring_) return keeps_normal_ ? f(Kept{}, Kept{}) : f(Kept{}, Not{});
    return keeps_normal_ ? f(Not{}, Kept{}) : f(Not{}, Not{});
  }
  /// The history of pairs()[u], seen from its i: only meaningful while pair_touching()[u] (a
  /// contact that ends keeps its last one until a rebuild; one that begins starts from zero).
  ContactHistory pair_history(std::size_t u) const {
    return with_history_layout([&](auto spring, auto normal) {
      return pair_history_kept<decltype(spring)::value, decltype(normal)::value>(u);
    });
  }
  /// Stores the parts of h the list keeps.
  void set_pair_history(std::size_t u, const ContactHistory& h) {
    with_history_layout([&](auto spring, auto normal) {
      set_pair_history_kept<decltype(spring)::value, decltype(normal)::value>(u, h);
    });
  }
  /// set_pair_history(slots[k], batch.history(k)) for every k of slots.
  void store_pair_histories(const ContactColumns& batch, std::span<const std::uint32_t> slots);

  template <bool Spring, bool Normal>
  ContactHistory pair_history_kept(std::size_t u) const {
    ContactHistory h;
    const double* v = pair_history_values_.data() + u * record_values(Spring, Normal);
    if constexpr (Spring) h.tangential_displacement_m = Vec3(v[0], v[1], v[2]);
    if constexpr (Normal) {
      h.normal_force_N = v[Spring ? 3 : 0];
      h.overlap_m = v[Spring ? 4 : 1];
    }
    return h;
  }
  template <bool Spring, bool Normal>
  void set_pair_history_kept(std::size_t u, const ContactHistory& h) {
    double* v = pair_history_values_.data() + u * record_values(Spring, Normal);
    if constexpr (Spring) {
      v[0] = h.tangential_displacement_m.x();
      v[1] = h.tangential_displacement_m.y();
      v[2] = h.tangential_displacement_m.z();
    }
    if constexpr (Normal) {
      v[Spring ? 3 : 0] = h.normal_force_N;
      v[Spring ? 4 : 1] = h.overlap_m;
    }
  }
  template <bool Spring, bool Normal>
  void prefetch_pair_history_kept(std::size_t u) const {
    if constexpr (Spring || Normal)
      __builtin_prefetch(pair_history_values_.data() + u * record_values(Spring, Normal), 1);
  }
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
  std::vector<std::uint8_t> pair_touching_;
  /// Values per pair: the spring's 3, the normal force and overlap's 2.
  static constexpr std::size_t record_values(bool spring, bool normal) { return (spring ? 3 : 0) + (normal ? 2 : 0); }
  // The pairs' histories, record_values(keeps_spring_, keeps_normal_) values per pair, next to
  // each other (one cache line for most touching pairs): the spring (3 values, m) if kept, then
  // the normal force (N) and the overlap (m) if kept.
  std::vector<double> pair_history_values_;
  bool keeps_spring_ = true, keeps_normal_ = true;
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
