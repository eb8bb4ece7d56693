# tracker_sim: synthetic D415 camera and render-and-compare 6D pose tracker (issue 6).
# Library fg_tracker is pure (no transport); tracker_eval measures it; tracker_sim is the LCM process.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()
if(NOT OpenCV_FOUND)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
endif()
if(NOT TARGET assimp::assimp)
  find_package(assimp REQUIRED)
endif()
if(NOT TARGET CLI11::CLI11)
  find_package(CLI11 REQUIRED)
endif()

add_library(fg_tracker STATIC
  src/camera.cpp
  src/eval_scene.cpp
  src/mesh.cpp
  src/objects.cpp
  src/rasterizer.cpp
  src/synthetic_camera.cpp
  src/tracker.cpp
)
add_library(fg::tracker ALIAS fg_tracker)
target_include_directories(fg_tracker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${OpenCV_INCLUDE_DIRS})
target_link_libraries(fg_tracker PUBLIC Eigen3::Eigen ${OpenCV_LIBS} PRIVATE assimp::assimp)
target_compile_features(fg_tracker PUBLIC cxx_std_17)

add_executable(tracker_eval apps/tracker_eval_main.cpp)
target_link_libraries(tracker_eval PRIVATE fg_tracker fg::common CLI11::CLI11)

# The simulator's generated object assets (sim_driver's make_assets) are the single source of object geometry.
if(DEFINED FG_BUILD_DIR)
  set(FG_TRACKER_ASSET_DIR ${FG_BUILD_DIR}/models/assets CACHE INTERNAL "generated object assets")
else()
  set(FG_TRACKER_ASSET_DIR ${CMAKE_BINARY_DIR}/models/assets CACHE INTERNAL "generated object assets")
endif()
target_compile_definitions(tracker_eval PRIVATE FG_TRACKER_ASSET_DIR="${FG_TRACKER_ASSET_DIR}")
if(TARGET fg_assets)
  add_dependencies(tracker_eval fg_assets)
endif()

# The LCM side: truth conversion and the per-frame node (library), and the thin process main.
if(TARGET fg::common AND TARGET fg::lcmtypes)
  add_library(fg_tracker_node STATIC src/truth_input.cpp src/tracker_node.cpp src/sample_writer.cpp)
  target_include_directories(fg_tracker_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(fg_tracker_node PUBLIC fg_tracker fg::common fg::lcmtypes)
  # tracker_sim, and tracker_replay: the tracker again on the scenes of a recorded stack run (SIM_TRUTH of
  # its run.lcmlog), scored against that truth.
  foreach(app tracker_sim tracker_replay)
    add_executable(${app} apps/${app}_main.cpp)
    target_link_libraries(${app} PRIVATE fg_tracker_node CLI11::CLI11)
    target_compile_definitions(${app} PRIVATE FG_TRACKER_ASSET_DIR="${FG_TRACKER_ASSET_DIR}")
    if(TARGET fg_assets)
      add_dependencies(${app} fg_assets)
    endif()
  endforeach()
endif()

# Per-frame cost figures (Google Benchmark).
if(TARGET benchmark::benchmark)
  add_executable(tracker_microbench bench/tracker_microbench.cpp)
  target_link_libraries(tracker_microbench PRIVATE fg_tracker benchmark::benchmark)
  target_compile_definitions(tracker_microbench PRIVATE FG_TRACKER_ASSET_DIR="${FG_TRACKER_ASSET_DIR}")
endif()
