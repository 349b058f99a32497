# The installed CMake package, used from separate projects: this build tree is installed into a
# temporary prefix under the build dir, then examples/link_libdem (dem::core only, with
# nlohmann-json and fmt hidden from find_package) and examples/custom_contact are built on their
# own against it. Needs the tree built first, as every test does. Label: package.
set(DEM_PACKAGE_TEST_ARGS
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
  -DCONFIG=$<CONFIG> -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
  -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DHAS_IO=$<TARGET_EXISTS:dem_io>)
foreach(step install link_libdem custom_contact)
  add_test(NAME package.${step}
    COMMAND ${CMAKE_COMMAND} ${DEM_PACKAGE_TEST_ARGS} -DSTEP=${step} -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
endforeach()
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP dem_install)
set_tests_properties(package.link_libdem package.custom_contact PROPERTIES FIXTURES_REQUIRED dem_install)
set_tests_properties(package.install package.link_libdem package.custom_contact PROPERTIES LABELS package TIMEOUT 600)

# The same library built by Clang, when the machine has it (with GCC as the main compiler), linked
# by link_libdem built by Clang: compilers differ in what they instantiate and accept.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  find_program(DEM_CLANG_COMPILER NAMES clang++ clang++-19 clang++-16 clang++-15 clang++-14
    DOC "Clang for the package.clang test (not found: the test is not registered)")
endif()
if(DEM_CLANG_COMPILER)
  add_test(NAME package.clang
    COMMAND ${CMAKE_COMMAND} ${DEM_PACKAGE_TEST_ARGS} -DCLANG_COMPILER=${DEM_CLANG_COMPILER} -DSTEP=clang
      -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
  set_tests_properties(package.clang PROPERTIES LABELS package TIMEOUT 600)
elseif(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(STATUS "No clang++ found: the test package.clang is not registered")
endif()
