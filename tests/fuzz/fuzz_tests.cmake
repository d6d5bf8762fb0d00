# The fuzz targets in the test suite (included by tests/CMakeLists.txt). They need clang (libFuzzer)
# while the product builds with g++, so a fixture configures and builds tests/fuzz, a project of its
# own, into <build>/fuzz; then each target's bounded run is a test: its seed corpus and
# LEGBENCH_FUZZ_RUNS inputs with a fixed seed (deterministic), failing with the reproducer's path.
set(LEGBENCH_FUZZ_RUNS 10000 CACHE STRING "Inputs per fuzz target in the test suite's bounded run")
set(fuzz_script ${CMAKE_CURRENT_LIST_DIR}/fuzz.sh)
set(fuzz_build_dir ${PROJECT_BINARY_DIR}/fuzz)

set(fuzz_configure_args -DLEGBENCH_VERSION=${PROJECT_VERSION})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND fuzz_configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
add_test(NAME fuzz_build COMMAND ${fuzz_script} build ${fuzz_build_dir} ${fuzz_configure_args})
# It compiles on every core: ctest should start nothing else beside it.
set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP fuzz_targets TIMEOUT 900 LABELS fuzz PROCESSORS 2)

# One test per target: tests/fuzz/<name>_fuzz.cpp.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*_fuzz.cpp)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${name})
  add_test(NAME fuzz_${name}
           COMMAND ${fuzz_script} check ${fuzz_build_dir} ${name} ${PROJECT_BINARY_DIR}/fuzz-check ${LEGBENCH_FUZZ_RUNS})
  set_tests_properties(fuzz_${name} PROPERTIES FIXTURES_REQUIRED fuzz_targets TIMEOUT 300 LABELS fuzz)
endforeach()
