# fg::modes: the Model Q's safe modes (the paper's robot.mode_action()), a non-blocking executor stepped at
# the control rate from motor status and pose estimates only.
#   fg_modes       pure library used by the controller
#   fg_modes_sim   in-process lockstep rig (HandSim + executor + tracker-like pose noise) for tools/tests
#   mode_characterize   per-mode displacement, acceptance suites and the Fig. 7 regrasp characterization
add_library(fg_modes
  src/pose_tracker.cpp
  src/model_q_executor.cpp
  src/model_q_modes.cpp
)
add_library(fg::modes ALIAS fg_modes)
target_include_directories(fg_modes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fg_modes PUBLIC Eigen3::Eigen)

# Gait parameters from JSON (--gait FILE of the controller and mode_characterize); kept out of fg_modes
# so that the executor library stays free of the bus and configuration stack.
add_library(fg_modes_config src/gait_config_io.cpp)
add_library(fg::modes_config ALIAS fg_modes_config)
target_link_libraries(fg_modes_config PUBLIC fg::modes fg::common)

if(TARGET fg_sim)
  add_library(fg_modes_sim
    sim/src/sim_rig.cpp
    sim/src/characterize.cpp
    sim/src/frame_recorder.cpp
  )
  add_library(fg::modes_sim ALIAS fg_modes_sim)
  target_include_directories(fg_modes_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim/include)
  target_link_libraries(fg_modes_sim PUBLIC fg::modes fg::sim mujoco::mujoco opencv_core PRIVATE fg_sim_render ${OpenCV_LIBS})

  add_executable(mode_characterize apps/mode_characterize_main.cpp)
  target_link_libraries(mode_characterize PRIVATE fg::modes_sim fg::modes_config fg::scoring CLI11::CLI11)
  if(TARGET fg_assets)
    add_dependencies(mode_characterize fg_assets)
  endif()
endif()
