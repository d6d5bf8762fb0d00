# The command line and (later) the daemon. Configuration files (scenarios, parameter files) are read
# here, so that plant/ stays free of file formats.
file(GLOB legbench_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/config/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/run/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
# bench/config's libraries (config/CMakeLists.txt) and data_paths below are not part of it.
list(FILTER legbench_bench_sources EXCLUDE REGEX
     "/main\\.cpp$|/config/(data_paths|input_file|text_checks|yaml_location|drive_data|drive_data_units)\\.cpp$")

# Where the data files are, from the executable's own location (bench/config/data_paths.h): a
# library of its own because telemetry needs it too and sits below legbench_bench.
add_library(legbench_data_paths STATIC config/data_paths.cpp)
target_include_directories(legbench_data_paths PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_data_paths PRIVATE legbench_warnings)

add_subdirectory(config)

add_subdirectory(timing)

add_subdirectory(telemetry)

add_library(legbench_bench STATIC ${legbench_bench_sources})
target_include_directories(legbench_bench PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_bench PUBLIC legbench_plant legbench_drive_data legbench_can legbench_cia402 legbench_timing yaml-cpp spdlog::spdlog CLI11::CLI11
                      nlohmann_json::nlohmann_json legbench_telemetry PRIVATE legbench_warnings)
# `legbench emulate` runs the drive emulator (drivers/emulator).
target_link_libraries(legbench_bench PUBLIC legbench_emulator)
# `legbench run`: the CANopen master and the hip robot's clock (drivers/master, drivers/hip).
target_link_libraries(legbench_bench PUBLIC legbench_master legbench_hip)
# `legbench dashboard`: Boost.Beast (header-only) serves the page in dashboard/web (plain static
# files, nothing to build), found like every data file by legbench_data_paths.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(legbench_bench PRIVATE Boost::headers)
# `legbench serve`: its DDS topics (the generated types) and systemd's notify protocol (libsystemd).
find_package(CycloneDDS REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_link_libraries(legbench_bench PRIVATE legbench_idl CycloneDDS::ddsc PkgConfig::LIBSYSTEMD)
target_link_libraries(legbench_bench PUBLIC legbench_data_paths)
target_compile_definitions(legbench_bench PUBLIC LEGBENCH_VERSION="${PROJECT_VERSION}"
                           PRIVATE LEGBENCH_SIMBODY_VERSION="${Simbody_VERSION}")

add_executable(legbench_cli main.cpp)
set_target_properties(legbench_cli PROPERTIES OUTPUT_NAME legbench RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(legbench_cli PRIVATE legbench_bench legbench_warnings)

# The manual pages, build/man/legbench.1 and legbench-COMMAND[-SUBCOMMAND].1, written from the CLI's
# own --help by help2man (cmake/man_pages.cmake): the help text is the one source of the manual.
# Read one with `man -l build/man/legbench-run.1`; tests/docs/man_pages_test.cpp renders each.
find_program(HELP2MAN help2man)
if(HELP2MAN)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/man/legbench.1
                     COMMAND ${CMAKE_COMMAND} -DLEGBENCH=$<TARGET_FILE:legbench_cli> -DHELP2MAN=${HELP2MAN}
                             -DOUT=${PROJECT_BINARY_DIR}/man -DVERSION=${PROJECT_VERSION}
                             -P ${PROJECT_SOURCE_DIR}/cmake/man_pages.cmake
                     DEPENDS legbench_cli ${PROJECT_SOURCE_DIR}/cmake/man_pages.cmake
                     COMMENT "Writing the manual pages from legbench --help (help2man)" VERBATIM)
  add_custom_target(man ALL DEPENDS ${PROJECT_BINARY_DIR}/man/legbench.1)
else()
  message(WARNING "help2man not found: no manual pages are built (./legbench installs it)")
endif()
