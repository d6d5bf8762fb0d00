# `./legbench package`: a Debian binary package of what cmake/install.cmake installs, by CPack's DEB
# generator (docs/packaging.md says why CPack and not debhelper). The version is the project's with a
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

# cpack packs the build as it is (./legbench package builds first): without this it would run the
# whole build again through `preinstall`, which in the package's test would be a second ninja in a
# build directory ctest is running from.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME legbench)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "legbench maintainers <maintainers@users.noreply.legbench.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "hardware-in-the-loop test bench for a powered prosthesis")
# The long description only: CPack puts the summary above it as the synopsis line.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "legbench runs scenarios (gaits) on a three-joint above-knee prosthesis through
its CANopen drives, or on emulated drives in lockstep, judges each run against
acceptance checks and a model check, records telemetry over DDS and serves a
live dashboard. It also answers motor-selection questions from the plant model.")
set(CPACK_DEBIAN_PACKAGE_RELEASE ${LEGBENCH_DEBIAN_REVISION})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # legbench_<version>-<revision>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The shared libraries' packages come from dpkg-shlibdeps on the binary (libddsc0debian, libsimbody,
# libyaml-cpp, libspdlog, ...), so they follow what it really links; the rest is what it runs or
# serves: gnuplot for the run figures, Debian's Chart.js for the dashboard's plots. openssl is
# recommended: `legbench security init` runs it (a secured bench can use files made elsewhere).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox | gnuplot, libjs-chart.js")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "openssl")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "can-utils, rt-tests")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
# root:root and 0755 directories whatever the build machine's umask.
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
    WORLD_READ WORLD_EXECUTE)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)  # cpack -B DIR writes elsewhere (the tests)
include(CPack)
