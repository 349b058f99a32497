#pragma once
// The dense index of each stable particle id. Ids are usually 0 .. n-1 (the store hands them out
// in turn, and state files keep them): those sit in a table by id, 4 B a particle and one load to
// find, where a hash map took about 36 B and a hash and a probe (the blades' balls are looked up
// every step). Ids far above the count (a user's own numbering) go to a hash map instead, so that
// the table never grows past a few entries per particle.
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace dem {

using ParticleId = std::int64_t;

class IdIndex {
 public:
  /// Records id -> index for an id not yet present (ids are >= 0).
  void insert(ParticleId id, std::uint32_t index);
  /// Moves a present id to another index (a reorder); throws std::out_of_range for an unknown one.
  void move(ParticleId id, std::uint32_t index);
  /// Index of a present id; throws std::out_of_range for an unknown one.
  std::uint32_t at(ParticleId id) const;
  bool contains(ParticleId id) const;
  std::size_t size() const { return size_; }
  /// Heap bytes: the table, and the hash map's nodes and buckets.
  std::size_t memory_bytes() const;
  void shrink_to_fit();

 private:
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  /// The table's entry of a present id, or nullptr (absent, or in the hash map).
  const std::uint32_t* table_slot(ParticleId id) const;

  std::vector<std::uint32_t> by_id_;  ///< by_id_[id]: the index, or none
  std::unordered_map<ParticleId, std::uint32_t> beyond_table_;
  std::size_t size_ = 0;
};

}  // namespace dem
