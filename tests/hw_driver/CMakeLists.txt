# hw_driver tests, all fast. Protocol and fuzzing run in parallel with anything; the tests that drive the
# virtual servo bus in real time (reply deadlines, stale-command timing) run serially so a busy parallel
# ctest cannot starve them.
add_executable(test_hw_driver
  test_dxl_protocol.cpp
  test_dxl_fuzz.cpp
)
target_link_libraries(test_hw_driver PRIVATE fg_hw_driver fg_dxl_virtual GTest::gtest_main)
gtest_discover_tests(test_hw_driver PROPERTIES LABELS hw_driver TIMEOUT 60)

add_executable(test_hw_driver_timing
  test_virtual_bus.cpp
  test_hand_driver.cpp
)
target_link_libraries(test_hw_driver_timing PRIVATE fg_hw_driver fg_dxl_virtual GTest::gtest_main)
gtest_discover_tests(test_hw_driver_timing PROPERTIES LABELS hw_driver RUN_SERIAL TRUE TIMEOUT 60)

# The process over LCM (needs the foundation and the hw_driver executable).
if(TARGET hw_driver)
  add_executable(test_hw_driver_process test_hw_driver_process.cpp)
  target_link_libraries(test_hw_driver_process PRIVATE fg_dxl_virtual fg::common GTest::gtest_main)
  target_compile_definitions(test_hw_driver_process PRIVATE HW_DRIVER_BIN="$<TARGET_FILE:hw_driver>")
  add_dependencies(test_hw_driver_process hw_driver)
  gtest_discover_tests(test_hw_driver_process PROPERTIES LABELS hw_driver RUN_SERIAL TRUE TIMEOUT 60)
endif()

# Hardware-in-the-loop without hardware: sim_driver --servo-bus pty + hw_driver as processes on a private
# LCM bus, a scripted grasp through the protocol path (a few seconds of real time).
if(TARGET hw_driver AND TARGET sim_driver AND TARGET fg_sim_servo_link)
  add_executable(test_hil_process test_hil_process.cpp)
  target_link_libraries(test_hil_process PRIVATE fg_sim fg::common GTest::gtest_main)
  target_compile_definitions(test_hil_process PRIVATE HW_DRIVER_BIN="$<TARGET_FILE:hw_driver>"
    SIM_DRIVER_BIN="$<TARGET_FILE:sim_driver>" HIL_CONFIG="${FG_SOURCE_DIR}/hw_driver/config/model_q_sim.json")
  add_dependencies(test_hil_process hw_driver sim_driver)
  gtest_discover_tests(test_hil_process PROPERTIES LABELS hw_driver RUN_SERIAL TRUE TIMEOUT 90)
endif()
