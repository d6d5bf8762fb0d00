# The hip-motion robot's scenario clock on the bus (hip_time_pdo.h). Pure: frames in and out.
file(GLOB legbench_hip_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_hip STATIC ${legbench_hip_sources})
target_include_directories(legbench_hip PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_hip PUBLIC legbench_canopen PRIVATE legbench_warnings)
