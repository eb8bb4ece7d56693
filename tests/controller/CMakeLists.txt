add_executable(controller_tests test_goal.cpp test_object_control.cpp test_scoring.cpp test_run_table.cpp
                                test_trajectories.cpp)
target_link_libraries(controller_tests PRIVATE fg::controller fg::modes fg::scoring fg::planner_service GTest::gtest_main ${OpenCV_LIBS})
gtest_discover_tests(controller_tests PROPERTIES LABELS controller DISCOVERY_TIMEOUT 30)

# A gait file that cannot be read stops the controller before it touches the bus, naming the file.
if(TARGET controller)
  add_test(NAME controller.bad_gait_file
           COMMAND controller --clock sim --gait ${CMAKE_CURRENT_BINARY_DIR}/no_such_gait.json)
  set_tests_properties(controller.bad_gait_file PROPERTIES LABELS controller
                       PASS_REGULAR_EXPRESSION "bad task: cannot open config file .*no_such_gait.json")
endif()

# --check-task: a goal the cube cannot be held in is refused before the bus is touched, naming the
# nearest one it can; a face goal is accepted.
if(TARGET controller)
  add_test(NAME controller.check_task_refuses_an_unholdable_goal
           COMMAND controller --check-task --object cube --goal 0.17787,-0.86591,-0.20817,0.41860)
  set_tests_properties(controller.check_task_refuses_an_unholdable_goal PROPERTIES LABELS controller
                       PASS_REGULAR_EXPRESSION "bad task: goal 1 .* cannot be held: .* 51.0 deg from it")
  add_test(NAME controller.check_task_refuses_a_goal_out_of_the_gaits_reach
           COMMAND controller --check-task --object truck --goal B)
  set_tests_properties(controller.check_task_refuses_a_goal_out_of_the_gaits_reach PROPERTIES LABELS controller
                       PASS_REGULAR_EXPRESSION "bad task: goal 1 \\(B\\) is out of reach .* 90.0 deg from it.* no rolls and no yaw regrasps")
  add_test(NAME controller.check_task_accepts_a_face_goal COMMAND controller --check-task --object cube --goal C)
  set_tests_properties(controller.check_task_accepts_a_face_goal PROPERTIES LABELS controller
                       PASS_REGULAR_EXPRESSION "^task ok: object cube, 1 goal")
endif()

# A start that cannot rest on the stand (30 deg tilted: the cube tumbled off before the grasp) is
# refused by the task check too.
if(TARGET controller)
  add_test(NAME controller.check_task_refuses_a_tilted_start
           COMMAND controller --check-task --object cube --start 0.96593,0.25882,0,0 --goal B)
  set_tests_properties(controller.check_task_refuses_a_tilted_start PROPERTIES LABELS controller
                       PASS_REGULAR_EXPRESSION "bad task: start .* a face down: tilted 30.0 deg")
endif()

# A translated goal past the truck's palm-back limit (its take turns the palm back, and the yaw with it:
# 20 deg, then 5 mm of y, ended 21 deg off) is refused naming the limit; within it, and for the sphere
# (taken as it is), accepted.
if(TARGET controller)
  add_test(NAME controller.check_task_refuses_a_translation_that_undoes_the_trucks_yaw
           COMMAND controller --check-task --object truck --goal 0.9848078,0,0,0.1736482 --translate 0,0.005,0)
  set_tests_properties(controller.check_task_refuses_a_translation_that_undoes_the_trucks_yaw PROPERTIES
                       LABELS controller
                       PASS_REGULAR_EXPRESSION "bad task: goal 1 .* has a translation, which loses its orientation from this start: .* 20.0 deg from it.* within 15 deg of the start's yaw")
  add_test(NAME controller.check_task_accepts_a_translation_the_truck_keeps
           COMMAND controller --check-task --object truck --goal 0.9961947,0,0,0.0871557 --translate 0,0.005,0)
  set_tests_properties(controller.check_task_accepts_a_translation_the_truck_keeps PROPERTIES LABELS controller
                       PASS_REGULAR_EXPRESSION "^task ok: object truck, 1 goal")
  add_test(NAME controller.check_task_accepts_a_translation_of_the_yawed_sphere
           COMMAND controller --check-task --object sphere --goal 0.9848078,0,0,0.1736482 --translate 0,0.005,0)
  set_tests_properties(controller.check_task_accepts_a_translation_of_the_yawed_sphere PROPERTIES LABELS controller
                       PASS_REGULAR_EXPRESSION "^task ok: object sphere, 1 goal")
endif()

# summarize_runs: folders without a readable summary are named, and with none readable it exits 3; a bad
# flag exits 2.
add_test(NAME summarize_runs.names_folders_it_cannot_read
         COMMAND summarize_runs ${CMAKE_CURRENT_BINARY_DIR}/no_such_run_a ${CMAKE_CURRENT_BINARY_DIR}/no_such_run_b)
set_tests_properties(summarize_runs.names_folders_it_cannot_read PROPERTIES LABELS controller
                     PASS_REGULAR_EXPRESSION "no_such_run_b: unreadable: no summary.json.*runs=2 success=0 drops=0 unreadable=2")
add_test(NAME summarize_runs.exit_codes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/summarize_runs_codes.sh $<TARGET_FILE:summarize_runs>)
set_tests_properties(summarize_runs.exit_codes PROPERTIES LABELS controller)
