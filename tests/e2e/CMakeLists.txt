# The whole stack as separate processes over a real LCM bus, in lockstep, on a small rotation.
if(TARGET sim_driver AND TARGET tracker_sim AND TARGET tracker_replay AND TARGET planner AND TARGET controller
   AND TARGET score_run AND TARGET summarize_runs)
  add_test(NAME e2e.small_rotation_lockstep
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_e2e.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.small_rotation_lockstep PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE)
  add_test(NAME e2e.killing_the_tracker_stops_the_controller
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_tracker.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.killing_the_tracker_stops_the_controller PROPERTIES LABELS e2e TIMEOUT 120 RUN_SERIAL TRUE)
  add_test(NAME e2e.a_stalled_machine_is_held_through
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stall_stack.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.a_stalled_machine_is_held_through PROPERTIES LABELS e2e TIMEOUT 150 RUN_SERIAL TRUE)
  add_test(NAME e2e.the_duck_is_tracked_gripped_and_replayed
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/duck_yaw.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.the_duck_is_tracked_gripped_and_replayed PROPERTIES LABELS e2e TIMEOUT 200 RUN_SERIAL TRUE)
  add_test(NAME e2e.launch_refuses_a_task_before_anything_starts
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/refused_task.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.launch_refuses_a_task_before_anything_starts PROPERTIES LABELS e2e TIMEOUT 60)
  add_test(NAME e2e.fig11_tabulates_a_trial_per_object
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fig11_table.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.fig11_tabulates_a_trial_per_object PROPERTIES LABELS e2e TIMEOUT 200 RUN_SERIAL TRUE)
  add_test(NAME e2e.a_ctrl_c_at_a_terminal_still_writes_the_results
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ctrl_c.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.a_ctrl_c_at_a_terminal_still_writes_the_results PROPERTIES LABELS e2e TIMEOUT 90 RUN_SERIAL TRUE)
  add_test(NAME e2e.a_run_cut_off_by_its_duration_says_so
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/duration_limit.sh ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.a_run_cut_off_by_its_duration_says_so PROPERTIES LABELS e2e TIMEOUT 90 RUN_SERIAL TRUE)
else()
  message(STATUS "e2e: not every process is built yet; the end-to-end test is skipped")
endif()
