# C++ unit tests (GoogleTest, Debian's libgtest-dev) of the plugin's math with no LAMMPS
# dependency (the headers, the flow stress table), and the pytest suite that drives the host
# LAMMPS with the plugin; both run under CTest.
find_package(GTest REQUIRED)
file(GLOB TLSPH_GTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp)
if(TLSPH_GTESTS)
  add_executable(tlsph_unittests ${TLSPH_GTESTS}
    ${PROJECT_SOURCE_DIR}/src/PLUGIN_TLSPH/tlsph_flow_table.cpp)
  target_include_directories(tlsph_unittests PRIVATE ${PROJECT_SOURCE_DIR}/src/PLUGIN_TLSPH)
  target_link_libraries(tlsph_unittests PRIVATE GTest::gtest_main Eigen3::Eigen)
  if(TLSPH_SANITIZE)
    target_compile_options(tlsph_unittests PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(tlsph_unittests PRIVATE -fsanitize=address,undefined)
  endif()
  gtest_discover_tests(tlsph_unittests TEST_PREFIX "gtest.")
endif()

# one CTest entry per pytest file, run against this build's host
set(TLSPH_PYTHON "python3" CACHE FILEPATH "Python with pytest and numpy used by the test suite")
file(GLOB TLSPH_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(t ${TLSPH_PYTESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME pytest.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.sh ${TLSPH_PYTHON} ${t})
  set_tests_properties(pytest.${name} PROPERTIES
    ENVIRONMENT "TLSPH_HOST=${TLSPH_HOST};TLSPH_BUILD_DIR=${CMAKE_BINARY_DIR};TLSPH_ROOT=${PROJECT_SOURCE_DIR}"
    TIMEOUT 1200)
endforeach()

# STL reader, triangle geometry and die surface of fix tlsph/die (src/PLUGIN_TLSPH/tlsph_stl.cpp
# and tlsph_die_surface.cpp, no LAMMPS dependency): GoogleTest cases, and a bounded fuzz run of the reader under AddressSanitizer and
# UndefinedBehaviorSanitizer. fuzz/fuzz_stl.cpp is a libFuzzer target; g++ has no libFuzzer, so
# fuzz/fuzz_driver.cpp feeds it a reproducible stream of mutated STL inputs (for a libFuzzer
# build see the comment in fuzz_stl.cpp; clang: apt-get install clang).
set(TLSPH_STL_SOURCE ${PROJECT_SOURCE_DIR}/src/PLUGIN_TLSPH/tlsph_stl.cpp)
add_executable(tlsph_stl_unittests ${CMAKE_CURRENT_SOURCE_DIR}/stl/test_stl_geometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/stl/test_die_surface.cpp ${TLSPH_STL_SOURCE}
  ${PROJECT_SOURCE_DIR}/src/PLUGIN_TLSPH/tlsph_die_surface.cpp)
target_include_directories(tlsph_stl_unittests PRIVATE ${PROJECT_SOURCE_DIR}/src/PLUGIN_TLSPH)
target_link_libraries(tlsph_stl_unittests PRIVATE GTest::gtest_main Eigen3::Eigen)
gtest_discover_tests(tlsph_stl_unittests TEST_PREFIX "gtest.")

set(TLSPH_FUZZ_RUNS 200000 CACHE STRING "executions of the STL reader fuzz test")
add_executable(tlsph_fuzz_stl ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_stl.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_driver.cpp ${TLSPH_STL_SOURCE})
target_include_directories(tlsph_fuzz_stl PRIVATE ${PROJECT_SOURCE_DIR}/src/PLUGIN_TLSPH)
target_link_libraries(tlsph_fuzz_stl PRIVATE Eigen3::Eigen)
target_compile_options(tlsph_fuzz_stl PRIVATE -O1 -g -fsanitize=address,undefined
  -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(tlsph_fuzz_stl PRIVATE -fsanitize=address,undefined)
add_test(NAME fuzz.stl COMMAND tlsph_fuzz_stl ${TLSPH_FUZZ_RUNS})
set_tests_properties(fuzz.stl PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0" TIMEOUT 600)
