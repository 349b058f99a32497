cmake_minimum_required(VERSION 3.25)
project(dem VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(DEM_BUILD_IO "Build dem::io (scene files; needs nlohmann-json and fmt)" ON)
option(DEM_BUILD_APPS "Build the dem driver app" ON)
option(DEM_BUILD_TESTS "Build the tests" ON)
option(DEM_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(DEM_USE_OPENMP "Run the step on several threads with OpenMP (when the compiler has it)" ON)
option(DEM_NATIVE_ARCH "Compile dem::core for the build machine's CPU (-march=native: the contact law's loop then uses its widest SIMD); OFF for a library that must run on other x86-64 CPUs" ON)

set(DEM_SANITIZE "" CACHE STRING "Build every target with these sanitizers, -fsanitize=<list> (e.g. address,undefined): a checking build, slower; empty for none")

if(DEM_SANITIZE)
  # Checked here, so that a misspelt list fails at configure time, naming the option and its value.
  include(CheckCXXSourceCompiles)
  string(MAKE_C_IDENTIFIER "DEM_COMPILER_HAS_SANITIZE_${DEM_SANITIZE}" has_sanitize)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=${DEM_SANITIZE}")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=${DEM_SANITIZE}")
  check_cxx_source_compiles("int main() { return 0; }" ${has_sanitize})
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT ${has_sanitize})
    message(FATAL_ERROR "DEM_SANITIZE=${DEM_SANITIZE}: ${CMAKE_CXX_COMPILER} cannot build and link a program with -fsanitize=${DEM_SANITIZE}")
  endif()
  # Every finding stops the program (UBSan would otherwise print and carry on, and the test pass).
  add_compile_options(-fsanitize=${DEM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${DEM_SANITIZE})
endif()

include(GNUInstallDirs)
add_subdirectory(libdem)
if(DEM_BUILD_IO AND DEM_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(DEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEM_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(tests/bench)
  endif()
  if(TARGET dem_io)
    add_subdirectory(tests/bench/mill)  # the mill benchmark needs only dem::io
  endif()
endif()
add_subdirectory(examples)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/demConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/demConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/demConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/demConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/demConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dem)
install(EXPORT demCoreTargets NAMESPACE dem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dem)
if(TARGET dem_io)
  install(EXPORT demIoTargets NAMESPACE dem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dem)
endif()
