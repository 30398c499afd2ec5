find_package(GTest REQUIRED)
include(GoogleTest)

# Where the tests find the real datasets (../shared/data) and our own small golden files.
get_filename_component(LIDARMAP_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)
set(LIDARMAP_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One GoogleTest binary for the engine; files mirror engine/ (tests/engine/<module>/*_test.cpp).
file(GLOB_RECURSE ENGINE_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/engine/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/testing/*.cpp)
list(REMOVE_ITEM ENGINE_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/engine/io/mcap_interop_test.cpp)
add_executable(engine_tests ${ENGINE_TEST_SOURCES})
target_include_directories(engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(engine_tests PRIVATE
  LIDARMAP_SHARED_DIR="${LIDARMAP_SHARED_DIR}"
  LIDARMAP_TEST_DATA_DIR="${LIDARMAP_TEST_DATA_DIR}")
target_link_libraries(engine_tests PRIVATE lidarmap_engine GTest::gtest GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# MCAP against Foxglove's own libraries (Node.js + npm packages, installed into the build tree by
# installer/npm_deps.sh: by installer/test.sh, and by the npm_packages fixture for a bare ctest;
# without npm or the registry the tests skip and say why).
set(LIDARMAP_NPM_DIR ${CMAKE_BINARY_DIR}/npm)
add_test(NAME npm_packages COMMAND bash ${CMAKE_SOURCE_DIR}/installer/npm_deps.sh ${LIDARMAP_NPM_DIR})
set_tests_properties(npm_packages PROPERTIES FIXTURES_SETUP npm TIMEOUT 400)
add_executable(mcap_interop_tests engine/io/mcap_interop_test.cpp)
target_include_directories(mcap_interop_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mcap_interop_tests PRIVATE
  LIDARMAP_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  LIDARMAP_NPM_DIR="${LIDARMAP_NPM_DIR}"
  LIDARMAP_SHARED_DIR="${LIDARMAP_SHARED_DIR}"
  LIDARMAP_TEST_DATA_DIR="${LIDARMAP_TEST_DATA_DIR}")
target_link_libraries(mcap_interop_tests PRIVATE lidarmap_engine GTest::gtest GTest::gtest_main)
gtest_discover_tests(mcap_interop_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED npm)

if(LIDARMAP_BUILD_GUI)
  add_subdirectory(app)
  # Widget helpers that need no display (QtTest, no Xvfb).
  add_executable(view_transform_test widgets/view_transform_test.cpp)
  set_target_properties(view_transform_test PROPERTIES AUTOMOC ON)
  target_link_libraries(view_transform_test PRIVATE lidarmap_widgets Qt5::Test)
  add_test(NAME view_transform_test COMMAND view_transform_test)
endif()
add_subdirectory(bench)
add_subdirectory(fuzz)

# lidarmap-cli's commands run in-process (the commands' library), with a mapper that only the
# tests register: the CLI's code path for a new mapper, and the CLI against the session and
# Compare.
add_executable(cli_tests cli/cli_map_test.cpp cli/cli_costmap_test.cpp cli/cli_recording_test.cpp
  testing/odometry_replay_mapper.cpp)
target_include_directories(cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cli_tests PRIVATE lidarmap_cli GTest::gtest GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE LIDARMAP_SHARED_DIR="${LIDARMAP_SHARED_DIR}")
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS cli)

# lidarmap-cli's commands run as a user runs them (shell scripts, slam_score.py to check them).
add_test(NAME cli_truth_relations
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/truth_relations_test.sh
    $<TARGET_FILE:lidarmap-cli> ${LIDARMAP_SHARED_DIR}/tools/slam_score.py)
set_tests_properties(cli_truth_relations PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS cli)
