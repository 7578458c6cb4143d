# C++ unit tests (GoogleTest, Debian's libgtest-dev) of the plugin's header-only math, and the
# pytest suite that drives the host LAMMPS with the plugin; both run under CTest.
find_package(GTest REQUIRED)
file(GLOB TLSPH_GTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp)
if(TLSPH_GTESTS)
  add_executable(tlsph_unittests ${TLSPH_GTESTS})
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
