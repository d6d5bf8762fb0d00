# The bench loop's clocks (real time and lockstep), its real-time set-up and its instrumentation
# (latency histograms, cycle statistics). Knows nothing of buses, drives or DDS.
file(GLOB legbench_timing_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_timing STATIC ${legbench_timing_sources})
target_include_directories(legbench_timing PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_timing PUBLIC Threads::Threads PRIVATE legbench_warnings)
