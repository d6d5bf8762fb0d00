# The CMake package of the install (docs/packaging.md): find_package(legbench CONFIG) gives
# legbench::plant (the leg model: kinematics, dynamics, trajectories, drive parameters) and
# legbench::drivers (CAN buses, CANopen, CiA 402, the master), static libraries with their headers
# under include/legbench/. All of it is the install component `dev`, the .deb legbench-dev.
include(CMakePackageConfigHelpers)
set(legbench_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/legbench)

# legbench::drivers: one name for the driver libraries a consumer links.
add_library(legbench_drivers INTERFACE)
target_link_libraries(legbench_drivers INTERFACE legbench_can legbench_canopen legbench_cia402 legbench_master)
# The same names in the build as against the install.
add_library(legbench::plant ALIAS legbench_plant)
add_library(legbench::drivers ALIAS legbench_drivers)

set(legbench_exported legbench_plant legbench_simbody legbench_can legbench_canopen legbench_cia402 legbench_master
                      legbench_drivers)
foreach(target IN LISTS legbench_exported)
  string(REGEX REPLACE "^legbench_" "" name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
endforeach()

install(TARGETS ${legbench_exported} EXPORT legbench-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT legbench-targets NAMESPACE legbench:: DESTINATION ${legbench_cmake_dir} COMPONENT dev)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/legbench-config.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/legbench-config.cmake INSTALL_DESTINATION ${legbench_cmake_dir})
# 0.x: a new minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/legbench-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/legbench-config.cmake ${PROJECT_BINARY_DIR}/cmake/legbench-config-version.cmake
        DESTINATION ${legbench_cmake_dir} COMPONENT dev)
