# What reads input files (a file's text, YAML nodes with line and column in errors, text checks), and
# the drive data on it: plant/params/drives.yaml into plant::DriveParameters, the file built into the
# binary, and the CiA 402 drive units from it. Libraries of their own, so that the driver and emulator
# tests link the drive data and not the whole bench. The other readers (scenarios, bench files) are
# part of legbench_bench (bench/CMakeLists.txt).
add_library(legbench_config_input STATIC input_file.cpp text_checks.cpp yaml_location.cpp)
target_include_directories(legbench_config_input PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_config_input PUBLIC yaml-cpp PRIVATE legbench_warnings)

# The drive data file is compiled in, so the CLI works from any directory.
set(drive_data_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_drive_data.cpp)
file(READ ${PROJECT_SOURCE_DIR}/plant/params/drives.yaml drive_yaml)
file(CONFIGURE OUTPUT ${drive_data_cpp} CONTENT
"// Generated from plant/params/drives.yaml by bench/config/CMakeLists.txt. Do not edit.
namespace legbench::config { extern const char* const kEmbeddedDriveData; const char* const kEmbeddedDriveData = R\"legbench_yaml(@drive_yaml@)legbench_yaml\"; }
" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plant/params/drives.yaml)

add_library(legbench_drive_data STATIC drive_data.cpp drive_data_units.cpp ${drive_data_cpp})
target_include_directories(legbench_drive_data PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_drive_data PUBLIC legbench_plant legbench_cia402 legbench_config_input
                      PRIVATE legbench_warnings)
