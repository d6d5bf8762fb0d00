# CAN frames, the Bus interface and its backends (SocketCAN, user-space virtual hub), candump logs.
file(GLOB legbench_can_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT legbench_can_sources)
  return()
endif()
add_library(legbench_can STATIC ${legbench_can_sources})
target_include_directories(legbench_can PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_can PUBLIC Threads::Threads PRIVATE legbench_warnings)
