#include "dem/neighbour/pair_history_blocks.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "dem/contact/contact_batch.h"
#include "dem/core/buffer_room.h"

namespace dem {

namespace {
// Room for count records and an eighth more: a block's contacts creep up and down from step to
// step, and a vector grown by insert or resize doubles.
std::size_t room_for(std::size_t count) { return count + count / 8 + 16; }
}  // namespace

void PairHistoryBlocks::keep(bool tangential_spring, bool normal_history) {
  if (tangential_spring == keeps_spring_ && normal_history == keeps_normal_) return;
  // Laid out again (rarely: when the scene's laws change): the parts kept on are copied.
  std::vector<std::vector<ContactHistory>> histories(blocks_.size());
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    for (std::size_t r = 0; r < blocks_[b].candidate.size(); ++r) histories[b].push_back(history(b, r));
  keeps_spring_ = tangential_spring;
  keeps_normal_ = normal_history;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    std::vector<double>(histories[b].size() * values_per_record()).swap(blocks_[b].values);
    for (std::size_t r = 0; r < histories[b].size(); ++r) set_history(b, r, histories[b][r]);
  }
}

void PairHistoryBlocks::reset(std::size_t candidates) {
  block_shift_ = block_shift_for(candidates);
  blocks_.resize((candidates + block_candidates() - 1) / block_candidates());
  for (Block& b : blocks_) {
    b.candidate.clear();
    b.values.clear();
  }
}

void PairHistoryBlocks::make_room(Block& b, std::size_t count) {
  if (b.candidate.capacity() >= count) return;
  b.candidate.reserve(room_for(count));
  b.values.reserve(room_for(count) * values_per_record());
}

void PairHistoryBlocks::renew(std::size_t b, const std::uint32_t* touching, std::size_t count) {
  Block& block = blocks_[b];
  make_room(block, count);
  block.candidate.assign(touching, touching + count);
  block.values.resize(count * values_per_record());
}

std::size_t PairHistoryBlocks::checked_block_of(std::uint32_t u) const {
  if (block_of(u) >= blocks_.size())
    throw std::out_of_range("PairHistoryBlocks: candidate " + std::to_string(u) + " is beyond the " +
                            std::to_string(blocks_.size()) + " blocks of the list");
  return block_of(u);
}

std::optional<std::size_t> PairHistoryBlocks::find(std::uint32_t u) const {
  const std::vector<std::uint32_t>& c = blocks_[checked_block_of(u)].candidate;
  const auto at = std::lower_bound(c.begin(), c.end(), u);
  if (at == c.end() || *at != u) return std::nullopt;
  return static_cast<std::size_t>(at - c.begin());
}

void PairHistoryBlocks::set(std::uint32_t u, const ContactHistory& h) {
  const std::size_t b = checked_block_of(u);
  Block& block = blocks_[b];
  const auto at = std::lower_bound(block.candidate.begin(), block.candidate.end(), u);
  const auto r = static_cast<std::size_t>(at - block.candidate.begin());
  if (at == block.candidate.end() || *at != u) {
    make_room(block, block.candidate.size() + 1);
    block.candidate.insert(block.candidate.begin() + r, u);
    block.values.insert(block.values.begin() + r * values_per_record(), values_per_record(), 0.0);
  }
  set_history(b, r, h);
}

void PairHistoryBlocks::settle(std::size_t b) {
  Block& block = blocks_[b];
  const std::size_t count = block.candidate.size();
  if (4 * block.candidate.capacity() <= 5 * room_for(count)) return;
  Block fitted;
  fitted.candidate.reserve(room_for(count));
  fitted.values.reserve(room_for(count) * values_per_record());
  fitted.candidate.assign(block.candidate.begin(), block.candidate.end());
  fitted.values.assign(block.values.begin(), block.values.end());
  block = std::move(fitted);
}

void PairHistoryBlocks::prefetch_head(std::size_t b) const {
  constexpr std::size_t line_bytes = 64, candidate_lines = 2, history_lines = 8;
  const Block& block = blocks_[b];
  // Within the arrays only: an address past an array's end, or off an empty one's null, is
  // undefined behaviour (Clang's UBSan caught the null offset).
  const auto* candidates = reinterpret_cast<const char*>(block.candidate.data());
  const auto* values = reinterpret_cast<const char*>(block.values.data());
  const std::size_t candidate_bytes = std::min(candidate_lines * line_bytes, block.candidate.size() * sizeof(std::uint32_t));
  const std::size_t value_bytes = std::min(history_lines * line_bytes, block.values.size() * sizeof(double));
  for (std::size_t at = 0; at < candidate_bytes; at += line_bytes) __builtin_prefetch(candidates + at);
  for (std::size_t at = 0; at < value_bytes; at += line_bytes) __builtin_prefetch(values + at, 1);
}

void PairHistoryBlocks::store(std::size_t b, const ContactColumns& batch, std::span<const std::uint32_t> records) {
  // One loop per layout, known to the compiler, not a test of the parts per contact: this runs
  // for every contact of every step.
  with_layout([&](auto spring, auto normal) {
    for (std::size_t k = 0; k < records.size(); ++k)
      set_history_kept<decltype(spring)::value, decltype(normal)::value>(b, records[k], batch.history(k));
  });
}

std::size_t PairHistoryBlocks::memory_bytes() const {
  std::size_t bytes = heap_bytes(blocks_);
  for (const Block& b : blocks_) bytes += heap_bytes(b.candidate) + heap_bytes(b.values);
  return bytes;
}

}  // namespace dem
