# dem_mill_bench: times Simulation::step() (or the whole `dem run` driver) on a scene file, from
# its own initial state or a saved one; tests/bench/liggghts_compare.py runs it beside LIGGGHTS.
add_executable(dem_mill_bench mill_bench.cpp)
target_link_libraries(dem_mill_bench PRIVATE dem::io)
target_compile_options(dem_mill_bench PRIVATE -Wall -Wextra)
