# CiA 402 drive profile: state machine, controlword/statusword, modes of operation, unit conversion.
# Pure: no I/O.
file(GLOB legbench_cia402_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT legbench_cia402_sources)
  return()
endif()
add_library(legbench_cia402 STATIC ${legbench_cia402_sources})
target_include_directories(legbench_cia402 PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_cia402 PUBLIC legbench_canopen legbench_plant PRIVATE legbench_warnings)
