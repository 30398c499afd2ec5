# lidarmap_engine: the mapping engine. No Qt at all (CMake enforces it: nothing Qt is linked).
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lidarmap_engine STATIC ${ENGINE_SOURCES})
target_include_directories(lidarmap_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lidarmap_engine PUBLIC Threads::Threads Eigen3::Eigen yaml-cpp)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
target_link_libraries(lidarmap_engine PUBLIC opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(lidarmap_engine SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# ROS 1 bags: written with Debian's librosbag-storage (io/ros_bag_writer.cpp is the only file
# that includes its headers), read by our own record walker (bz2 and ROS lz4 chunks).
find_package(rosbag_storage REQUIRED)
find_package(BZip2 REQUIRED)
target_include_directories(lidarmap_engine PRIVATE ${rosbag_storage_INCLUDE_DIRS})
target_link_libraries(lidarmap_engine PRIVATE ${rosbag_storage_LIBRARIES} rostime
  roscpp_serialization cpp_common roslz4 BZip2::BZip2)

# ROS 2 bags: MCAP (our own reader and writer; chunks with Debian's libzstd and liblz4) and
# rosbag2's SQLite storage (Debian's libsqlite3); CRC-32 from zlib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIDARMAP_ROS2_STORAGE REQUIRED IMPORTED_TARGET libzstd liblz4 sqlite3 zlib)
target_link_libraries(lidarmap_engine PRIVATE PkgConfig::LIDARMAP_ROS2_STORAGE)
set_target_properties(lidarmap_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)

# PCD files through PCL: io/pcd_file.cpp is the only file that includes PCL headers. PCL's include
# directories are set on that file alone and only the library files of pcl_io/pcl_common are
# linked (not the targets, whose usage requirements would reach every engine file), so no PCL
# flag (nor the VTK ones PCL's config carries) reaches the engine's other files or its users.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
set(LIDARMAP_PCL_INCLUDE_DIRS ${PCL_INCLUDE_DIRS})
list(FILTER LIDARMAP_PCL_INCLUDE_DIRS EXCLUDE REGEX "^/usr/include/?$")  # breaks #include_next
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/io/pcd_file.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${LIDARMAP_PCL_INCLUDE_DIRS}")
target_link_libraries(lidarmap_engine PRIVATE $<TARGET_FILE:pcl_io> $<TARGET_FILE:pcl_common>)
