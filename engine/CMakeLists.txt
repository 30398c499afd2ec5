# lidarmap_engine: the mapping engine. No Qt at all (CMake enforces it: nothing Qt is linked).
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lidarmap_engine STATIC ${ENGINE_SOURCES})
target_include_directories(lidarmap_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lidarmap_engine PUBLIC Threads::Threads Eigen3::Eigen yaml-cpp)
set_target_properties(lidarmap_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
