# Runs Debian's mujoco-testxml on SCENE (in its directory, so relative assets resolve) and fails on a
# non-zero exit or any error or warning in its output.
get_filename_component(dir ${SCENE} DIRECTORY)
get_filename_component(file ${SCENE} NAME)
execute_process(COMMAND ${TESTXML} ${file} WORKING_DIRECTORY ${dir} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 50)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mujoco-testxml ${file} exited ${rc}:\n${out}\n${err}")
endif()
string(TOLOWER "${out}${err}" all)
if(all MATCHES "warning" OR all MATCHES "error")
  message(FATAL_ERROR "mujoco-testxml ${file} reported a problem:\n${out}\n${err}")
endif()
if(NOT all MATCHES "max difference")
  message(FATAL_ERROR "mujoco-testxml ${file}: unexpected output:\n${out}\n${err}")
endif()
message(STATUS "${file}: ${out}")
