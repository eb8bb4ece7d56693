# The controller: Alg. 3 ObjectControl (library, no transport) and the fixed-rate controller process.
# The mode library (robot.mode_action) lives in modes/.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/modes/CMakeLists.txt)
  add_subdirectory(modes)
endif()

add_library(fg_modes_api INTERFACE)
add_library(fg::modes_api ALIAS fg_modes_api)
target_include_directories(fg_modes_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/modes/include)
target_link_libraries(fg_modes_api INTERFACE Eigen3::Eigen)

add_library(fg_controller src/goal.cpp src/object_control.cpp)
add_library(fg::controller ALIAS fg_controller)
target_include_directories(fg_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fg_controller PUBLIC fg::modes_api fg::common fg::lcmtypes PRIVATE fg::planner)

# Scoring from the LCM log with simulator truth (summary.json, trajectory plot and table).
add_library(fg_scoring src/scoring.cpp src/run_table.cpp src/trajectories.cpp)
add_library(fg::scoring ALIAS fg_scoring)
target_include_directories(fg_scoring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fg_scoring PUBLIC fg::controller fg::common nlohmann_json::nlohmann_json PRIVATE ${OpenCV_LIBS})
add_executable(score_run tools/score_run_main.cpp)
target_link_libraries(score_run PRIVATE fg::scoring CLI11::CLI11)
# The figures of several run folders at once (the paper's Fig. 11 table; scripts/fig11.sh).
add_executable(summarize_runs tools/summarize_runs_main.cpp)
target_link_libraries(summarize_runs PRIVATE fg::scoring CLI11::CLI11)
# Several runs' trajectories and their mean in one plot (the paper's Fig. 8a; scripts/fig8.sh).
add_executable(plot_trajectories tools/plot_trajectories_main.cpp)
target_link_libraries(plot_trajectories PRIVATE fg::scoring CLI11::CLI11)

# The controller process needs the Model Q mode library (modes/).
if(TARGET fg_modes AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/modes/include/fg/modes/model_q_modes.hpp)
  add_executable(controller controller_main.cpp)
  target_link_libraries(controller PRIVATE fg::controller fg::modes fg::modes_config CLI11::CLI11)
else()
  message(STATUS "controller: the mode library (controller/modes) is not ready; the controller process is not built")
endif()

# Perturbation schedules (a lockstep participant in --clock sim).
add_executable(fg_perturb tools/perturb_main.cpp)
target_link_libraries(fg_perturb PRIVATE fg::common CLI11::CLI11)
