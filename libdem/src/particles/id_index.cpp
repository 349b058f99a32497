#include "dem/particles/id_index.h"

#include <stdexcept>
#include <string>

namespace dem {

namespace {
// An id joins the table when it is below this bound for a store of `count` ids: the table then
// holds at most about four entries per id, and growing it by doubling stays amortised O(1).
std::size_t table_bound(std::size_t count) { return 4 * count + 1024; }
}  // namespace

void IdIndex::insert(ParticleId id, std::uint32_t index) {
  const auto u = static_cast<std::size_t>(id);
  if (id >= 0 && u < table_bound(size_ + 1)) {
    if (u >= by_id_.size()) by_id_.resize(u + 1, none);
    by_id_[u] = index;
  } else {
    beyond_table_.emplace(id, index);
  }
  ++size_;
}

const std::uint32_t* IdIndex::table_slot(ParticleId id) const {
  const auto u = static_cast<std::size_t>(id);
  return id >= 0 && u < by_id_.size() && by_id_[u] != none ? &by_id_[u] : nullptr;
}

std::uint32_t IdIndex::at(ParticleId id) const {
  if (const std::uint32_t* s = table_slot(id)) return *s;
  const auto it = beyond_table_.find(id);
  if (it == beyond_table_.end()) throw std::out_of_range("no particle has id " + std::to_string(id));
  return it->second;
}

bool IdIndex::contains(ParticleId id) const { return table_slot(id) != nullptr || beyond_table_.count(id) != 0; }

void IdIndex::move(ParticleId id, std::uint32_t index) {
  if (table_slot(id)) by_id_[static_cast<std::size_t>(id)] = index;
  else beyond_table_.at(id) = index;
}

std::size_t IdIndex::memory_bytes() const {
  // The map: one node (key, value, next pointer, cached hash) per entry plus the bucket array.
  const std::size_t map_bytes = beyond_table_.size() * (sizeof(ParticleId) + sizeof(std::uint32_t) + 2 * sizeof(void*)) +
                                beyond_table_.bucket_count() * sizeof(void*);
  return by_id_.capacity() * sizeof(std::uint32_t) + map_bytes;
}

void IdIndex::shrink_to_fit() { by_id_.shrink_to_fit(); }

}  // namespace dem
