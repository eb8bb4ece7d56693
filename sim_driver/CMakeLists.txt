# sim_driver: the simulated Model Q (MuJoCo 2.2.2) behind a Dynamixel-like servo bus.
#   fg_sim         pure library: scene loading, XM430 servo model, stepping, truth, watchdog, command filter
#   fg_sim_assets  pure library: mesh import, mass properties, convex hulls, convex decomposition, textures
#   make_assets    the asset command: writes the scenes and generated assets into ${CMAKE_BINARY_DIR}/models
#   fg_sim_node    the LCM side of the driver (subscriptions, publications, lockstep)
#   sim_driver, sim_bench, sim_render   thin process mains

set(FG_SIM_MODELS_DIR ${CMAKE_BINARY_DIR}/models)

add_library(fg_sim
  src/servo.cpp
  src/motor_command.cpp
  src/watchdog.cpp
  src/mujoco_handlers.cpp
  src/hand_sim.cpp
)
add_library(fg::sim ALIAS fg_sim)
target_include_directories(fg_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fg_sim PUBLIC mujoco::mujoco)
target_compile_definitions(fg_sim PRIVATE FG_SIM_MODELS_DIR="${FG_SIM_MODELS_DIR}")
