# CiA 402 drive profile: state machine, controlword/statusword, modes of operation, unit conversion.
# Pure: no I/O.
file(GLOB legbench_cia402_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_cia402 STATIC ${legbench_cia402_sources})
legbench_public_headers(legbench_cia402 drivers/cia402)
target_compile_features(legbench_cia402 PUBLIC cxx_std_20)
target_link_libraries(legbench_cia402 PUBLIC legbench_canopen PRIVATE $<BUILD_INTERFACE:legbench_warnings>)
