# Google Benchmark kernels (added by the top CMakeLists when `benchmark` is found). Run in Release:
#   build/tests/bench/dem_bench --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
file(GLOB DEM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dem_bench ${DEM_BENCH_SOURCES})
target_link_libraries(dem_bench PRIVATE dem::core benchmark::benchmark_main)
target_compile_options(dem_bench PRIVATE -Wall -Wextra)
