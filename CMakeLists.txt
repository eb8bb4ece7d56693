# Compliance-enabled finger gaiting on the Yale OpenHand Model Q: the real-time stack.
# Every process, tool, test and benchmark lands in ${CMAKE_BINARY_DIR}/bin.
cmake_minimum_required(VERSION 3.22)
project(finger_gaiting VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FG_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(FG_BUILD_TESTS "Build the GoogleTest suites" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Project-wide warning flags, applied to our own targets only (not to imported ones).
add_library(fg_warnings INTERFACE)
add_library(fg::warnings ALIAS fg_warnings)
target_compile_options(fg_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${FG_WERROR}>:-Werror>)
link_libraries(fg_warnings)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FgDependencies)

# Where code finds the project's source-tree data (models, configs) and build-tree data (generated assets).
set(FG_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(FG_BUILD_DIR ${CMAKE_BINARY_DIR})

if(FG_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(lcmtypes)
add_subdirectory(common)
# Each area is its own subdirectory; an area that is not there yet is skipped. FG_AREAS narrows a
# developer's build to some areas (the default builds all).
set(FG_AREAS "planner;sim_driver;tracker_sim;controller;hw_driver" CACHE STRING "Areas to build")
foreach(area IN LISTS FG_AREAS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
if(FG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
