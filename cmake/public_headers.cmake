# legbench_public_headers(TARGET FOLDER): FOLDER's headers are TARGET's public headers, included as
# <legbench/FOLDER/name.h> both here (through the build's include/legbench, a link to the source
# tree) and against the install (include/legbench/FOLDER/, cmake/cmake_package.cmake).
function(legbench_public_headers target folder)
  file(GLOB headers CONFIGURE_DEPENDS ${LEGBENCH_INCLUDE_ROOT}/legbench/${folder}/*.h)
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS ${LEGBENCH_INCLUDE_ROOT} FILES ${headers})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${LEGBENCH_INCLUDE_ROOT}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()
