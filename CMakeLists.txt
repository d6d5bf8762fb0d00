cmake_minimum_required(VERSION 3.25)
project(legbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(LEGBENCH_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")
option(LEGBENCH_BENCHMARKS "Build the Google Benchmark targets (not run by ctest)" ON)

# Warnings apply to our own targets only (third-party headers are included as SYSTEM).
add_library(legbench_warnings INTERFACE)
target_compile_options(legbench_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(LEGBENCH_SANITIZE)
  add_compile_options(-fsanitize=${LEGBENCH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${LEGBENCH_SANITIZE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Simbody REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# Simbody's exported targets carry no include directory; give it one, as SYSTEM (against the install,
# legbench-config.cmake gives it the one find_dependency(Simbody) finds there).
add_library(legbench_simbody INTERFACE)
target_include_directories(legbench_simbody SYSTEM INTERFACE $<BUILD_INTERFACE:${Simbody_INCLUDE_DIR}>)
target_link_libraries(legbench_simbody INTERFACE ${Simbody_LIBRARIES})

# The project's headers are included as <legbench/plant/...>, <legbench/drivers/...>, as a project built
# against the install includes them: in the build, include/legbench is a link to the source tree.
set(LEGBENCH_INCLUDE_ROOT ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${LEGBENCH_INCLUDE_ROOT})
file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${LEGBENCH_INCLUDE_ROOT}/legbench SYMBOLIC)
include(GNUInstallDirs)
include(cmake/public_headers.cmake)

add_subdirectory(plant)
add_subdirectory(drivers)
add_subdirectory(idl)
add_subdirectory(bench)

# Installing (cmake --install) and the Debian package (./legbench package): docs/packaging.md.
include(cmake/install.cmake)
include(cmake/cmake_package.cmake)
include(cmake/package.cmake)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
