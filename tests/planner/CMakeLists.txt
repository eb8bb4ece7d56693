# Tests of the planner area (label: planner).
add_executable(planner_tests
  test_cases.cpp
  test_enumerate.cpp
  test_fast_planner.cpp
  test_lcm_service.cpp
  test_paper_planner.cpp
  test_rotation.cpp
  test_service.cpp
  test_translation_plan.cpp
)
target_link_libraries(planner_tests PRIVATE fg::planner fg::planner_service fg::planner_node fg::common GTest::gtest_main)
gtest_discover_tests(planner_tests PROPERTIES LABELS planner DISCOVERY_TIMEOUT 30)

# The command-line tools: exact output format, exit codes on bad files and flags.
add_test(NAME planner_cli
  COMMAND ${CMAKE_COMMAND}
    -DBENCH=$<TARGET_FILE:planner_bench>
    -DCOMPLETENESS=$<TARGET_FILE:planner_completeness>
    -DCASES_TOOL=$<TARGET_FILE:planner_cases>
    -DPLANNER=$<TARGET_FILE:planner>
    -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
set_tests_properties(planner_cli PROPERTIES LABELS planner TIMEOUT 120)

# The planner process as a child process over udpm (ttl=0, private port).
add_executable(planner_process_test test_planner_process.cpp)
target_link_libraries(planner_process_test PRIVATE fg::common GTest::gtest_main)
target_compile_definitions(planner_process_test PRIVATE PLANNER_EXE="$<TARGET_FILE:planner>")
add_dependencies(planner_process_test planner)
gtest_discover_tests(planner_process_test PROPERTIES LABELS planner TIMEOUT 60 DISCOVERY_TIMEOUT 30)
