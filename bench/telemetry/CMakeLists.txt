# Telemetry: the lock-free queue the loop fills (pure C++, no DDS) and the Cyclone DDS side that
# drains it (DdsPublisher) and reads it back (DdsRecorder), with the Cyclone config for loopback.
find_package(CycloneDDS REQUIRED)
file(GLOB legbench_telemetry_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

add_library(legbench_telemetry STATIC ${legbench_telemetry_sources})
target_include_directories(legbench_telemetry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legbench_telemetry PUBLIC Threads::Threads PRIVATE legbench_idl CycloneDDS::ddsc
                      legbench_warnings)

# The loopback config: found next to the executable (a copy beside `legbench` in <build>/bin), or
# in the source tree (for test executables elsewhere in the build). See cyclone_config.h.
set(loopback_config ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml)
configure_file(${loopback_config} ${PROJECT_BINARY_DIR}/bin/cyclonedds-loopback.xml COPYONLY)
target_compile_definitions(legbench_telemetry PRIVATE LEGBENCH_TELEMETRY_SOURCE_CONFIG="${loopback_config}")
