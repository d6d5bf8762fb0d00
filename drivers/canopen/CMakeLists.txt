# CANopen (CiA 301) codecs: NMT, SYNC, EMCY, SDO, PDO records. Pure: frames and bytes in and out, no I/O.
file(GLOB legbench_canopen_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT legbench_canopen_sources)
  return()
endif()
add_library(legbench_canopen STATIC ${legbench_canopen_sources})
target_include_directories(legbench_canopen PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_canopen PUBLIC legbench_can PRIVATE legbench_warnings)
