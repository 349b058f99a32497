# One step of the package test, run as cmake -P by tests/package/CMakeLists.txt:
#   STEP=install         install BUILD_DIR into WORK_DIR/prefix (fresh) and check what it holds
#   STEP=link_libdem     build examples/link_libdem against it with nlohmann-json and fmt hidden;
#                        its rebound speed must be restitution x impact speed within 1%
#   STEP=custom_contact  build examples/custom_contact on its own against it and run its program
#   STEP=clang           build and install dem::core from SOURCE_DIR with CLANG_COMPILER into
#                        WORK_DIR/clang, then link_libdem's build and check with it there
# Inputs: SOURCE_DIR BUILD_DIR WORK_DIR CONFIG GENERATOR MAKE_PROGRAM CXX_COMPILER HAS_IO
#         (CLANG_COMPILER for STEP=clang)
cmake_minimum_required(VERSION 3.25)
set(prefix "${WORK_DIR}/prefix")
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# Configures and builds the example project `name` against the prefix, in a fresh directory.
function(build_example name)
  set(dir "${WORK_DIR}/${name}")
  file(REMOVE_RECURSE "${dir}")
  run("${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/${name}" -B "${dir}" -G "${GENERATOR}"
    "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_BUILD_TYPE=${CONFIG}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${ARGN})
  file(STRINGS "${dir}/CMakeCache.txt" dem_dir REGEX "^dem_DIR:")
  string(FIND "${dem_dir}" "=${prefix}/" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name} found libdem elsewhere than ${prefix}: ${dem_dir}")
  endif()
  run("${CMAKE_COMMAND}" --build "${dir}" ${config_args} -j 2)
endfunction()

function(example_program name program)
  foreach(candidate "${WORK_DIR}/${name}/${program}" "${WORK_DIR}/${name}/${CONFIG}/${program}")
    if(EXISTS "${candidate}")
      set(program_path "${candidate}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "no ${program} built in ${WORK_DIR}/${name}")
endfunction()

# "1.598765" -> 1598765 (a decimal printed with 6 digits after the point, as micro-units).
function(to_micro value out)
  if(NOT value MATCHES "^([0-9]+)\\.([0-9][0-9][0-9][0-9][0-9][0-9])$")
    message(FATAL_ERROR "expected a number with 6 decimals, got '${value}'")
  endif()
  math(EXPR micro "${CMAKE_MATCH_1} * 1000000 + 1${CMAKE_MATCH_2} - 1000000")
  set(${out} ${micro} PARENT_SCOPE)
endfunction()

function(printed key out)
  if(NOT run_output MATCHES "${key} ([0-9.]+)")
    message(FATAL_ERROR "no '${key}' in the output:\n${run_output}")
  endif()
  to_micro(${CMAKE_MATCH_1} micro)
  set(${out} ${micro} PARENT_SCOPE)
endfunction()

# Builds examples/link_libdem against the prefix, with nlohmann-json and fmt hidden, and runs it:
# its rebound speed must be restitution x impact speed within 1%.
function(link_libdem_rebounds)
  build_example(link_libdem -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON -DCMAKE_DISABLE_FIND_PACKAGE_fmt=ON)
  example_program(link_libdem two_ball_impact)
  run("${program_path}")
  message(STATUS "${run_output}")
  printed(impact_speed_m_per_s impact)
  printed(restitution restitution)
  printed(rebound_speed_m_per_s rebound)
  math(EXPR expected "${restitution} * ${impact} / 1000000")
  math(EXPR error "${rebound} - ${expected}")
  if(error LESS 0)
    math(EXPR error "-${error}")
  endif()
  math(EXPR tolerance "${expected} / 100")
  if(expected LESS_EQUAL 0 OR error GREATER tolerance)
    message(FATAL_ERROR "rebound speed ${rebound} um/s is not restitution x impact speed = ${expected} um/s within 1%")
  endif()
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE "${prefix}")
  run("${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}" ${config_args})
  # dem::core's headers must not pull in the io dependencies.
  file(GLOB_RECURSE headers "${prefix}/include/dem/*.h")
  list(FILTER headers EXCLUDE REGEX "/include/dem/io/")
  if(NOT headers)
    message(FATAL_ERROR "no headers installed under ${prefix}/include/dem")
  endif()
  foreach(header ${headers})
    file(STRINGS "${header}" bad REGEX "#include [<\"](nlohmann|fmt)/")
    if(bad)
      message(FATAL_ERROR "${header} includes an io dependency: ${bad}")
    endif()
  endforeach()
  file(GLOB_RECURSE io_targets "${prefix}/*/demIoTargets.cmake")
  set(io_headers_dir "${prefix}/include/dem/io")
  if(HAS_IO AND (NOT io_targets OR NOT IS_DIRECTORY "${io_headers_dir}"))
    message(FATAL_ERROR "the build has dem::io but the install lacks its targets or headers")
  elseif(NOT HAS_IO AND (io_targets OR EXISTS "${io_headers_dir}"))
    message(FATAL_ERROR "a core-only build installed io files: ${io_targets} ${io_headers_dir}")
  endif()
  message(STATUS "installed into ${prefix} (io: ${HAS_IO})")

elseif(STEP STREQUAL "link_libdem")
  link_libdem_rebounds()

elseif(STEP STREQUAL "clang")
  # Its own work dir and prefix, so that it may run beside the other steps.
  set(WORK_DIR "${WORK_DIR}/clang")
  set(prefix "${WORK_DIR}/prefix")
  set(CXX_COMPILER "${CLANG_COMPILER}")
  set(dir "${WORK_DIR}/build")
  file(REMOVE_RECURSE "${WORK_DIR}")
  run("${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${dir}" -G "${GENERATOR}"
    "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_BUILD_TYPE=${CONFIG}"
    -DDEM_BUILD_IO=OFF -DDEM_BUILD_APPS=OFF -DDEM_BUILD_TESTS=OFF -DDEM_BUILD_BENCHMARKS=OFF)
  run("${CMAKE_COMMAND}" --build "${dir}" ${config_args} -j 2)
  run("${CMAKE_COMMAND}" --install "${dir}" --prefix "${prefix}" ${config_args})
  link_libdem_rebounds()

elseif(STEP STREQUAL "custom_contact")
  # Its Catch2 tests run in the main build; here only the stand-alone build and the program.
  build_example(custom_contact -DBUILD_TESTING=OFF)
  example_program(custom_contact custom_contact_impact)
  run("${program_path}")
  message(STATUS "${run_output}")
  if(NOT run_output MATCHES "\n0\\.02 +[0-9.]+ +stuck")
    message(FATAL_ERROR "custom_contact_impact: the 0.02 m/s particle should stick to the wall")
  endif()

else()
  message(FATAL_ERROR "unknown STEP '${STEP}'")
endif()
