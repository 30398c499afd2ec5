# lidarmap_widgets: Qt widgets that draw engine data. They never open sockets or files.
set(CMAKE_AUTOMOC ON)
file(GLOB WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(lidarmap_widgets STATIC ${WIDGETS_SOURCES})
target_include_directories(lidarmap_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lidarmap_widgets PUBLIC lidarmap_engine Qt5::Widgets)

# The 3D view (point_cloud_view.cpp is the only VTK file): VTK's include directories and
# autoinit definitions reach that file alone; the library files are linked privately.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel GUISupportQt
  RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType InteractionStyle)
find_package(Qt5 5.15 REQUIRED COMPONENTS OpenGL)
target_link_libraries(lidarmap_widgets PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS lidarmap_widgets MODULES ${VTK_LIBRARIES})
