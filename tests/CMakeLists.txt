# Test suites, one folder per area; ./test.sh runs them all through ctest.
add_subdirectory(common)
foreach(area IN LISTS FG_AREAS ITEMS modes e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
