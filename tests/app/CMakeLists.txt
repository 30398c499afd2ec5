# GUI tests: QtTest programs that drive the real main window, run under Xvfb (or Qt's offscreen
# platform where xvfb-run is missing). They need the sensor emulator, so they run in-process
# against 127.0.0.1; the mapping tests write their simulated recordings to a temporary directory.
set(CMAKE_AUTOMOC ON)

find_program(XVFB_RUN xvfb-run)

set(LIDARMAP_SCREENSHOT_DIR ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
file(MAKE_DIRECTORY ${LIDARMAP_SCREENSHOT_DIR})

# lidarmap_add_gui_test(NAME SOURCES...)
function(lidarmap_add_gui_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lidarmap_app Qt5::Test)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    LIDARMAP_SCREENSHOT_DIR="${LIDARMAP_SCREENSHOT_DIR}")
  if(XVFB_RUN)
    add_test(NAME ${name}
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  endif()
  # One Xvfb at a time: parallel xvfb-run -a can race for the same display number.
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 LABELS gui RESOURCE_LOCK xvfb)
endfunction()

lidarmap_add_gui_test(gui_main_window_test gui_main_window_test.cpp)
lidarmap_add_gui_test(gui_scan_view_test gui_scan_view_test.cpp)
lidarmap_add_gui_test(mapping_worker_test mapping_worker_test.cpp)
lidarmap_add_gui_test(gui_map_view_test gui_map_view_test.cpp)
lidarmap_add_gui_test(gui_mapping_test gui_mapping_test.cpp)
lidarmap_add_gui_test(gui_costmap_test gui_costmap_test.cpp)
lidarmap_add_gui_test(gui_sensor_quality_test gui_sensor_quality_test.cpp)
lidarmap_add_gui_test(gui_measure_test gui_measure_test.cpp)
lidarmap_add_gui_test(gui_edit_test gui_edit_test.cpp)
lidarmap_add_gui_test(gui_export_test gui_export_test.cpp)
lidarmap_add_gui_test(gui_sensor_test gui_sensor_test.cpp)
lidarmap_add_gui_test(gui_source_test gui_source_test.cpp)
lidarmap_add_gui_test(gui_compare_test gui_compare_test.cpp)
lidarmap_add_gui_test(gui_no_drop_test gui_no_drop_test.cpp)
lidarmap_add_gui_test(gui_controls_test gui_controls_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/testing/odometry_replay_mapper.cpp)
lidarmap_add_gui_test(gui_point_cloud_test gui_point_cloud_test.cpp)
lidarmap_add_gui_test(gui_messages_test gui_messages_test.cpp)
# The default layout at a second, smaller screen (the first run is at lidarmap_add_gui_test's).
lidarmap_add_gui_test(gui_layout_test gui_layout_test.cpp)
if(XVFB_RUN)
  add_test(NAME gui_layout_test_1440x900
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1440x900x24" $<TARGET_FILE:gui_layout_test>)
  set_tests_properties(gui_layout_test_1440x900 PROPERTIES
    TIMEOUT 120 LABELS gui RESOURCE_LOCK xvfb)
endif()
