#pragma once
// Room of the buffers that are refilled every step or rebuild, sized to what they held last time.
#include <cstddef>
#include <vector>

namespace dem {

/// The heap bytes a vector holds (its capacity, not its size).
template <class T, class Allocator>
std::size_t heap_bytes(const std::vector<T, Allocator>& v) {
  return v.capacity() * sizeof(T);
}

/// Whether a buffer with room for `capacity` elements must be reallocated to hold `wanted`: when it
/// has too little room, or over 1.25 times too much (a buffer that only grows keeps the slack of
/// a denser past; growth by push_back doubles).
inline bool needs_refit(std::size_t capacity, std::size_t wanted) {
  return capacity < wanted || 4 * capacity > 5 * wanted;
}

/// Gives v room for `wanted` elements, reallocating (and emptying it) only when needs_refit.
template <class T>
void fit_room(std::vector<T>& v, std::size_t wanted) {
  if (!needs_refit(v.capacity(), wanted)) return;
  std::vector<T>().swap(v);
  v.reserve(wanted);
}

/// Gives v room for n elements and 1/16 more, reallocating (and emptying it) only when
/// needs_refit(capacity, n): a list whose length creeps up by a few elements per rebuild would
/// otherwise be reallocated, and its new pages faulted in, every time (std::vector::assign and
/// reserve allocate exactly what they are asked for; the reference mill's history list, 67,000
/// pairs, cost 8-13 ms at each rebuild that reallocated it, longer than the pair search).
template <class T>
void fit_room_with_headroom(std::vector<T>& v, std::size_t n) {
  if (needs_refit(v.capacity(), n)) fit_room(v, n + n / 16);
}

/// v = n copies of value, in room fitted by fit_room_with_headroom.
template <class T>
void assign_with_room(std::vector<T>& v, std::size_t n, const T& value) {
  fit_room_with_headroom(v, n);
  v.assign(n, value);
}

}  // namespace dem
