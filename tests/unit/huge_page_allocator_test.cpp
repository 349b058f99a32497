// The huge-page allocator (dem/core/huge_page_allocator.h): a buffer above the threshold starts
// on a 2 MiB boundary, is a mapping of its own that carries the kernel's huge-page advice (where
// the kernel has transparent huge pages), and holds what is written to it, as does a small one
// from operator new; a vector grows and shrinks through it with its contents intact.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "dem/core/huge_page_allocator.h"

using namespace dem;

namespace {
constexpr std::uintptr_t two_mib = std::uintptr_t{2} << 20;

// The VmFlags of the mapping of /proc/self/smaps that holds address, or "" when none does.
std::string vm_flags_of_mapping_at(std::uintptr_t address) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::istringstream fields(line);
    std::string first;
    fields >> first;
    if (const auto dash = first.find('-'); dash != std::string::npos && first.find(':') == std::string::npos) {
      const std::uintptr_t from = std::stoull(first.substr(0, dash), nullptr, 16);
      const std::uintptr_t to = std::stoull(first.substr(dash + 1), nullptr, 16);
      inside = from <= address && address < to;
    } else if (inside && first == "VmFlags:") {
      return line;
    }
  }
  return "";
}
}  // namespace

TEST_CASE("Huge-page allocator: a large buffer starts on a huge page and holds its values", "[core][allocator]") {
  const std::size_t n = huge_page_allocator_threshold_bytes / sizeof(std::uint64_t) + 12345;
  std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>> values(n);
  const auto address = reinterpret_cast<std::uintptr_t>(values.data());
#if defined(__linux__)
  CHECK(address % two_mib == 0);
  if (std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled")) {
    const std::string flags = vm_flags_of_mapping_at(address);
    INFO(flags);
    CHECK(flags.find(" hg") != std::string::npos);  // madvise(MADV_HUGEPAGE)
  }
#endif
  std::iota(values.begin(), values.end(), std::uint64_t{0});
  CHECK(std::accumulate(values.begin(), values.end(), std::uint64_t{0}) == n * (n - 1) / 2);
  CHECK(values.back() == n - 1);
}

TEST_CASE("Huge-page allocator: a vector keeps its contents across the threshold", "[core][allocator]") {
  struct alignas(16) Record {
    std::uint32_t id;
    double value;
  };
  std::vector<Record, HugePageAllocator<Record>> records;
  const std::size_t large = huge_page_allocator_threshold_bytes / sizeof(Record) + 1;
  for (std::size_t k = 0; k < large; ++k) records.push_back({static_cast<std::uint32_t>(k), 0.5 * double(k)});
  for (const Record& r : {records.front(), records[large / 2], records.back()}) CHECK(r.value == 0.5 * r.id);
  CHECK(reinterpret_cast<std::uintptr_t>(records.data()) % alignof(Record) == 0);
  // Back under the threshold: operator new's block, the same values.
  records.resize(1000);
  records.shrink_to_fit();
  CHECK(records.capacity() * sizeof(Record) < huge_page_allocator_threshold_bytes);
  CHECK(reinterpret_cast<std::uintptr_t>(records.data()) % alignof(Record) == 0);
  for (std::size_t k = 0; k < records.size(); ++k) REQUIRE(records[k].value == 0.5 * double(k));
  decltype(records)().swap(records);
  CHECK(records.capacity() == 0);
}
