// The pairs' histories by blocks of candidates (dem/neighbour/pair_history_blocks.h): each block
// keeps its touching candidates in candidate order with their histories, whatever order they are
// set in; a renewed block holds the new list, and stored histories land on the records named;
// only the kept parts take memory (the others read as zero); a block refilled with fewer records
// gives its room back; a candidate beyond the blocks is refused.
#include <catch2/catch.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include "dem/contact/contact_batch.h"
#include "dem/neighbour/pair_history_blocks.h"

using namespace dem;

namespace {
constexpr std::uint32_t block = 1024;  // the blocks of a short list (block_candidates_for)

/// A history whose every value names the candidate it belongs to.
ContactHistory tagged(std::uint32_t u) {
  ContactHistory h;
  h.tangential_displacement_m = Vec3(1e-6 * u, 2e-6 * u, 3e-6 * u);
  h.normal_force_N = 0.5 * u;
  h.overlap_m = 1e-9 * u;
  return h;
}

void check_tagged(const ContactHistory& h, std::uint32_t u, bool spring = true, bool normal = true) {
  const ContactHistory e = tagged(u);
  CHECK(h.tangential_displacement_m == (spring ? e.tangential_displacement_m : Vec3::Zero()));
  CHECK(h.normal_force_N == (normal ? e.normal_force_N : 0.0));
  CHECK(h.overlap_m == (normal ? e.overlap_m : 0.0));
}
}  // namespace

TEST_CASE("Pair histories keep each block's touching candidates in order", "[neighbour][history]") {
  PairHistoryBlocks h;
  h.reset(2 * block + 10);
  REQUIRE(h.block_candidates() == block);
  REQUIRE(h.block_count() == 3);
  const std::vector<std::uint32_t> set_order = {7, 3, block + 5, 900, 2 * block + 9, 3, block + 1};
  for (const std::uint32_t u : set_order) h.set(u, tagged(u));
  CHECK(std::vector<std::uint32_t>(h.touching(0).begin(), h.touching(0).end()) == std::vector<std::uint32_t>{3, 7, 900});
  CHECK(std::vector<std::uint32_t>(h.touching(1).begin(), h.touching(1).end()) ==
        std::vector<std::uint32_t>{block + 1, block + 5});
  CHECK(h.touching(2).size() == 1);
  for (const std::uint32_t u : set_order) {
    const auto record = h.find(u);
    REQUIRE(record);
    CHECK(h.touching(h.block_of(u))[*record] == u);
    check_tagged(h.history(h.block_of(u), *record), u);
  }
  CHECK_FALSE(h.find(4));
  CHECK_FALSE(h.find(2 * block));
  CHECK_THROWS_AS(h.find(3 * block), std::out_of_range);
  CHECK_THROWS_AS(h.set(3 * block, tagged(0)), std::out_of_range);
  h.reset(2 * block + 10);
  CHECK(h.touching(0).empty());
  CHECK_FALSE(h.find(3));
}

TEST_CASE("A list of 16 blocks of 2,048 candidates or more takes blocks of 2,048, a shorter one of 1,024",
          "[neighbour][history]") {
  CHECK(PairHistoryBlocks::block_candidates_for(0) == 1024);
  CHECK(PairHistoryBlocks::block_candidates_for(32767) == 1024);
  CHECK(PairHistoryBlocks::block_candidates_for(32768) == 2048);
  PairHistoryBlocks h;
  h.reset(32767);
  CHECK(h.block_candidates() == 1024);
  CHECK(h.block_count() == 32);
  h.reset(100000);
  REQUIRE(h.block_candidates() == 2048);
  CHECK(h.block_count() == 49);  // 48 whole blocks and one of 1,696
  h.set(2 * 2048 + 7, tagged(7));
  h.set(2047, tagged(1));
  CHECK(h.block_of(2047) == 0);
  CHECK(h.block_of(2 * 2048 + 7) == 2);
  CHECK(std::vector<std::uint32_t>(h.touching(2).begin(), h.touching(2).end()) == std::vector<std::uint32_t>{2 * 2048 + 7});
  CHECK(h.touching(0).size() == 1);
  CHECK(h.touching(1).empty());
  CHECK_THROWS_AS(h.find(49 * 2048), std::out_of_range);
  // Shorter again: blocks of 1,024, empty.
  h.reset(5000);
  CHECK(h.block_candidates() == 1024);
  CHECK(h.block_count() == 5);
  CHECK_FALSE(h.find(2 * 2048 + 7));
}

TEST_CASE("A renewed block stores the batch's histories on the records named", "[neighbour][history]") {
  PairHistoryBlocks h;
  h.reset(block);
  for (const std::uint32_t u : {2u, 4u, 6u}) h.set(u, tagged(u));
  const std::vector<std::uint32_t> now = {4, 5, 8, 10};
  h.renew(0, now.data(), now.size());
  // A batch whose contacts are records 3 and 1 of the block, in that order.
  ContactBatch batch;
  batch.append(ContactKinematics{}, tagged(10));
  batch.append(ContactKinematics{}, tagged(5));
  const std::vector<std::uint32_t> records = {3, 1};
  h.store(0, batch.columns(), records);
  CHECK(std::vector<std::uint32_t>(h.touching(0).begin(), h.touching(0).end()) == now);
  check_tagged(h.history(0, 3), 10);
  check_tagged(h.history(0, 1), 5);
  CHECK(h.find(8) == std::optional<std::size_t>{2});
  CHECK_FALSE(h.find(2));
}

TEST_CASE("Pair histories keep only the parts asked for", "[neighbour][history]") {
  PairHistoryBlocks full, part;
  full.reset(block);
  part.reset(block);
  part.keep(false, true);
  for (std::uint32_t u = 0; u < 100; ++u) {
    full.set(u, tagged(u));
    part.set(u, tagged(u));
  }
  for (std::uint32_t u = 0; u < 100; ++u) check_tagged(part.history(0, u), u, false, true);
  // 24 B per record for the spring, over the block's room (100 records, an eighth more and 16).
  CHECK(full.memory_bytes() - part.memory_bytes() >= 24 * 100);
  CHECK(full.memory_bytes() - part.memory_bytes() <= 24 * (100 + 100 / 8 + 16));
  // Taken up again, the spring starts from zero and the normal parts keep their values.
  part.keep(true, true);
  for (std::uint32_t u = 0; u < 100; ++u) check_tagged(part.history(0, u), u, false, true);
  full.keep(true, false);
  for (std::uint32_t u = 0; u < 100; ++u) check_tagged(full.history(0, u), u, true, false);
}

TEST_CASE("A block refilled with fewer records gives its room back", "[neighbour][history]") {
  PairHistoryBlocks h;
  h.reset(block);
  for (std::uint32_t u = 0; u < block; ++u) h.set(u, tagged(u));
  const std::size_t crowded = h.memory_bytes();
  std::vector<std::uint32_t> few(10);
  for (std::size_t k = 0; k < few.size(); ++k) few[k] = static_cast<std::uint32_t>(100 * k);
  h.reset(block);
  h.renew(0, few.data(), few.size());
  for (std::size_t r = 0; r < few.size(); ++r) h.set_history(0, r, tagged(few[r]));
  CHECK(h.memory_bytes() == crowded);  // renew keeps the room
  h.settle(0);
  CHECK(h.memory_bytes() < crowded / 10);
  for (std::size_t r = 0; r < few.size(); ++r) check_tagged(h.history(0, r), few[r]);
}
