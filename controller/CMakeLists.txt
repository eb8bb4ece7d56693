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
