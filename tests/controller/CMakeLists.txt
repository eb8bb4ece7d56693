add_executable(controller_tests test_goal.cpp test_object_control.cpp test_scoring.cpp)
target_link_libraries(controller_tests PRIVATE fg::controller fg::scoring fg::planner_service GTest::gtest_main)
gtest_discover_tests(controller_tests PROPERTIES LABELS controller DISCOVERY_TIMEOUT 30)

# A gait file that cannot be read stops the controller before it touches the bus, naming the file.
if(TARGET controller)
  add_test(NAME controller.bad_gait_file
           COMMAND controller --clock sim --gait ${CMAKE_CURRENT_BINARY_DIR}/no_such_gait.json)
  set_tests_properties(controller.bad_gait_file PROPERTIES LABELS controller
                       PASS_REGULAR_EXPRESSION "bad task: cannot open config file .*no_such_gait.json")
endif()
