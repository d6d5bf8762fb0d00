# CANopen (CiA 301) codecs: NMT, SYNC, EMCY, SDO, PDO records. Pure: frames and bytes in and out, no I/O.
file(GLOB legbench_canopen_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_canopen STATIC ${legbench_canopen_sources})
legbench_public_headers(legbench_canopen drivers/canopen)
target_compile_features(legbench_canopen PUBLIC cxx_std_20)
target_link_libraries(legbench_canopen PUBLIC legbench_can PRIVATE $<BUILD_INTERFACE:legbench_warnings>)
