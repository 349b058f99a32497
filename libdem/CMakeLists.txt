find_package(Eigen3 3.3 REQUIRED NO_MODULE)

file(GLOB_RECURSE DEM_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER DEM_CORE_SOURCES EXCLUDE REGEX "/src/io/")

add_library(dem_core ${DEM_CORE_SOURCES})
add_library(dem::core ALIAS dem_core)
set_target_properties(dem_core PROPERTIES EXPORT_NAME core OUTPUT_NAME dem_core
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(dem_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dem_core PUBLIC Eigen3::Eigen)
target_compile_features(dem_core PUBLIC cxx_std_20)
target_compile_options(dem_core PRIVATE -Wall -Wextra)
# sqrt without the errno check, and floating-point operations that may be evaluated for SIMD lanes
# whose result is discarded (libdem never enables FP traps): both let the contact law's loop
# vectorise, with the same correctly rounded results.
target_compile_options(dem_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fno-trapping-math>)
# `#pragma omp simd` (sums in SIMD lanes) with or without the OpenMP runtime.
target_compile_options(dem_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd>)
if(DEM_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native DEM_COMPILER_HAS_MARCH_NATIVE)
  if(DEM_COMPILER_HAS_MARCH_NATIVE)
    # PRIVATE: code that links dem::core keeps its own flags (the public headers hold no type whose
    # layout depends on the SIMD width: Vec3 is 24 bytes, unaligned, either way).
    target_compile_options(dem_core PRIVATE -march=native -ffp-contract=off)
  endif()
endif()
if(DEM_USE_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    # PRIVATE: the headers need no OpenMP; a static dem_core still brings the runtime to the link.
    target_link_libraries(dem_core PRIVATE OpenMP::OpenMP_CXX)
  else()
    message(STATUS "OpenMP not found: dem::core runs the step on one thread")
  endif()
endif()
if(DEM_SANITIZE MATCHES "(^|,)thread(,|$)" AND DEM_USE_OPENMP AND OpenMP_CXX_FOUND)
  # ThreadSanitizer sees an OpenMP runtime's barriers only through LLVM's libomp and its Archer
  # tool, which libomp loads from its own folder; with GCC's libgomp it reads each barrier as races.
  if(OpenMP_omp_LIBRARY)
    get_filename_component(dem_omp_dir "${OpenMP_omp_LIBRARY}" DIRECTORY)
    find_library(DEM_ARCHER_LIBRARY archer HINTS "${dem_omp_dir}" NO_DEFAULT_PATH)
  endif()
  if(NOT DEM_ARCHER_LIBRARY)
    message(FATAL_ERROR "DEM_SANITIZE=${DEM_SANITIZE}: ThreadSanitizer needs LLVM's OpenMP runtime "
      "with its Archer tool (libarcher.so beside libomp.so), and ${CMAKE_CXX_COMPILER} uses "
      "'${OpenMP_CXX_LIB_NAMES}': configure with CXX=clang++-14 (Debian: clang-14 libomp-14-dev), "
      "or with -DDEM_USE_OPENMP=OFF")
  endif()
  message(STATUS "ThreadSanitizer with ${DEM_ARCHER_LIBRARY}: run the programs with "
    "TSAN_OPTIONS=ignore_noninstrumented_modules=1")
endif()
if(DEM_SANITIZE)
  # A sanitized static dem_core needs the sanitizers' runtime wherever it is linked, installed too.
  target_link_options(dem_core INTERFACE -fsanitize=${DEM_SANITIZE})
endif()
if(DEM_USE_OPENMP AND OpenMP_CXX_FOUND)
  set(DEM_CORE_NEEDS_OPENMP TRUE PARENT_SCOPE)
else()
  set(DEM_CORE_NEEDS_OPENMP FALSE PARENT_SCOPE)
endif()

# Separate export sets: dem::core can be imported without the io dependencies installed.
install(TARGETS dem_core EXPORT demCoreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/dem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN "io" EXCLUDE)

if(DEM_BUILD_IO)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(fmt REQUIRED)
  file(GLOB_RECURSE DEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp)
  add_library(dem_io ${DEM_IO_SOURCES})
  add_library(dem::io ALIAS dem_io)
  set_target_properties(dem_io PROPERTIES EXPORT_NAME io OUTPUT_NAME dem_io
    POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(dem_io PUBLIC dem_core nlohmann_json::nlohmann_json fmt::fmt)
  target_compile_options(dem_io PRIVATE -Wall -Wextra)
  install(TARGETS dem_io EXPORT demIoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/dem/io DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dem)
endif()
