# The CANopen master: one event loop over one can::Bus (NMT, SDO queue, heartbeat, EMCY, SYNC, cyclic
# PDOs), the CiA 402 drive control on top, and the clock its timers run on.
file(GLOB legbench_master_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT legbench_master_sources)
  return()
endif()
add_library(legbench_master STATIC ${legbench_master_sources})
target_include_directories(legbench_master PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_master PUBLIC legbench_cia402 legbench_canopen legbench_can PRIVATE legbench_warnings)
