# `./legbench package`: two Debian binary packages, by CPack's DEB generator (docs/packaging.md says why
# CPack and not debhelper, and why two): legbench, what cmake/install.cmake installs (the component
# `runtime`), and legbench-dev, the CMake package of cmake/cmake_package.cmake (the component `dev`). The version is the project's with a
# Debian revision; the changelog and copyright are in cmake/debian/.
set(LEGBENCH_DEBIAN_REVISION 1)

# Debian policy: the changelog gzip'ed with -9n (no name or time stamp in the header, reproducible),
# the copyright file beside it.
find_program(GZIP gzip REQUIRED)
set(changelog_gz ${PROJECT_BINARY_DIR}/debian/changelog.Debian.gz)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/debian)
execute_process(COMMAND ${GZIP} -9n -c ${PROJECT_SOURCE_DIR}/cmake/debian/changelog
                OUTPUT_FILE ${changelog_gz} COMMAND_ERROR_IS_FATAL ANY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/debian/changelog)
install(FILES ${changelog_gz} ${PROJECT_SOURCE_DIR}/cmake/debian/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Every binary package has its own (share/doc/legbench-dev/).
install(FILES ${changelog_gz} ${PROJECT_SOURCE_DIR}/cmake/debian/copyright
        DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/legbench-dev COMPONENT dev)

# cpack packs the build as it is (./legbench package builds first): without this it would run the
# whole build again through `preinstall`, which in the package's test would be a second ninja in a
# build directory ctest is running from.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME legbench)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME legbench)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME legbench-dev)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "legbench maintainers <maintainers@users.noreply.legbench.example>")
# The synopsis is the first line of each package's description (no CPACK_PACKAGE_DESCRIPTION_SUMMARY:
# CPack would put the same one above both).
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
    "hardware-in-the-loop test bench for a powered prosthesis
legbench runs scenarios (gaits) on a three-joint above-knee prosthesis through
its CANopen drives, or on emulated drives in lockstep, judges each run against
acceptance checks and a model check, records telemetry over DDS and serves a
live dashboard. It also answers motor-selection questions from the plant model.")
set(CPACK_DEBIAN_DEV_DESCRIPTION
    "leg model and CANopen drivers of legbench (static libraries, headers)
The CMake package of legbench, for projects that build on its parts:
find_package(legbench CONFIG) gives legbench::plant, the model of the
three-joint above-knee prosthesis (kinematics, Newton-Euler,
Lagrange-Euler and Simbody dynamics, trajectories, drive trains), and
legbench::drivers: CAN buses (SocketCAN, a user-space virtual bus), the
CANopen and CiA 402 codecs and the CANopen master.")
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_PACKAGE_RELEASE ${LEGBENCH_DEBIAN_REVISION})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # legbench_<version>-<revision>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The shared libraries' packages come from dpkg-shlibdeps on the binary (libddsc0debian, libsimbody,
# libyaml-cpp, libspdlog, ...), so they follow what it really links; the rest is what it runs or
# serves: gnuplot for the run figures, Debian's Chart.js for the dashboard's plots. openssl is
# recommended: `legbench security init` runs it (a secured bench can use files made elsewhere).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "gnuplot-nox | gnuplot, libjs-chart.js")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "openssl")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "can-utils, rt-tests")
# legbench-dev: what legbench-config.cmake finds (find_dependency) and the libraries link. The static
# libraries need no legbench at run time.
set(CPACK_DEBIAN_DEV_PACKAGE_SHLIBDEPS OFF)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), libsimbody-dev")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
# root:root and 0755 directories whatever the build machine's umask.
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
    WORLD_READ WORLD_EXECUTE)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)  # cpack -B DIR writes elsewhere (the tests)
include(CPack)
