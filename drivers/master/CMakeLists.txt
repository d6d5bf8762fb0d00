# The CANopen master: one event loop over one can::Bus (NMT, SDO queue, heartbeat, EMCY, SYNC, cyclic
# PDOs), the CiA 402 drive control on top, and the clock its timers run on.
file(GLOB legbench_master_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_master STATIC ${legbench_master_sources})
legbench_public_headers(legbench_master drivers/master)
target_compile_features(legbench_master PUBLIC cxx_std_20)
target_link_libraries(legbench_master PUBLIC legbench_cia402 legbench_canopen legbench_can PRIVATE $<BUILD_INTERFACE:legbench_warnings>)
