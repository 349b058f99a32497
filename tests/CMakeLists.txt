find_package(Catch2 2 REQUIRED)
include(Catch)

# Physics and library unit tests: dem::core only.
file(GLOB DEM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(dem_unit_tests ${DEM_UNIT_TESTS})
target_link_libraries(dem_unit_tests PRIVATE dem::core Catch2::Catch2)
target_include_directories(dem_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
catch_discover_tests(dem_unit_tests)

# Scene files, outputs and the driver: dem::io and the dem app.
if(TARGET dem_io)
  add_subdirectory(io)
endif()

# The installed CMake package, used from a separate project.
add_subdirectory(package)

# A sanitizer list the compiler cannot build with is refused at configure time, naming the option
# and its value (a configure of this source tree, which stops before any target). CMake wraps the
# message where the compiler's path makes it long, so any space may be a line break.
add_test(NAME build.bad_sanitize_list_refused
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${CMAKE_CURRENT_BINARY_DIR}/bad_sanitize -G ${CMAKE_GENERATOR}
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DDEM_SANITIZE=adress)
set_tests_properties(build.bad_sanitize_list_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "DEM_SANITIZE=adress: .*cannot[ \n]+build[ \n]+and[ \n]+link[ \n]+a[ \n]+program[ \n]+with[ \n]+-fsanitize=adress")

# ThreadSanitizer with GCC's OpenMP runtime, whose barriers it cannot see, is refused, naming the
# runtime in use and the remedy (libdem/CMakeLists.txt).
if(DEM_CORE_NEEDS_OPENMP AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME build.thread_sanitizer_with_libgomp_refused
    COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${CMAKE_CURRENT_BINARY_DIR}/thread_sanitize -G ${CMAKE_GENERATOR}
      -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DDEM_SANITIZE=thread)
  set_tests_properties(build.thread_sanitizer_with_libgomp_refused PROPERTIES
    PASS_REGULAR_EXPRESSION "DEM_SANITIZE=thread: ThreadSanitizer needs LLVM's OpenMP runtime.*'gomp;pthread'.*CXX=clang\\+\\+-14")
endif()
