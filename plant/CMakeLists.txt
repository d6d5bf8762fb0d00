# The leg model: kinematics, dynamics (Newton-Euler, Lagrange-Euler, Simbody), trajectories, drive data.
# Depends on Eigen and Simbody only.
file(GLOB legbench_plant_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_plant STATIC ${legbench_plant_sources})
target_include_directories(legbench_plant PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>)
target_link_libraries(legbench_plant PUBLIC Eigen3::Eigen legbench_simbody PRIVATE legbench_warnings)
