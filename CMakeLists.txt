cmake_minimum_required(VERSION 3.22)
# C as well as CXX: Debian's VTK config looks for MPI's C target.
project(lidarmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

option(LIDARMAP_BUILD_TESTS "Build tests and benchmarks" ON)
option(LIDARMAP_BUILD_GUI "Build the Qt GUI (widgets, lidarmap)" ON)

# Sanitizers for every target, e.g. -DLIDARMAP_SANITIZE=address,undefined or =thread (in a
# build folder of its own). A report fails the test that made it (no recovery).
set(LIDARMAP_SANITIZE "" CACHE STRING "Sanitizers: address,undefined or thread (empty: none)")
if(LIDARMAP_SANITIZE)
  add_compile_options(-fsanitize=${LIDARMAP_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${LIDARMAP_SANITIZE})
endif()

# Debian's ROS CMake configs (rosbag_storage) run Python with the ROS modules: that is
# /usr/bin/python3, not another python3 that may come first on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with Debian's ROS modules")
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
# The engine uses QtCore-free code only; Qt is for widgets/ and app/.
find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets Network Concurrent Test)

add_subdirectory(engine)
if(LIDARMAP_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
if(LIDARMAP_BUILD_GUI)
  add_subdirectory(resources)  # the icon, the .desktop entry, the demo data
endif()

if(LIDARMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(FILES README.md DESTINATION share/doc/lidarmap)
include(installer/packaging.cmake)  # the Debian package (cpack -G DEB)
