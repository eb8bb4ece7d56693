# Test suites, one folder per area; ./test.sh runs them all through ctest.
add_subdirectory(common)
set(_test_dirs ${FG_AREAS})
if("controller" IN_LIST FG_AREAS)
  list(APPEND _test_dirs modes)  # the mode library is part of the controller area
endif()
foreach(area IN LISTS _test_dirs ITEMS e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
