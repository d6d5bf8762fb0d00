# The leg model: kinematics, dynamics (Newton-Euler, Lagrange-Euler, Simbody), trajectories, drive data.
# Depends on Eigen and Simbody only.
file(GLOB legbench_plant_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(legbench_plant STATIC ${legbench_plant_sources})
legbench_public_headers(legbench_plant plant)
target_compile_features(legbench_plant PUBLIC cxx_std_20)
target_link_libraries(legbench_plant PUBLIC Eigen3::Eigen legbench_simbody PRIVATE $<BUILD_INTERFACE:legbench_warnings>)
