# Benchmarks: built with the tests, run by hand (figures, not pass/fail). See README "Figures".
find_package(benchmark REQUIRED)

add_executable(bench_cola_decode bench_cola_decode.cpp)
target_link_libraries(bench_cola_decode PRIVATE lidarmap_engine benchmark::benchmark)
target_compile_definitions(bench_cola_decode PRIVATE LIDARMAP_TEST_DATA_DIR="${LIDARMAP_TEST_DATA_DIR}")

add_executable(bench_recording_read bench_recording_read.cpp)
target_link_libraries(bench_recording_read PRIVATE lidarmap_engine benchmark::benchmark)
target_compile_definitions(bench_recording_read PRIVATE LIDARMAP_SHARED_DIR="${LIDARMAP_SHARED_DIR}")

add_executable(bench_hector bench_hector.cpp)
target_link_libraries(bench_hector PRIVATE lidarmap_engine benchmark::benchmark)

# Detection recall on simulated legs (prints a table; not a Google Benchmark).
add_executable(bench_detection bench_detection.cpp)
target_link_libraries(bench_detection PRIVATE lidarmap_engine)

add_executable(bench_odometry bench_odometry.cpp)
target_link_libraries(bench_odometry PRIVATE lidarmap_engine benchmark::benchmark)

# Costmap updates: full 2048^2 inflation, one-scan obstacle layer, 10 m rolling window.
add_executable(bench_costmap bench_costmap.cpp)
target_link_libraries(bench_costmap PRIVATE lidarmap_engine benchmark::benchmark)

# Per-scan costs before the mapper: simulator ray casting, range offset estimator.
add_executable(bench_scan bench_scan.cpp)
target_link_libraries(bench_scan PRIVATE lidarmap_engine benchmark::benchmark)

add_executable(bench_rbpf bench_rbpf.cpp)
target_link_libraries(bench_rbpf PRIVATE lidarmap_engine benchmark::benchmark)

# The GUI's frame time and scan-to-screen latency on a large map (run under xvfb-run; prints
# figures). Needs the app library, so only with the GUI.
if(TARGET lidarmap_app)
  add_executable(bench_gui bench_gui.cpp)
  target_link_libraries(bench_gui PRIVATE lidarmap_app)
  target_compile_definitions(bench_gui PRIVATE LIDARMAP_SHARED_DIR="${LIDARMAP_SHARED_DIR}")
endif()
# The 3D view's point cloud: scans into the cloud, snapshot copies, PCD writes.
add_executable(bench_point_cloud bench_point_cloud.cpp)
target_link_libraries(bench_point_cloud PRIVATE lidarmap_engine benchmark::benchmark)

# Long recordings (two hours at 50 Hz with telegrams) as MCAP and ROS 1: open time, scans/s, peak
# memory of the reader (prints figures; README "Recordings of hours").
add_executable(bench_long_recording bench_long_recording.cpp)
target_link_libraries(bench_long_recording PRIVATE lidarmap_engine)
