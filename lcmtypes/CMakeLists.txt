# The message contract. Generated C++ headers live in the build tree (never in the source tree) and are
# exposed as the header-only target fg::lcmtypes; the same types are jarred for lcm-spy.

# Explicit list (Drake habit): configure fails if it drifts from the folder.
set(FG_LCM_TYPES
  camera_preview_t
  controller_status_t
  hand_command_t
  hand_status_t
  health_t
  object_pose_t
  perturbation_t
  plan_request_t
  plan_t
  sim_ack_t
  sim_clock_t
  sim_truth_t
  task_goal_t
)
set(FG_LCM_TYPES ${FG_LCM_TYPES} PARENT_SCOPE)
file(GLOB _present RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
list(TRANSFORM _present REPLACE "\\.lcm$" "")
list(SORT _present)
set(_listed ${FG_LCM_TYPES})
list(SORT _listed)
if(NOT _present STREQUAL _listed)
  message(FATAL_ERROR "lcmtypes/CMakeLists.txt FG_LCM_TYPES (${_listed}) does not match the .lcm files (${_present})")
endif()

set(_cpp_dir ${CMAKE_BINARY_DIR}/lcmtypes/cpp)
set(_java_dir ${CMAKE_BINARY_DIR}/lcmtypes/java)
set(_hpps "")
set(_javas "")
foreach(t IN LISTS FG_LCM_TYPES)
  set(_src ${CMAKE_CURRENT_SOURCE_DIR}/${t}.lcm)
  add_custom_command(
    OUTPUT ${_cpp_dir}/fglcm/${t}.hpp
    COMMAND ${LCM_GEN} --cpp --cpp-hpath ${_cpp_dir} ${_src}
    COMMAND ${CMAKE_COMMAND} -DHEADER=${_cpp_dir}/fglcm/${t}.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/inline_constants.cmake
    DEPENDS ${_src} ${CMAKE_CURRENT_SOURCE_DIR}/inline_constants.cmake
    COMMENT "lcm-gen --cpp ${t}" VERBATIM)
  list(APPEND _hpps ${_cpp_dir}/fglcm/${t}.hpp)
  add_custom_command(
    OUTPUT ${_java_dir}/src/fglcm/${t}.java
    COMMAND ${LCM_GEN} --java --jpath ${_java_dir}/src ${_src}
    DEPENDS ${_src}
    COMMENT "lcm-gen --java ${t}" VERBATIM)
  list(APPEND _javas ${_java_dir}/src/fglcm/${t}.java)
endforeach()

add_custom_target(fg_lcmtypes_cpp DEPENDS ${_hpps})
add_library(fg_lcmtypes INTERFACE)
add_library(fg::lcmtypes ALIAS fg_lcmtypes)
add_dependencies(fg_lcmtypes fg_lcmtypes_cpp)
# SYSTEM: generated code is not ours to warn about.
target_include_directories(fg_lcmtypes SYSTEM INTERFACE ${_cpp_dir})
target_link_libraries(fg_lcmtypes INTERFACE fg::lcm)
# LCM 1.3.1's coretypes read double/float arrays through int64_t/int32_t pointers (type punning). Under
# -O2/-O3 strict aliasing lets the compiler move field writes past the encoder's reads, so a message
# filled just before publish() goes out with stale values (seen here: zeros). Everything that includes the
# generated headers must build without strict aliasing; RoundTripFields.HandCommandFieldsSurvive guards it.
target_compile_options(fg_lcmtypes INTERFACE -fno-strict-aliasing)

# The types jar for lcm-spy (scripts/lcm_spy.sh).
set(FG_TYPES_JAR ${CMAKE_BINARY_DIR}/share/java/fglcm_types.jar)
set(FG_TYPES_JAR ${FG_TYPES_JAR} PARENT_SCOPE)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  add_custom_command(
    OUTPUT ${FG_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_java_dir}/classes
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_java_dir}/classes ${CMAKE_BINARY_DIR}/share/java
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${_java_dir}/classes ${_javas}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${FG_TYPES_JAR} -C ${_java_dir}/classes .
    DEPENDS ${_javas}
    COMMENT "jar the LCM types for lcm-spy" VERBATIM)
  add_custom_target(fg_lcmtypes_jar ALL DEPENDS ${FG_TYPES_JAR})
else()
  message(WARNING "javac/jar or lcm.jar not found: the lcm-spy types jar will not be built")
endif()
