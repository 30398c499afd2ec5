# lidarmap_widgets: Qt widgets that draw engine data. They never open sockets or files.
set(CMAKE_AUTOMOC ON)
file(GLOB WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(lidarmap_widgets STATIC ${WIDGETS_SOURCES})
target_include_directories(lidarmap_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lidarmap_widgets PUBLIC lidarmap_engine Qt5::Widgets)
