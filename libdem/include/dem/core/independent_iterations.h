#pragma once
// DEM_INDEPENDENT_ITERATIONS before a loop says that its iterations read and write disjoint
// elements, so the compiler may vectorise it without run-time alias checks between its arrays.
#if defined(__clang__)
#define DEM_INDEPENDENT_ITERATIONS _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define DEM_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#else
#define DEM_INDEPENDENT_ITERATIONS
#endif
