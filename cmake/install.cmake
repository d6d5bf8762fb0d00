# What `cmake --install` puts where (docs/packaging.md): the binary in bin/, its data in
# share/legbench/ (found at run time from the binary's own location, bench/config/data_paths.h), the
# systemd unit and its helper, the manual pages and the documentation. The installed names in
# share/legbench/ are those data_paths.cpp maps back to the source tree.
include(GNUInstallDirs)

# Everything here is the component `runtime`, the .deb legbench; the CMake package's libraries, headers
# and config files are `dev`, legbench-dev (cmake/cmake_package.cmake, cmake/package.cmake).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)

set(LEGBENCH_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
    "Where the systemd unit goes, relative to the install prefix")
set(legbench_share ${CMAKE_INSTALL_DATADIR}/legbench)

install(TARGETS legbench_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/bench/dashboard/web/ DESTINATION ${legbench_share}/web)
install(FILES ${PROJECT_SOURCE_DIR}/bench/telemetry/cyclonedds-loopback.xml
              ${PROJECT_SOURCE_DIR}/plant/params/drives.yaml
              ${PROJECT_SOURCE_DIR}/bench/config/bench.example.yaml
        DESTINATION ${legbench_share})
# The scenarios only: the generators (Python) that wrote them are for developers.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${legbench_share}/scenarios
        FILES_MATCHING PATTERN "*.yaml" PATTERN generators EXCLUDE)

# The unit names the package's paths (/usr/bin/legbench, /usr/lib/legbench/check-can-up); an install
# elsewhere gets them rewritten to its prefix at install time (the prefix of `cmake --install
# --prefix`, or /usr under CPack), so the installed unit always starts the binary beside it.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/bench/systemd/check-can-up DESTINATION lib/legbench)
foreach(unit_name legbench-bench.service legbench-serve.service)
  install(CODE "
    set(prefix \"\${CMAKE_INSTALL_PREFIX}\")
    file(READ \"${PROJECT_SOURCE_DIR}/bench/systemd/${unit_name}\" unit)
    if(NOT prefix STREQUAL \"/usr\")
      foreach(path bin/legbench lib/legbench/ share/doc/legbench/ share/legbench/)
        string(REPLACE \"/usr/\${path}\" \"\${prefix}/\${path}\" unit \"\${unit}\")
      endforeach()
    endif()
    set(dest \"\$ENV{DESTDIR}\${prefix}/${LEGBENCH_SYSTEMD_UNIT_DIR}\")
    message(STATUS \"Installing: \${dest}/${unit_name}\")
    file(MAKE_DIRECTORY \"\${dest}\")
    file(WRITE \"\${dest}/${unit_name}\" \"\${unit}\")
    file(CHMOD \"\${dest}/${unit_name}\" PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
  ")
endforeach()

# The manual pages the build wrote from --help (bench/CMakeLists.txt), when help2man was there.
# Compressed as Debian policy asks (gzip -9n: no name or time in the header, the same bytes each time).
if(TARGET man)
  find_program(GZIP gzip REQUIRED)
  install(DIRECTORY ${PROJECT_BINARY_DIR}/man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")
  install(CODE "
    file(GLOB pages \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1/legbench*.1\")
    foreach(page IN LISTS pages)
      execute_process(COMMAND ${GZIP} -9nf \${page} COMMAND_ERROR_IS_FATAL ANY)
    endforeach()
  ")
endif()

install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(FILES ${PROJECT_SOURCE_DIR}/bench/systemd/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/systemd)
