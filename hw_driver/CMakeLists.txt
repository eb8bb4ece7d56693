# hw_driver: the Dynamixel Protocol 2.0 hand driver (drop-in replacement for sim_driver on the real
# Model Q), its virtual servo bus for tests, and the bench command.

# fg_dxl: the protocol itself, pure (no I/O): framing, CRC, stuffing, parser, status, control table, units.
add_library(fg_dxl STATIC
  src/crc.cpp
  src/packet.cpp
  src/parser.cpp
  src/status.cpp
  src/control_table.cpp
  src/units.cpp
)
add_library(fg::dxl ALIAS fg_dxl)
target_include_directories(fg_dxl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# fg_dxl_virtual: simulated XM430 servos on a pseudo-terminal, with a pluggable plant (ServoPlant).
add_library(fg_dxl_virtual STATIC
  src/servo_plant.cpp
  src/virtual_servo.cpp
  src/virtual_servo_bus.cpp
  src/dxl_fuzz.cpp
)
add_library(fg::dxl_virtual ALIAS fg_dxl_virtual)
target_link_libraries(fg_dxl_virtual PUBLIC fg_dxl Threads::Threads)

# fg_hw_driver: serial port, configuration, the hand bus (4 servos) and the driver's state machine.
add_library(fg_hw_driver STATIC
  src/serial_port.cpp
  src/config.cpp
  src/hand_bus.cpp
  src/driver_core.cpp
)
add_library(fg::hw_driver ALIAS fg_hw_driver)
target_link_libraries(fg_hw_driver PUBLIC fg_dxl nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(fg_hw_driver PUBLIC FG_HW_DRIVER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

# The driver process (needs the foundation's common library and message types).
if(TARGET fg::common)
  add_executable(hw_driver apps/hw_driver_main.cpp)
  target_link_libraries(hw_driver PRIVATE fg_hw_driver fg::common CLI11::CLI11)
endif()

# Bench: bus time per cycle from the bytes on the wire, and the sustained rate against the virtual bus.
add_executable(hw_driver_bench apps/hw_driver_bench_main.cpp)
target_link_libraries(hw_driver_bench PRIVATE fg_hw_driver fg_dxl_virtual fg::common CLI11::CLI11)

# A stand-alone virtual servo bus (first-order plant) on a pty, for trying hw_driver without hardware.
add_executable(virtual_servo_bus apps/virtual_servo_bus_main.cpp)
target_link_libraries(virtual_servo_bus PRIVATE fg_dxl_virtual fg::common CLI11::CLI11)

# Long fuzzing runs of the receive path (the tests run 100,000 packets; this runs as many as asked).
add_executable(dxl_fuzz apps/dxl_fuzz_main.cpp)
target_link_libraries(dxl_fuzz PRIVATE fg_dxl_virtual CLI11::CLI11)
