# The whole stack as separate processes over real LCM buses (each test a bus of its own). Each test is a
# script run as SCRIPT SOURCE_DIR BUILD_DIR; those that start a stack run alone (RUN_SERIAL), the refusals
# start nothing.
function(fg_e2e_test name script timeout)
  add_test(NAME e2e.${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${FG_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(e2e.${name} PROPERTIES LABELS e2e TIMEOUT ${timeout} ${ARGN})
endfunction()

if(TARGET sim_driver AND TARGET tracker_sim AND TARGET tracker_replay AND TARGET planner AND TARGET controller
   AND TARGET score_run AND TARGET summarize_runs)
  fg_e2e_test(small_rotation_lockstep run_e2e.sh 300 RUN_SERIAL TRUE)
  fg_e2e_test(killing_the_tracker_stops_the_controller kill_tracker.sh 120 RUN_SERIAL TRUE)
  fg_e2e_test(a_stalled_machine_is_held_through stall_stack.sh 150 RUN_SERIAL TRUE)
  fg_e2e_test(the_duck_is_tracked_gripped_and_replayed duck_yaw.sh 200 RUN_SERIAL TRUE)
  fg_e2e_test(launch_refuses_a_task_before_anything_starts refused_task.sh 60)
  fg_e2e_test(fig11_tabulates_a_trial_per_object fig11_table.sh 200 RUN_SERIAL TRUE)
  if(TARGET plot_trajectories)
    fg_e2e_test(fig8_repeats_the_task_and_plots_the_trials fig8_repeat.sh 200 RUN_SERIAL TRUE)
  endif()
  fg_e2e_test(a_ctrl_c_at_a_terminal_still_writes_the_results ctrl_c.sh 90 RUN_SERIAL TRUE)
  fg_e2e_test(a_run_cut_off_by_its_duration_says_so duration_limit.sh 90 RUN_SERIAL TRUE)
  fg_e2e_test(a_killed_launcher_leaves_no_process_running launcher_killed.sh 90 RUN_SERIAL TRUE)
  if(TARGET hw_driver)
    fg_e2e_test(launch_driver_hw_runs_the_stack_through_the_servo_protocol driver_hw.sh 150 RUN_SERIAL TRUE)
  endif()
else()
  message(STATUS "e2e: not every process is built yet; the end-to-end test is skipped")
endif()
