# The CoLa-A framer + parser under libFuzzer, for a bounded time (LIDARMAP_FUZZ_SECONDS).
set(LIDARMAP_FUZZ_SECONDS 30 CACHE STRING "How long the fuzz test runs")
add_test(NAME fuzz_cola
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work ${LIDARMAP_FUZZ_SECONDS})
set_tests_properties(fuzz_cola PROPERTIES TIMEOUT 600 LABELS fuzz)
add_test(NAME fuzz_recordings
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_recordings 20 recordings)
set_tests_properties(fuzz_recordings PROPERTIES TIMEOUT 600 LABELS fuzz)
