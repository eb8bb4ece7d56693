# hw_driver tests: protocol, fuzzing, virtual servo bus (pty) and the driver's fault handling. Fast.
add_executable(test_hw_driver
  test_dxl_protocol.cpp
  test_dxl_fuzz.cpp
  test_virtual_bus.cpp
  test_hand_driver.cpp
)
target_link_libraries(test_hw_driver PRIVATE fg_hw_driver fg_dxl_virtual GTest::gtest_main)
gtest_discover_tests(test_hw_driver PROPERTIES LABELS hw_driver TIMEOUT 60)
