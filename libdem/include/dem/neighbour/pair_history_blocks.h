#pragma once
// The contact histories of a neighbour list's touching candidate pairs, block by block of the
// candidate list: each block holds its touching candidates, in candidate order, and their
// histories next to each other. The force pass reads and writes a block's histories in one run,
// and finds each contact's by a merge. A slot per candidate (40 B; three in four of them idle in
// the reference mill) spread the touching ones over a list four times as long: in blocks, the
// mill's neighbour list holds 169 B per ball instead of 284, and its driver from the dense state
// takes 0.879 of the time on one thread and 0.952 on two. Where nearly every candidate touches
// (a compressed lattice), they cost up to 3% more (docs/performance-history.md, "Twenty-ninth
// session").
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#include "dem/contact/contact_state.h"

namespace dem {

struct ContactColumns;

class PairHistoryBlocks {
 public:
  /// Candidates per block of a list of `candidates`: 2,048, or 1,024 in a list shorter than 16
  /// blocks of 2,048. The force pass's pair items are these blocks, one thread each. An item has a
  /// fixed cost (its sort into batches, its merge with the block, a law call per batch, an
  /// observer call per group), and the last item of a pass sets how long one thread waits for
  /// another. Against 1,024 throughout, in the reference mill from its dense state: 2,048 took
  /// 0.974 and 0.967 of the driver's time on one and two threads, 0.989 and 0.999 of the bare
  /// step's; 512 took 1.036 on two threads, 3,072 and 4,096 1.001-1.017 of 2,048's. A packing of
  /// 2,000 balls (11,000 candidates: three items a share of two) took 1.11 on two threads with
  /// 2,048 (docs/performance-history.md, "Thirty-eighth session"). On the length of the list
  /// alone, so the items do not depend on the threads.
  static std::size_t block_candidates_for(std::size_t candidates) { return std::size_t{1} << block_shift_for(candidates); }
  /// Candidates per block of the list of the last reset.
  std::size_t block_candidates() const { return std::size_t{1} << block_shift_; }

  /// Which parts of the histories are kept (the union of the scene's laws' ContactLaw::fields_used).
  /// A part not kept takes no memory and reads as zero; a part taken up again starts from zero.
  void keep(bool tangential_spring, bool normal_history);
  /// f(spring, normal), each a std::bool_constant: the parts kept, as constants for code that runs
  /// per contact. The *_kept functions below are valid only for the layout given.
  template <class F>
  decltype(auto) with_layout(F&& f) const {
    using Kept = std::true_type;
    using Not = std::false_type;
    if (keeps_spring_) return keeps_normal_ ? f(Kept{}, Kept{}) : f(Kept{}, Not{});
    return keeps_normal_ ? f(Not{}, Kept{}) : f(Not{}, Not{});
  }

  /// Empty blocks for a list of `candidates` candidates (each keeps its room).
  void reset(std::size_t candidates);
  std::size_t block_count() const { return blocks_.size(); }
  std::size_t block_of(std::size_t candidate) const { return candidate >> block_shift_; }

  /// Block b's touching candidates (indices into the whole list), in candidate order.
  std::span<const std::uint32_t> touching(std::size_t b) const { return blocks_[b].candidate; }
  /// Replaces block b's touching candidates by touching[0, count), in candidate order. Their
  /// histories are then to be set (set_history_kept, store); those of before are lost.
  void renew(std::size_t b, const std::uint32_t* touching, std::size_t count);
  /// The record of touching candidate u in its block (block_of(u)), if it touches. find and set
  /// throw std::out_of_range for a u beyond the blocks.
  std::optional<std::size_t> find(std::uint32_t u) const;
  /// Candidate u touches, with history h (a new record in candidate order, or h in its record).
  void set(std::uint32_t u, const ContactHistory& h);
  /// Gives block b room for what it holds and a little more, no more (after a rebuild refilled it).
  void settle(std::size_t b);

  /// The history of block b's record r (touching(b)[r]).
  ContactHistory history(std::size_t b, std::size_t r) const {
    return with_layout([&](auto spring, auto normal) {
      return history_kept<decltype(spring)::value, decltype(normal)::value>(b, r);
    });
  }
  template <bool Spring, bool Normal>
  ContactHistory history_kept(std::size_t b, std::size_t r) const {
    ContactHistory h;
    const double* v = blocks_[b].values.data() + r * record_values(Spring, Normal);
    if constexpr (Spring) h.tangential_displacement_m = Vec3(v[0], v[1], v[2]);
    if constexpr (Normal) {
      h.normal_force_N = v[Spring ? 3 : 0];
      h.overlap_m = v[Spring ? 4 : 1];
    }
    return h;
  }
  void set_history(std::size_t b, std::size_t r, const ContactHistory& h) {
    with_layout([&](auto spring, auto normal) {
      set_history_kept<decltype(spring)::value, decltype(normal)::value>(b, r, h);
    });
  }
  template <bool Spring, bool Normal>
  void set_history_kept(std::size_t b, std::size_t r, const ContactHistory& h) {
    double* v = blocks_[b].values.data() + r * record_values(Spring, Normal);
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
  /// Asks the cache for the first lines of block b's candidates (2) and histories (8): a block is a
  /// short stream, which the hardware prefetcher takes a few misses to follow (the reference
  /// mill's driver from S took 0.978 and 0.985 of the time on one and two threads with it).
  void prefetch_head(std::size_t b) const;
  /// set_history(b, records[k], batch.history(k)) for every k of records.
  void store(std::size_t b, const ContactColumns& batch, std::span<const std::uint32_t> records);

  /// Heap bytes held.
  std::size_t memory_bytes() const;

 private:
  static unsigned block_shift_for(std::size_t candidates) { return candidates >= 16 * 2048 ? 11 : 10; }
  /// Values per record: the spring's 3 (m), then the normal force (N) and the overlap (m).
  static constexpr std::size_t record_values(bool spring, bool normal) { return (spring ? 3 : 0) + (normal ? 2 : 0); }
  std::size_t values_per_record() const { return record_values(keeps_spring_, keeps_normal_); }
  struct Block {
    std::vector<std::uint32_t> candidate;
    std::vector<double> values;  ///< values_per_record() per record (touching candidate)
  };
  std::size_t checked_block_of(std::uint32_t u) const;
  /// Room for `count` records in b, kept (a block's contacts creep up and down between steps).
  void make_room(Block& b, std::size_t count);

  std::vector<Block> blocks_;
  unsigned block_shift_ = 10;  ///< log2 of the candidates per block
  bool keeps_spring_ = true, keeps_normal_ = true;
};

}  // namespace dem
