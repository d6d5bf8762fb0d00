# CAN frames, the Bus interface and its backends (SocketCAN, user-space virtual hub), candump logs.
file(GLOB legbench_can_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_can STATIC ${legbench_can_sources})
legbench_public_headers(legbench_can drivers/can)
target_compile_features(legbench_can PUBLIC cxx_std_20)
target_link_libraries(legbench_can PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:legbench_warnings>)
