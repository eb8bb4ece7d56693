# Finds every dependency (all from Debian bookworm packages, see scripts/install_deps.sh) and exposes
# each as an imported target, working around the packaging quirks documented in docs/ARCHITECTURE.md.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# --- LCM 1.3.1 ships no CMake config: make imported targets by hand.
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
find_library(LCM_LIBRARY lcm REQUIRED)
find_program(LCM_GEN lcm-gen REQUIRED)
find_program(LCM_LOGGER lcm-logger)
find_program(LCM_LOGPLAYER lcm-logplayer)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(NOT TARGET fg::lcm)
  add_library(fg::lcm UNKNOWN IMPORTED)
  set_target_properties(fg::lcm PROPERTIES
    IMPORTED_LOCATION ${LCM_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${LCM_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES Threads::Threads)
endif()

# --- MuJoCo 2.2.2: its config lists a missing /usr/include/libqhull_r/ include dir; filter it out.
find_package(OpenGL REQUIRED)
find_package(mujoco REQUIRED)
get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
if(_mj_inc)
  set(_mj_inc_ok "")
  foreach(_d IN LISTS _mj_inc)
    if(EXISTS "${_d}")
      list(APPEND _mj_inc_ok "${_d}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc_ok}")
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs rgbd surface_matching)
find_package(fcl REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Java COMPONENTS Development)
