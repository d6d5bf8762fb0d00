find_package(GTest REQUIRED)
include(GoogleTest)

# What the tests share (tests/support): the allocation counter (a replacement of the global
# operator new, pulled into an executable by the tests that use it), per-test directories, and
# running the built CLI.
add_library(legbench_test_support STATIC support/allocation_counter.cpp support/test_directory.cpp
                                         support/run_command.cpp support/background_process.cpp
                                         support/legbench_child.cpp)
target_include_directories(legbench_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legbench_test_support PUBLIC GTest::gtest PRIVATE legbench_warnings)
target_compile_definitions(legbench_test_support PUBLIC LEGBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LEGBENCH_CLI="$<TARGET_FILE:legbench_cli>")

# One test executable per folder; every *_test.cpp in it is part of it.
function(legbench_test_folder name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  add_dependencies(${name} legbench_cli)  # tests run the real binary
  target_link_libraries(${name} PRIVATE ${ARGN} legbench_test_support GTest::gtest_main legbench_warnings)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES TIMEOUT 300)
endfunction()

# The WebSocket/HTTP client of the dashboard's tests (Boost.Beast) and their raw TCP client (bytes
# no HTTP library sends): a library of its own, so that only those tests compile Beast.
find_package(Boost 1.74 REQUIRED)
add_library(legbench_web_test_support STATIC support/websocket_client.cpp support/headless_chromium.cpp
                                              support/raw_connection.cpp)
target_include_directories(legbench_web_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legbench_web_test_support PUBLIC Threads::Threads nlohmann_json::nlohmann_json PRIVATE Boost::headers
                      legbench_warnings)

legbench_test_folder(support_tests support)
legbench_test_folder(plant_tests plant legbench_plant)
legbench_test_folder(bench_tests bench legbench_bench)
legbench_test_folder(run_tests bench/run legbench_bench)
# The dashboard: its server, its feed and Foxglove over real WebSockets, and its page in headless Chromium.
legbench_test_folder(dashboard_tests bench/dashboard legbench_bench legbench_web_test_support nlohmann_json::nlohmann_json)
target_sources(dashboard_tests PRIVATE bench/dashboard/dashboard_page.cpp)  # the page in Chromium, shared by the browser tests
legbench_test_folder(timing_tests bench/timing legbench_timing)
# The bench as a service: `legbench serve`, `submit`, `status` as real processes.
legbench_test_folder(service_tests bench/service legbench_bench nlohmann_json::nlohmann_json)

# The real-time run of the daemon: alone on the machine (RUN_SERIAL), as a bench runs.
file(GLOB realtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/realtime/*_test.cpp)
add_executable(realtime_tests ${realtime_sources})
add_dependencies(realtime_tests legbench_cli)
target_link_libraries(realtime_tests PRIVATE legbench_test_support GTest::gtest_main nlohmann_json::nlohmann_json legbench_warnings)
gtest_discover_tests(realtime_tests DISCOVERY_MODE PRE_TEST WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
legbench_test_folder(can_tests drivers/can legbench_can)

# SocketCAN against a real kernel CAN stack (vcan0). Its own executable, not part of can_tests:
# it needs AF_CAN, which it gets in a throw-away VM (vcan-vm) where the host has none.
add_executable(socketcan_test drivers/can/socketcan_vcan_main.cpp)
target_link_libraries(socketcan_test PRIVATE legbench_can legbench_test_support GTest::gtest legbench_warnings)
# Beside the source tree only (../shared/tools), or on PATH: never a machine path.
find_program(VCAN_VM vcan-vm HINTS ${PROJECT_SOURCE_DIR}/../shared/tools)
if(VCAN_VM)
  add_test(NAME socketcan_vcan
           COMMAND ${VCAN_VM} --prefer-host --ifaces vcan0 --timeout 240 --
                   $<TARGET_FILE:socketcan_test> --gtest_brief=1)
  # CTest's timeout above vcan-vm's, so that vcan-vm times out first and says so.
  set_tests_properties(socketcan_vcan PROPERTIES TIMEOUT 300 LABELS socketcan)
else()
  message(WARNING "vcan-vm not found: the SocketCAN test runs only where vcan0 exists on the host")
  # Runs on the host when it has vcan0; otherwise prints "SKIPPED: no vcan and no vcan-vm".
  add_test(NAME socketcan_vcan COMMAND $<TARGET_FILE:socketcan_test> --skip-without-vcan --gtest_brief=1)
  set_tests_properties(socketcan_vcan PROPERTIES TIMEOUT 300 LABELS socketcan SKIP_RETURN_CODE 77)
endif()

legbench_test_folder(canopen_tests drivers/canopen legbench_canopen)
legbench_test_folder(cia402_tests drivers/cia402 legbench_cia402)
# The drive data (plant/params/drives.yaml, built in: config::default_drive_data()) and its drive units.
legbench_test_folder(drive_data_tests bench/config legbench_drive_data)
legbench_test_folder(emulator_tests drivers/emulator legbench_emulator legbench_drive_data)
# The master's tests include the integration with the drive emulator (master_emulator_test.cpp),
# hence the emulator and the drive data in the link.
legbench_test_folder(master_tests drivers/master legbench_master legbench_emulator legbench_drive_data)
legbench_test_folder(hip_tests drivers/hip legbench_hip)

legbench_test_folder(idl_tests idl legbench_idl)

# The documentation: the links of README.md and docs/, and the manual pages the build writes.
legbench_test_folder(docs_tests docs)
target_compile_definitions(docs_tests PRIVATE LEGBENCH_MAN_DIR="${PROJECT_BINARY_DIR}/man")
if(TARGET man)
  add_dependencies(docs_tests man)
else()
  target_compile_definitions(docs_tests PRIVATE LEGBENCH_NO_HELP2MAN=1)
endif()
# A subscriber legbench did not write (Cyclone's C API and the IDL's types only), in a process of its
# own, for the tests of what every DDS reader receives (tests/bench/dds_readers_test.cpp).
find_package(CycloneDDS REQUIRED)
add_executable(independent_dds_reader support/independent_dds_reader_main.cpp)
target_link_libraries(independent_dds_reader PRIVATE legbench_idl CycloneDDS::ddsc legbench_warnings)
foreach(tests bench_tests realtime_tests)
  add_dependencies(${tests} independent_dds_reader)
  target_compile_definitions(${tests} PRIVATE LEGBENCH_INDEPENDENT_DDS_READER="$<TARGET_FILE:independent_dds_reader>")
endforeach()

# A libFuzzer target per parser, built with clang (tests/fuzz).
include(fuzz/fuzz_tests.cmake)
legbench_test_folder(telemetry_tests bench/telemetry legbench_telemetry)

# DDS Security (docs/security.md): real certificates made by `legbench security init`, and each role's
# participant in a process of its own (secured_dds_peer: Cyclone keeps one set of permissions per
# domain and process).
add_executable(secured_dds_peer support/secured_dds_peer_main.cpp)
target_link_libraries(secured_dds_peer PRIVATE legbench_telemetry legbench_idl CycloneDDS::ddsc legbench_warnings)
legbench_test_folder(security_tests bench/security legbench_bench CycloneDDS::ddsc nlohmann_json::nlohmann_json)
add_dependencies(security_tests secured_dds_peer)
target_compile_definitions(security_tests PRIVATE LEGBENCH_SECURED_DDS_PEER="$<TARGET_FILE:secured_dds_peer>")

if(LEGBENCH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB benchmark_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*_benchmark.cpp)
  if(benchmark_sources)
    add_executable(legbench_benchmarks ${benchmark_sources})
    # Test headers are included as "tests/...", from the source tree.
    target_include_directories(legbench_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(legbench_benchmarks PRIVATE legbench_bench benchmark::benchmark_main legbench_warnings)
    target_include_directories(legbench_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})  # "tests/drivers/master/..."
  endif()
endif()


# A CiA 402 slave legbench did not write (tests/support/independent_cia402_slave.h): its own object
# dictionary, SDO server, NMT, PDOs and state machine on the CAN frame type and the hub's client only,
# in a process of its own, for the tests of the drive profiles (tests/bench/drive_profile_run_test.cpp,
# tests/bench/realtime/independent_slave_realtime_test.cpp).
add_executable(independent_cia402_slave support/independent_cia402_slave.cpp support/independent_cia402_slave_main.cpp)
target_include_directories(independent_cia402_slave PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(independent_cia402_slave PRIVATE legbench_can legbench_warnings)
foreach(tests bench_tests realtime_tests)
  add_dependencies(${tests} independent_cia402_slave)
  target_compile_definitions(${tests} PRIVATE LEGBENCH_INDEPENDENT_SLAVE="$<TARGET_FILE:independent_cia402_slave>")
endforeach()

# The install and the Debian package (docs/packaging.md): a staged `cmake --install` run from
# elsewhere, and the .deb built, unpacked, run and checked by lintian.
legbench_test_folder(packaging_tests packaging legbench_web_test_support legbench_plant legbench_drivers)
target_compile_definitions(packaging_tests PRIVATE LEGBENCH_CMAKE="${CMAKE_COMMAND}" LEGBENCH_CPACK="${CMAKE_CPACK_COMMAND}"
                           LEGBENCH_BUILD_DIR="${PROJECT_BINARY_DIR}" LEGBENCH_VERSION="${PROJECT_VERSION}")
if(TARGET man)
  add_dependencies(packaging_tests man)
endif()
