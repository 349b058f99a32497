#pragma once
// A loop over the parts of a sum (or of a search) that are fixed by the data, not by the threads:
// each part's result kept apart and the results combined in part order give the same outcome on
// any number of threads. The parts are handed out in contiguous runs, one per thread, so that a
// thread takes about the data its core worked on in the step's own loops.
#include <cstddef>

namespace dem {

/// Calls part(k) for k = 0 .. parts - 1, on `threads` threads when there are several (OpenMP).
template <class Part>
void for_each_part_on_threads(std::size_t parts, int threads, Part&& part) {
  if (threads > 1 && parts > 1) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(parts); ++k) part(static_cast<std::size_t>(k));
  } else {
    for (std::size_t k = 0; k < parts; ++k) part(k);
  }
}

}  // namespace dem
