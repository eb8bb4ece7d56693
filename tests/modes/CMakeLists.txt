# modes tests: pure units of the mode library (pose history, angles, input validation) and short lockstep
# runs of the executor on the simulated Model Q (grasp, a yaw step with and without a regrasp, roll steps,
# y and z translation, no drop, bad inputs mid-run). Label: modes.
add_executable(test_modes_units test_modes_units.cpp)
target_link_libraries(test_modes_units PRIVATE fg::modes GTest::gtest_main)
gtest_discover_tests(test_modes_units PROPERTIES LABELS modes DISCOVERY_TIMEOUT 60)

add_executable(test_gait_config test_gait_config.cpp)
target_link_libraries(test_gait_config PRIVATE fg::modes_config GTest::gtest_main)
gtest_discover_tests(test_gait_config PROPERTIES LABELS modes DISCOVERY_TIMEOUT 60)

if(TARGET fg_modes_sim)
  add_executable(test_modes_sim test_modes_sim.cpp)
  target_link_libraries(test_modes_sim PRIVATE fg::modes_sim GTest::gtest_main)
  if(TARGET fg_assets)
    add_dependencies(test_modes_sim fg_assets)
  endif()
  gtest_discover_tests(test_modes_sim PROPERTIES LABELS modes TIMEOUT 120 DISCOVERY_TIMEOUT 60)

  add_test(NAME modes.mode_characterize.bad_flag COMMAND mode_characterize --object nothing --seed 1)
  set_tests_properties(modes.mode_characterize.bad_flag PROPERTIES LABELS modes WILL_FAIL TRUE)
  add_test(NAME modes.mode_characterize.bad_gait_file
           COMMAND mode_characterize --object cube --seed 1 --gait ${CMAKE_CURRENT_BINARY_DIR}/no_such_gait.json)
  set_tests_properties(modes.mode_characterize.bad_gait_file PROPERTIES LABELS modes
                       PASS_REGULAR_EXPRESSION "mode_characterize: cannot open config file .*no_such_gait.json")
  # An --out it cannot make is said before any run (a path under a file: not even root can make it).
  add_test(NAME modes.mode_characterize.unwritable_out
           COMMAND mode_characterize --object cube --seed 1 --out ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/out)
  set_tests_properties(modes.mode_characterize.unwritable_out PROPERTIES LABELS modes TIMEOUT 10
                       PASS_REGULAR_EXPRESSION "mode_characterize: --out: cannot make the folder .*CMakeLists.txt/out")
  add_test(NAME modes.mode_characterize.bad_sequence COMMAND mode_characterize --object cube --seed 1 --sequence "yaw:90,pitch:5")
  set_tests_properties(modes.mode_characterize.bad_sequence PROPERTIES LABELS modes
                       PASS_REGULAR_EXPRESSION "mode_characterize: --sequence: bad sequence item 'pitch:5'")
  # A sequence's pictures: the hand in motion through a grasp and a 10 deg yaw (about 3 s simulated) at 2
  # frames a second, and the trajectory table and plot.
  add_test(NAME modes.mode_characterize.frames_and_trajectory
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:mode_characterize> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/frames_run
                   -DMIN_FRAMES=5 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sequence_outputs.cmake)
  set_tests_properties(modes.mode_characterize.frames_and_trajectory PROPERTIES LABELS modes TIMEOUT 120)
  add_test(NAME modes.mode_characterize.bad_frames_every
           COMMAND mode_characterize --object cube --seed 1 --frames-every -1)
  set_tests_properties(modes.mode_characterize.bad_frames_every PROPERTIES LABELS modes TIMEOUT 10
                       PASS_REGULAR_EXPRESSION "--frames-every: Value -1 not in range")
  # A user sequence with the physics varied: the block says the variation; other suites refuse the flag.
  add_test(NAME modes.mode_characterize.randomise
           COMMAND mode_characterize --object cube --seed 3 --sequence "yaw:+5" --randomise --out ${CMAKE_CURRENT_BINARY_DIR}/rand_run)
  set_tests_properties(modes.mode_characterize.randomise PROPERTIES LABELS modes TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "block sequence of 1 steps \\(mass x[01][.][0-9][0-9], friction x[01][.][0-9][0-9], pads x")
  add_test(NAME modes.mode_characterize.randomise_refused
           COMMAND mode_characterize --object cube --seed 3 --suite steps --randomise)
  set_tests_properties(modes.mode_characterize.randomise_refused PROPERTIES LABELS modes TIMEOUT 10
                       PASS_REGULAR_EXPRESSION "--randomise is for the sequence and random suites")
  # A short user sequence end to end: the table, the outputs and the last line.
  add_test(NAME modes.mode_characterize.sequence
           COMMAND mode_characterize --object cube --seed 1 --sequence "yaw:+5x2,z:+2" --out ${CMAKE_CURRENT_BINARY_DIR}/seq_run)
  set_tests_properties(modes.mode_characterize.sequence PROPERTIES LABELS modes TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "yaw \\+5 deg +2 +0 .*yaw_deg=0.0 roll_deg=0.0 ytrans_mm=0.0 ztrans_mm=0.0 drops=0")
  # Five random sequences of six steps (the random suite found six ways to drop the cube): none drops
  # it and none stops.
  add_test(NAME modes.mode_characterize.random_sequences
           COMMAND mode_characterize --object cube --seed 1 --suite random --runs 5 --out ${CMAKE_CURRENT_BINARY_DIR}/random_run)
  set_tests_properties(modes.mode_characterize.random_sequences PROPERTIES LABELS modes TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "random sequences: 5 of 6 steps, with a drop: 0, stopped with the object held: 0")
endif()
