# dem_mill_bench: times Simulation::step() (or the whole `dem run` driver) on a scene file, from
# its own initial state or a saved one; tests/bench/liggghts_compare.py runs it beside LIGGGHTS.
add_executable(dem_mill_bench mill_bench.cpp machine_ceiling.cpp)
target_link_libraries(dem_mill_bench PRIVATE dem::io)
if(DEM_CORE_NEEDS_OPENMP)  # the machine-ceiling kernels run on as many threads as the step
  find_package(OpenMP COMPONENTS CXX REQUIRED)
  target_link_libraries(dem_mill_bench PRIVATE OpenMP::OpenMP_CXX)
endif()
if(DEM_NATIVE_ARCH AND DEM_COMPILER_HAS_MARCH_NATIVE)  # the same SIMD as dem::core's law loop
  set_source_files_properties(machine_ceiling.cpp PROPERTIES COMPILE_OPTIONS -march=native)
endif()
target_compile_options(dem_mill_bench PRIVATE -Wall -Wextra)

# The in-run speed-up mode: 41 steps (one untimed, then blocks of 10) are two pairs of blocks on
# 1 and 2 threads (the lattice's candidates are work enough for two); one thread is refused.
add_test(NAME mill_bench.speedup_blocks
         COMMAND dem_mill_bench ${PROJECT_SOURCE_DIR}/examples/stirred_mill.json --threads 2 --steps 41
                 --speedup-blocks 10)
set_tests_properties(mill_bench.speedup_blocks PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"threads\": 2,.*\"block_pairs\": 2, \"threads_used\": 2, \"speedup_median\": [0-9].*\"machine_compute_speedup_median\": [0-9].*\"machine_memory_speedup_median\": [0-9]")
add_test(NAME mill_bench.speedup_blocks_needs_threads
         COMMAND dem_mill_bench ${PROJECT_SOURCE_DIR}/examples/stirred_mill.json --threads 1 --steps 40
                 --speedup-blocks 10)
set_tests_properties(mill_bench.speedup_blocks_needs_threads PROPERTIES
                     PASS_REGULAR_EXPRESSION "--speedup-blocks and --contested-blocks need --threads T with T >= 2")
# The same pairs of blocks on 2 threads, the default contested fraction against --contested 0.
add_test(NAME mill_bench.contested_blocks
         COMMAND dem_mill_bench ${PROJECT_SOURCE_DIR}/examples/stirred_mill.json --threads 2 --steps 41
                 --contested-blocks 10 --contested 0)
set_tests_properties(mill_bench.contested_blocks PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"contested_fraction\": 0,.*\"contested_blocks\": 10, \"block_pairs\": 2, \"threads_used\": 2, \"default_contested_fraction\": [0-9.]+, \"contested_ratio_median\": [0-9].*\"machine_handoff_ns_median\": [0-9]")
# The same within the driver's loop: 42 steps are the untimed first, two pairs of blocks and the
# pass that ends the last block.
add_test(NAME mill_bench.contested_blocks_in_driver
         COMMAND dem_mill_bench ${PROJECT_SOURCE_DIR}/examples/stirred_mill.json --threads 2 --steps 42
                 --contested-blocks 10 --contested 0.5 --driver ${CMAKE_CURRENT_BINARY_DIR}/contested_blocks_in_driver)
set_tests_properties(mill_bench.contested_blocks_in_driver PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"steps\": 42,.*\"driver\": true,.*\"contested_fraction\": 0.5,.*\"contested_blocks\": 10, \"block_pairs\": 2, \"threads_used\": 2, .*\"contested_ratio_median\": [0-9]")
add_test(NAME mill_bench.contested_blocks_needs_fraction
         COMMAND dem_mill_bench ${PROJECT_SOURCE_DIR}/examples/stirred_mill.json --threads 2 --steps 40
                 --contested-blocks 10)
set_tests_properties(mill_bench.contested_blocks_needs_fraction PROPERTIES
                     PASS_REGULAR_EXPRESSION "--contested-blocks needs --contested F")
