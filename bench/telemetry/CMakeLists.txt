# Telemetry: the lock-free queue the loop fills (pure C++, no DDS) and the Cyclone DDS side that
# drains it (DdsPublisher) and reads it back (DdsRecorder), with the Cyclone config for loopback.
find_package(CycloneDDS REQUIRED)
file(GLOB legbench_telemetry_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

add_library(legbench_telemetry STATIC ${legbench_telemetry_sources})
target_include_directories(legbench_telemetry PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_telemetry PUBLIC Threads::Threads PRIVATE legbench_idl CycloneDDS::ddsc
                      legbench_warnings)

# The loopback config (cyclonedds-loopback.xml) is found at run time from the executable's location
# (bench/config/data_paths.h): share/legbench of an installed tree, or this folder of the source tree.
target_link_libraries(legbench_telemetry PRIVATE legbench_data_paths)
