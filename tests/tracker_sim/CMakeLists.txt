# tracker_sim tests: renderer, noise model, tracker convergence, lost track / re-initialisation, bad input.
# All fast (a few seconds in total); long evaluations are tracker_eval's job.
add_executable(test_tracker_sim
  test_renderer.cpp
  test_noise.cpp
  test_tracker.cpp
  test_bad_input.cpp
  test_frame_pipeline.cpp
)
target_link_libraries(test_tracker_sim PRIVATE fg_tracker fg::common GTest::gtest_main)
target_compile_definitions(test_tracker_sim PRIVATE FG_TRACKER_ASSET_DIR="${FG_TRACKER_ASSET_DIR}")
if(TARGET fg_assets)
  add_dependencies(test_tracker_sim fg_assets)
endif()
gtest_discover_tests(test_tracker_sim PROPERTIES LABELS tracker_sim TIMEOUT 120 DISCOVERY_TIMEOUT 30)

# The process logic and the process itself (need the foundation's common library and message types).
if(TARGET fg_tracker_node)
  add_executable(test_tracker_sim_node test_node.cpp)
  target_link_libraries(test_tracker_sim_node PRIVATE fg_tracker_node GTest::gtest_main)
  gtest_discover_tests(test_tracker_sim_node PROPERTIES LABELS tracker_sim TIMEOUT 60 DISCOVERY_TIMEOUT 30)
endif()
if(TARGET tracker_sim)
  add_executable(test_tracker_sim_process test_process.cpp)
  target_link_libraries(test_tracker_sim_process PRIVATE fg_tracker fg::common fg::lcmtypes GTest::gtest_main)
  target_compile_definitions(test_tracker_sim_process PRIVATE TRACKER_SIM_BIN="$<TARGET_FILE:tracker_sim>")
  add_dependencies(test_tracker_sim_process tracker_sim)
  gtest_discover_tests(test_tracker_sim_process PROPERTIES LABELS tracker_sim RUN_SERIAL TRUE TIMEOUT 60
                       DISCOVERY_TIMEOUT 30)
endif()
if(TARGET tracker_replay)
  add_test(NAME tracker_replay.refuses_bad_input
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_bad_input.sh $<TARGET_FILE:tracker_replay>)
  set_tests_properties(tracker_replay.refuses_bad_input PROPERTIES LABELS tracker_sim TIMEOUT 60)
endif()
