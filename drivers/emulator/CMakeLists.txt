# Drive emulator physics: DC motor (electrical, thermal), drive train, the drive's cascaded loops, one
# axis, and three axes on the Simbody leg; the CANopen slave on top (object store, emulated drive, the
# emulator of three drives), fault specs, and the runner that puts it on a bus (the only part with I/O).
file(GLOB legbench_emulator_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_emulator STATIC ${legbench_emulator_sources})
target_include_directories(legbench_emulator PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_emulator PUBLIC legbench_cia402 legbench_canopen legbench_can legbench_hip legbench_plant Threads::Threads
                      PRIVATE legbench_warnings)
