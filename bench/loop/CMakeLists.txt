# The bench loop's clocks (real time and lockstep), its real-time set-up and its instrumentation
# (latency histograms, cycle statistics). Knows nothing of buses, drives or DDS.
file(GLOB legbench_loop_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_loop STATIC ${legbench_loop_sources})
target_include_directories(legbench_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legbench_loop PUBLIC Threads::Threads PRIVATE legbench_warnings)
