add_executable(controller_tests test_goal.cpp test_object_control.cpp test_scoring.cpp)
target_link_libraries(controller_tests PRIVATE fg::controller fg::scoring fg::planner_service GTest::gtest_main)
gtest_discover_tests(controller_tests PROPERTIES LABELS controller DISCOVERY_TIMEOUT 30)
