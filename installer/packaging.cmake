# The Debian package (CPack's DEB generator): cd build && cpack -G DEB, or installer/package.sh.
# It holds what `cmake --install` puts under /usr: lidarmap, lidarmap-cli, the .desktop entry,
# the hicolor icons, the demo data (share/lidarmap/demo) and the README. Its Depends line is
# computed by dpkg-shlibdeps from the binaries' shared libraries (Qt 5, OpenCV, yaml-cpp, the
# ROS bag libraries ...), so it matches the machine the package was built on (Debian 12).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lidarmap)
set(CPACK_PACKAGE_VENDOR "LidarMap")
set(CPACK_PACKAGE_CONTACT "LidarMap maintainers <lidarmap@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "LidarMap Workstation: map indoor spaces with a SICK LMS100 laser scanner")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "LidarMap Workstation: map indoor spaces with a SICK LMS100 laser scanner
 A desktop workstation for a SICK LMS100 2D laser scanner on a mobile robot:
 it talks to the scanner over Ethernet (CoLa-A), records and replays ROS 1 bags
 and CARMEN logs, shows the live scan, builds occupancy maps (Hector-style scan
 matching or a particle filter), costmaps and object lists, and exports
 map_server maps. lidarmap is the window; lidarmap-cli the headless tool.
 A built-in LMS100 emulator with simulated worlds needs no device.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # lidarmap_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# xvfb-run makes the window usable on a machine without a screen; not needed otherwise.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "xvfb, xauth")
set(CPACK_STRIP_FILES ON)
# Installing (and so cpack) takes what is built and does not build every target first (the tests
# too): installer/package.sh builds the packaged targets, installer/build.sh builds everything.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(CPack)

# The package test: builds the .deb, extracts it, checks and runs what it holds (see the script).
if(LIDARMAP_BUILD_TESTS AND LIDARMAP_BUILD_GUI)
  add_test(NAME package_deb
    COMMAND ${CMAKE_CURRENT_LIST_DIR}/check_package.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_BINARY_DIR}/tests/app/screenshots)
  set_tests_properties(package_deb PROPERTIES LABELS package TIMEOUT 300 RESOURCE_LOCK xvfb)
endif()

# The install on a clean Debian 12 root (mmdebstrap, apt-get install from the mirror, the programs
# run in the root): needs root and the apt mirror and takes minutes, so it is not in the default
# test run. cmake -DLIDARMAP_CLEAN_INSTALL_TEST=ON build && ctest -L clean_install, or by hand:
# installer/check_clean_install.sh (see its --help).
option(LIDARMAP_CLEAN_INSTALL_TEST "Add the clean-root install test (needs root and the mirror)" OFF)
if(LIDARMAP_BUILD_TESTS AND LIDARMAP_CLEAN_INSTALL_TEST)
  add_test(NAME package_clean_install
    COMMAND ${CMAKE_CURRENT_LIST_DIR}/check_clean_install.sh --out ${CMAKE_BINARY_DIR}/clean-install)
  set_tests_properties(package_clean_install PROPERTIES LABELS clean_install TIMEOUT 1800
    ENVIRONMENT LIDARMAP_BUILD_DIR=${CMAKE_BINARY_DIR})
endif()
