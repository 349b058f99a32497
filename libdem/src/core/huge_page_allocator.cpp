#include "dem/core/huge_page_allocator.h"

#include <cstdint>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace dem {

namespace {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;
std::size_t mapped_bytes(std::size_t bytes) { return (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes; }
#endif
}  // namespace

void* allocate_on_huge_pages(std::size_t bytes, std::size_t alignment) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= huge_page_allocator_threshold_bytes && alignment <= huge_page_bytes) {
    // One huge page more than needed, so that the buffer can start on a huge page's boundary;
    // the ends outside it are unmapped again.
    const std::size_t length = mapped_bytes(bytes);
    void* const mapped = mmap(nullptr, length + huge_page_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    auto* const first = static_cast<char*>(mapped);
    const auto address = reinterpret_cast<std::uintptr_t>(first);
    char* const start = first + ((huge_page_bytes - address % huge_page_bytes) % huge_page_bytes);
    if (start > first) munmap(first, static_cast<std::size_t>(start - first));
    if (char* const end = start + length; end < first + length + huge_page_bytes)
      munmap(end, static_cast<std::size_t>(first + length + huge_page_bytes - end));
    madvise(start, length, MADV_HUGEPAGE);  // advice: without huge pages the buffer is the same
    return start;
  }
#endif
  return ::operator new(bytes, std::align_val_t{alignment});
}

void deallocate_on_huge_pages(void* p, std::size_t bytes, std::size_t alignment) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= huge_page_allocator_threshold_bytes && alignment <= huge_page_bytes) {
    munmap(p, mapped_bytes(bytes));
    return;
  }
#endif
  ::operator delete(p, std::align_val_t{alignment});
}

}  // namespace dem
