add_executable(common_tests
  test_bus_hostile.cpp
  test_channels.cpp
  test_config.cpp
  test_parse.cpp
  test_cube_faces.cpp
  test_lcmtypes_roundtrip.cpp
  test_main_guard.cpp
  test_validate.cpp
)
target_link_libraries(common_tests PRIVATE fg::common GTest::gtest_main)
gtest_discover_tests(common_tests PROPERTIES LABELS common DISCOVERY_TIMEOUT 30)

# Tests that measure wall-clock timing run alone, so a parallel ctest cannot starve them.
add_executable(common_timing_tests test_lockstep.cpp test_rate_loop.cpp)
target_link_libraries(common_timing_tests PRIVATE fg::common GTest::gtest_main)
gtest_discover_tests(common_timing_tests PROPERTIES LABELS common RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)

# The monitoring command must find every type in the jar.
if(TARGET fg_lcmtypes_jar)
  add_test(NAME common.types_jar_holds_every_type
    COMMAND ${CMAKE_COMMAND} -DJAR=${Java_JAR_EXECUTABLE} -DTYPES_JAR=${FG_TYPES_JAR}
            "-DTYPES=${FG_LCM_TYPES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_jar.cmake)
  set_tests_properties(common.types_jar_holds_every_type PROPERTIES LABELS common)
endif()

add_test(NAME common.lcm_spy_starts_with_every_type
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_lcm_spy.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(common.lcm_spy_starts_with_every_type PROPERTIES LABELS common TIMEOUT 60)

add_test(NAME common.launch_help COMMAND ${FG_SOURCE_DIR}/launch.sh --help)
set_tests_properties(common.launch_help PROPERTIES LABELS common PASS_REGULAR_EXPRESSION "Usage: ./launch.sh")
add_test(NAME common.launch_rejects_bad_flag COMMAND ${FG_SOURCE_DIR}/launch.sh --no-such-flag)
set_tests_properties(common.launch_rejects_bad_flag PROPERTIES LABELS common WILL_FAIL TRUE)
add_test(NAME common.launch_rejects_a_missing_gait_file COMMAND ${FG_SOURCE_DIR}/launch.sh --no-build --gait no_such_gait.json)
set_tests_properties(common.launch_rejects_a_missing_gait_file PROPERTIES LABELS common
                     PASS_REGULAR_EXPRESSION "launch.sh: --gait: no such file 'no_such_gait.json'")

add_test(NAME common.runs_started_together_get_folders_of_their_own
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_new_run_dir.sh ${FG_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/new_run_dir)
set_tests_properties(common.runs_started_together_get_folders_of_their_own PROPERTIES LABELS common TIMEOUT 30)

add_test(NAME common.logger_records_and_logplayer_replays COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_log_replay.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(common.logger_records_and_logplayer_replays PROPERTIES LABELS common TIMEOUT 60)
