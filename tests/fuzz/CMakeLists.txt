# The scene reader under libFuzzer (DEM_BUILD_FUZZERS=ON, Clang; best with
# DEM_SANITIZE=address,undefined). docs/using-libdem.md, "Fuzzing the scene reader".
add_executable(scene_fuzz scene_fuzz.cpp)
target_link_libraries(scene_fuzz PRIVATE dem::io)
target_link_options(scene_fuzz PRIVATE -fsanitize=fuzzer)

# The seeds, each run once: the shipped scenes and studies, and the inputs of the fuzzer's
# findings (regressions/), must build or be refused cleanly.
file(GLOB DEM_FUZZ_SEEDS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.json
  ${PROJECT_SOURCE_DIR}/examples/studies/*.json ${PROJECT_SOURCE_DIR}/tests/bench/*.json
  ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*.json)
if(DEM_BUILD_TESTS)
  add_test(NAME fuzz.scene_seeds COMMAND scene_fuzz -rss_limit_mb=4096 ${DEM_FUZZ_SEEDS})
endif()
