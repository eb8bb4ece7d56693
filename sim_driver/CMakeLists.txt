# sim_driver: the simulated Model Q (MuJoCo 2.2.2) behind a Dynamixel-like servo bus.
#   fg_sim         pure library: scene loading, XM430 servo model, stepping, truth, watchdog, command filter
#   fg_sim_assets  pure library: mesh import, mass properties, convex hulls, convex decomposition, textures
#   make_assets    the asset command: writes the scenes and generated assets into ${CMAKE_BINARY_DIR}/models
#   fg_sim_node    the LCM side of the driver (subscriptions, publications, lockstep)
#   fg_sim_servo_link  the motors as Dynamixel servos on a pty (--servo-bus pty; needs hw_driver's libraries)
#   sim_driver, sim_bench, sim_render   thin process mains

set(FG_SIM_MODELS_DIR ${CMAKE_BINARY_DIR}/models)

add_library(fg_sim
  src/servo.cpp
  src/motor_command.cpp
  src/watchdog.cpp
  src/mujoco_handlers.cpp
  src/hand_sim.cpp
  src/grasp.cpp
)
add_library(fg::sim ALIAS fg_sim)
target_include_directories(fg_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fg_sim PUBLIC mujoco::mujoco)
target_compile_definitions(fg_sim PRIVATE FG_SIM_MODELS_DIR="${FG_SIM_MODELS_DIR}")

# --- asset pipeline --------------------------------------------------------------------------------------
add_library(fg_sim_assets
  assets/src/mesh.cpp
  assets/src/convex_hull.cpp
  assets/src/voxels.cpp
  assets/src/decompose.cpp
  assets/src/textures.cpp
  assets/src/object_assets.cpp
)
add_library(fg::sim_assets ALIAS fg_sim_assets)
target_include_directories(fg_sim_assets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/assets/include)
target_link_libraries(fg_sim_assets PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json opencv_core opencv_imgproc
  opencv_imgcodecs PRIVATE assimp::assimp fg::common)

add_executable(make_assets apps/make_assets_main.cpp)
target_link_libraries(make_assets PRIVATE fg_sim_assets fg::common CLI11::CLI11)

set(FG_ASSIMP_MODELS_DIR /usr/share/assimp/models CACHE PATH "Debian assimp-testmodels directory (truck, duck)")
set(FG_BUNNY_VERSION 1.0.1)
set(FG_NPM_PREFIX ${CMAKE_BINARY_DIR}/npm)
set(FG_BUNNY_MODULE ${FG_NPM_PREFIX}/node_modules/bunny/index.js)
find_program(FG_NPM npm)
add_custom_command(
  OUTPUT ${FG_BUNNY_MODULE}
  COMMAND ${CMAKE_COMMAND} -DNPM=${FG_NPM} -DPREFIX=${FG_NPM_PREFIX} -DVERSION=${FG_BUNNY_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/fetch_bunny.cmake
  COMMENT "Fetching the npm package bunny@${FG_BUNNY_VERSION}"
  VERBATIM)

file(GLOB FG_MODEL_XML CONFIGURE_DEPENDS ${FG_SOURCE_DIR}/models/*.xml)
set(FG_ASSETS_STAMP ${FG_SIM_MODELS_DIR}/assets/objects.json)
add_custom_command(
  OUTPUT ${FG_ASSETS_STAMP}
  COMMAND make_assets --out ${FG_SIM_MODELS_DIR} --models-src ${FG_SOURCE_DIR}/models
          --assimp-models ${FG_ASSIMP_MODELS_DIR} --bunny-module ${FG_BUNNY_MODULE} --optional bunny
  DEPENDS make_assets ${FG_MODEL_XML} ${FG_BUNNY_MODULE}
  COMMENT "Building simulation assets into ${FG_SIM_MODELS_DIR}"
  VERBATIM)
add_custom_target(fg_assets ALL DEPENDS ${FG_ASSETS_STAMP})

# --- offscreen rendering ---------------------------------------------------------------------------------
find_package(OpenGL REQUIRED COMPONENTS EGL)
add_library(fg_sim_render render/src/offscreen_renderer.cpp render/src/truth_replay.cpp render/src/contact_sheet.cpp)
target_include_directories(fg_sim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render/include)
target_link_libraries(fg_sim_render PUBLIC mujoco::mujoco fg_sim fg::common fg::lcmtypes opencv_core PRIVATE OpenGL::EGL opencv_imgproc)

add_executable(sim_render apps/sim_render_main.cpp)
target_link_libraries(sim_render PRIVATE fg_sim fg_sim_render CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs)
add_dependencies(sim_render fg_assets)

# Pictures of the hand in motion from a run's LCM log (launch.sh runs it after scoring).
add_executable(render_run apps/render_run_main.cpp)
target_link_libraries(render_run PRIVATE fg_sim_render fg::common fg::lcm CLI11::CLI11 opencv_core opencv_imgproc
                      opencv_imgcodecs)
add_dependencies(render_run fg_assets)

# --- the process ----------------------------------------------------------------------------------------
add_library(fg_sim_node src/driver_node.cpp src/driver_loops.cpp)
target_link_libraries(fg_sim_node PUBLIC fg_sim fg::common)

# The virtual servo bus and the configuration parser are hw_driver's (added after this area, so tested by
# the area list rather than if(TARGET)).
if("hw_driver" IN_LIST FG_AREAS AND EXISTS ${FG_SOURCE_DIR}/hw_driver/CMakeLists.txt)
  add_library(fg_sim_servo_link src/servo_link.cpp)
  target_link_libraries(fg_sim_servo_link PUBLIC fg_sim_node fg_dxl_virtual fg_hw_driver)
endif()

add_executable(sim_driver apps/sim_driver_main.cpp)
target_link_libraries(sim_driver PRIVATE fg_sim_node CLI11::CLI11)
if(TARGET fg_sim_servo_link)
  target_link_libraries(sim_driver PRIVATE fg_sim_servo_link)
  target_compile_definitions(sim_driver PRIVATE FG_SIM_SERVO_BUS=1)
endif()
add_dependencies(sim_driver fg_assets)

add_executable(sim_bench apps/sim_bench_main.cpp)
target_link_libraries(sim_bench PRIVATE fg_sim fg::common CLI11::CLI11)
add_dependencies(sim_bench fg_assets)
