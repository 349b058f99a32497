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
bool on_huge_pages(std::size_t bytes, std::size_t alignment) {
  return bytes >= huge_page_allocator_threshold_bytes && alignment <= huge_page_bytes;
}
std::size_t mapped_bytes(std::size_t bytes) { return (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes; }
#endif
}  // namespace

void* allocate_on_huge_pages(std::size_t bytes, std::size_t alignment) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (on_huge_pages(bytes, alignment)) {
    // One huge page more than needed, so that the buffer can start on a huge page's boundary;
    // the parts before and after it are unmapped again.
    const std::size_t length = mapped_bytes(bytes);
    void* const mapped = mmap(nullptr, length + huge_page_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    char* const first = static_cast<char*>(mapped);
    const std::size_t head = (huge_page_bytes - reinterpret_cast<std::uintptr_t>(first) % huge_page_bytes) % huge_page_bytes;
    if (head > 0) munmap(first, head);
    munmap(first + head + length, huge_page_bytes - head);
    madvise(first + head, length, MADV_HUGEPAGE);  // advice: without huge pages the buffer is the same
    return first + head;
  }
#endif
  return ::operator new(bytes, std::align_val_t{alignment});
}

void deallocate_on_huge_pages(void* p, std::size_t bytes, std::size_t alignment) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (on_huge_pages(bytes, alignment)) {
    munmap(p, mapped_bytes(bytes));
    return;
  }
#endif
  ::operator delete(p, std::align_val_t{alignment});
}

}  // namespace dem
