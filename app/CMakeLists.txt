set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

if(LIDARMAP_BUILD_GUI)
# The GUI: main window + MappingWorker (engine on a QThread). Everything but main.cpp is in a
# library so that GUI tests can drive the real main window.
file(GLOB APP_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(FILTER APP_GUI_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
find_package(Qt5 5.15 REQUIRED COMPONENTS Charts)  # the Sensor quality dock's charts
add_library(lidarmap_app STATIC ${APP_GUI_SOURCES})
target_include_directories(lidarmap_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lidarmap_app PUBLIC lidarmap_widgets lidarmap_engine Qt5::Widgets Qt5::Concurrent
  Qt5::Charts)

add_executable(lidarmap main.cpp)
target_link_libraries(lidarmap PRIVATE lidarmap_app)
install(TARGETS lidarmap RUNTIME DESTINATION bin)
endif()

# The headless tool: no Qt at all. Its commands are a library, so that tests can run a command
# (e.g. `map` with a mapper registered by the test) exactly as the tool does.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(FILTER CLI_SOURCES EXCLUDE REGEX ".*/cli/main\\.cpp$")
add_library(lidarmap_cli STATIC ${CLI_SOURCES})
target_include_directories(lidarmap_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(lidarmap_cli PUBLIC lidarmap_engine)
add_executable(lidarmap-cli cli/main.cpp)
target_link_libraries(lidarmap-cli PRIVATE lidarmap_cli)

install(TARGETS lidarmap-cli RUNTIME DESTINATION bin)
