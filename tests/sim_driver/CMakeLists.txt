# sim_driver tests: pure units (servo, filter, watchdog, asset geometry) and simulation tests in lockstep
# on memq:// (no network). Label: sim_driver.
set(FG_SIM_TEST_MODELS_DIR ${CMAKE_BINARY_DIR}/models)

function(fg_sim_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FG_SIM_TEST_MODELS_DIR="${FG_SIM_TEST_MODELS_DIR}")
  add_dependencies(${name} fg_assets)
  gtest_discover_tests(${name} PROPERTIES LABELS sim_driver DISCOVERY_TIMEOUT 60)
endfunction()

fg_sim_test(test_sim_units fg_sim)
fg_sim_test(test_sim_assets fg_sim_assets fg::common)
fg_sim_test(test_sim_scenes fg_sim)
fg_sim_test(test_sim_hold fg_sim)
fg_sim_test(test_sim_driver_node fg_sim_node)
fg_sim_test(test_sim_render fg_sim fg_sim_render)
fg_sim_test(test_sim_replay fg_sim_node fg_sim_render)
if(TARGET fg_sim_servo_link)
  # The motors as virtual XM430s on a pty (--servo-bus pty), driven in-process by hw_driver's core.
  fg_sim_test(test_sim_servo_link fg_sim_servo_link)
endif()

# Debian's own model checker agrees that every scene loads (no error, no warning).
find_program(FG_MUJOCO_TESTXML mujoco-testxml)
if(FG_MUJOCO_TESTXML)
  foreach(obj cube sphere truck duck bunny)
    add_test(NAME sim_driver.mujoco_testxml.${obj}
             COMMAND ${CMAKE_COMMAND} -DTESTXML=${FG_MUJOCO_TESTXML} -DSCENE=${FG_SIM_TEST_MODELS_DIR}/scene_${obj}.xml
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_testxml.cmake)
    set_tests_properties(sim_driver.mujoco_testxml.${obj} PROPERTIES LABELS sim_driver TIMEOUT 60)
  endforeach()
endif()

# The processes' contracts: bad flags exit 2, a missing model exits 3, a short lockstep run exits 0.
add_test(NAME sim_driver.process.bad_flag COMMAND sim_driver --clock nonsense)
set_tests_properties(sim_driver.process.bad_flag PROPERTIES LABELS sim_driver WILL_FAIL TRUE)
add_test(NAME sim_driver.process.lockstep_run
         COMMAND ${CMAKE_COMMAND} -E env LCM_DEFAULT_URL=memq://
                 $<TARGET_FILE:sim_driver> --object cube --clock sim --participants none --duration 2)
set_tests_properties(sim_driver.process.lockstep_run PROPERTIES LABELS sim_driver TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "sim_s=2\\.000.*diverged=0")
add_test(NAME sim_driver.sim_bench.cube COMMAND sim_bench --object cube --seconds 2)
set_tests_properties(sim_driver.sim_bench.cube PROPERTIES LABELS sim_driver TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "rtf=[0-9.]+")

# render_run refuses a log it cannot read (exit 3, not a crash and not an empty success).
add_test(NAME sim_driver.render_run.missing_log
         COMMAND render_run --log ${CMAKE_CURRENT_BINARY_DIR}/no_such_run.lcmlog --out ${CMAKE_CURRENT_BINARY_DIR}/render_none)
set_tests_properties(sim_driver.render_run.missing_log PROPERTIES LABELS sim_driver WILL_FAIL TRUE)
