# fg::common: the pieces every process shares (bus, safe subscription, validators, fixed-rate loop,
# clocks and lockstep, configuration, health, logging, geometry helpers, the channel table).
add_library(fg_common
  src/bus.cpp
  src/channels.cpp
  src/clock.cpp
  src/config.cpp
  src/cube_faces.cpp
  src/health.cpp
  src/lockstep.cpp
  src/log.cpp
  src/main_guard.cpp
  src/parse.cpp
  src/rate_loop.cpp
  src/realtime.cpp
  src/shutdown.cpp
  src/validate.cpp
)
add_library(fg::common ALIAS fg_common)
target_include_directories(fg_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fg_common PUBLIC fg::lcmtypes fg::lcm Eigen3::Eigen CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(fg_common PUBLIC
  FG_SOURCE_DIR="${FG_SOURCE_DIR}"
  FG_BUILD_DIR="${FG_BUILD_DIR}")

# Prints the channel table as markdown (docs/ARCHITECTURE.md holds the same table; a test compares them).
add_executable(fg_channels tools/channels_main.cpp)
target_link_libraries(fg_channels PRIVATE fg::common)

add_executable(fg_bus_probe tools/bus_probe_main.cpp)
target_link_libraries(fg_bus_probe PRIVATE fg::common CLI11::CLI11)
