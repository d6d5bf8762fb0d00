# The libFuzzer targets: one per parser. A project of its own because libFuzzer needs clang while the
# product builds with g++; the main build configures it into <build>/fuzz (tests/fuzz/fuzz_tests.cmake),
# `./legbench fuzz` runs it for longer. Only the sources a parser needs are compiled here, instrumented
# (coverage, ASan, UBSan): the whole product with sanitizers would cost minutes per CI run.
cmake_minimum_required(VERSION 3.25)
project(legbench_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

get_filename_component(LEGBENCH_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# Everything compiled here is instrumented; the fuzzer's main() is linked into the targets only.
set(sanitizers address,undefined)
# -O1 and line tables only: fast enough to fuzz, quick to compile, and stack traces name file and line.
add_compile_options(-fsanitize=fuzzer-no-link,${sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer
                    -O1 -gline-tables-only -Wall -Wextra -Wpedantic)
# <legbench/...> as in the main build (a link to the source tree); the root itself for "tests/...".
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/include)
file(CREATE_LINK ${LEGBENCH_ROOT} ${CMAKE_CURRENT_BINARY_DIR}/include/legbench SYMBOLIC)
include_directories(${CMAKE_CURRENT_BINARY_DIR}/include ${LEGBENCH_ROOT})

# The parsers' own sources, grouped as the product's libraries group them.
file(GLOB can_sources CONFIGURE_DEPENDS ${LEGBENCH_ROOT}/drivers/can/*.cpp)
file(GLOB canopen_sources CONFIGURE_DEPENDS ${LEGBENCH_ROOT}/drivers/canopen/*.cpp)
# Not parsers, and slow to compile: the sockets, the hub's engine, the master's bus-load model.
list(FILTER can_sources EXCLUDE REGEX "/(virtual_hub|virtual_bus|socketcan_bus|unix_seqpacket|readiness_wait|hub_control|bus_url|hub_faults)\\.cpp$")
list(FILTER canopen_sources EXCLUDE REGEX "/bus_load\\.cpp$")
add_library(fuzz_can STATIC ${can_sources} ${canopen_sources})
target_link_libraries(fuzz_can PUBLIC Threads::Threads)

# The YAML configuration readers and the plant code they check against (no Simbody: the readers
# build a LegModel and trajectories, never a simulation).
set(drive_data_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_drive_data.cpp)
file(READ ${LEGBENCH_ROOT}/plant/params/drives.yaml drive_yaml)
file(CONFIGURE OUTPUT ${drive_data_cpp} CONTENT
"// Generated from plant/params/drives.yaml by tests/fuzz/CMakeLists.txt. Do not edit.
namespace legbench::config { extern const char* const kEmbeddedDriveData; const char* const kEmbeddedDriveData = R\"legbench_yaml(@drive_yaml@)legbench_yaml\"; }
" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LEGBENCH_ROOT}/plant/params/drives.yaml)
file(GLOB config_sources CONFIGURE_DEPENDS ${LEGBENCH_ROOT}/bench/config/*.cpp)
set(plant_sources drive_parameters hip_trajectory joint_trajectory leg_model number_text trajectory)
list(TRANSFORM plant_sources PREPEND ${LEGBENCH_ROOT}/plant/)
list(TRANSFORM plant_sources APPEND .cpp)
add_library(fuzz_config STATIC ${config_sources} ${plant_sources} ${drive_data_cpp})
target_link_libraries(fuzz_config PUBLIC yaml-cpp Eigen3::Eigen)

# One executable per target: <name>_fuzz.cpp, the product sources it needs beyond the libraries above
# (SOURCES) and the libraries (LIBRARIES).
function(legbench_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 target "" "" "SOURCES;LIBRARIES")
  list(TRANSFORM target_SOURCES PREPEND ${LEGBENCH_ROOT}/)
  add_executable(${name}_fuzz ${name}_fuzz.cpp ${target_SOURCES})
  target_link_libraries(${name}_fuzz PRIVATE ${target_LIBRARIES})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,${sanitizers})
  set_target_properties(${name}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

legbench_fuzz_target(scenario_yaml LIBRARIES fuzz_config)
legbench_fuzz_target(bench_config LIBRARIES fuzz_config)
legbench_fuzz_target(plant_file LIBRARIES fuzz_config)
legbench_fuzz_target(drive_data LIBRARIES fuzz_config)
legbench_fuzz_target(candump_log LIBRARIES fuzz_can)
legbench_fuzz_target(can_packet LIBRARIES fuzz_can)
legbench_fuzz_target(hub_control LIBRARIES fuzz_can)
legbench_fuzz_target(fault_spec SOURCES drivers/emulator/fault_spec.cpp LIBRARIES fuzz_can Eigen3::Eigen)
legbench_fuzz_target(canopen_decoders LIBRARIES fuzz_can)
legbench_fuzz_target(sdo_server SOURCES drivers/emulator/object_store.cpp LIBRARIES fuzz_can)
legbench_fuzz_target(sdo_client LIBRARIES fuzz_can)
legbench_fuzz_target(dashboard_http SOURCES bench/dashboard/request_target.cpp bench/dashboard/http_request_parser.cpp
                      bench/dashboard/action_requests.cpp LIBRARIES Boost::headers nlohmann_json::nlohmann_json)
legbench_fuzz_target(dashboard_websocket SOURCES bench/dashboard/foxglove_protocol.cpp bench/dashboard/sample_json.cpp
                     LIBRARIES Boost::headers nlohmann_json::nlohmann_json)
# The version the server names in its serverInfo (the main build passes its own).
set(LEGBENCH_VERSION "0" CACHE STRING "The product version, as the main build defines it")
target_compile_definitions(dashboard_websocket_fuzz PRIVATE LEGBENCH_VERSION="${LEGBENCH_VERSION}")
