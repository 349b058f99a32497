#pragma once
// An allocator for large scratch buffers that are allocated afresh each time they are used (the
// neighbour rebuild's history carry-over). From huge_page_allocator_threshold_bytes on, a buffer
// is mapped on its own, on a huge page's boundary, and the kernel is asked to back it with
// transparent huge pages (Linux, madvise(MADV_HUGEPAGE); in the kernel's "madvise" mode, this
// machine's, they come only on request): a buffer of tens of MB then costs a few dozen page faults
// instead of thousands. Smaller buffers,
// and other systems, get operator new. The pages are advice only: where the kernel has no huge
// page to give, the buffer works the same.
#include <cstddef>

namespace dem {

/// Buffers of at least this many bytes are mapped on huge pages. Below it glibc's malloc serves a
/// buffer freed and asked for again from its heap, with no page faults: its threshold for mapping
/// a block on its own rises to the largest block freed, up to 32 MiB (on a 64-bit system). There,
/// 4.8 MB on huge pages took a rebuild of 20,000 balls 1.1 times as long (docs/performance-history.md,
/// "Twenty-eighth session").
inline constexpr std::size_t huge_page_allocator_threshold_bytes = std::size_t{32} << 20;

void* allocate_on_huge_pages(std::size_t bytes, std::size_t alignment);
void deallocate_on_huge_pages(void* p, std::size_t bytes, std::size_t alignment) noexcept;

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_on_huge_pages(n * sizeof(T), alignof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { deallocate_on_huge_pages(p, n * sizeof(T), alignof(T)); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace dem
