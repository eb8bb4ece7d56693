# fg::planner: Alg. 1 SO3Plan (paper and fast variants) and Alg. 2 TranslationPlan, no transport.
add_library(fg_planner
  src/cases.cpp
  src/completeness.cpp
  src/fast_planner.cpp
  src/paper_planner.cpp
  src/plan.cpp
  src/rotation.cpp
  src/translation_plan.cpp
)
add_library(fg::planner ALIAS fg_planner)
target_include_directories(fg_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fg_planner PUBLIC Eigen3::Eigen PRIVATE nanoflann::nanoflann)

# Seeded completeness run over N random pairs plus the edge cases (long: not part of ctest).
add_executable(planner_completeness tools/planner_completeness.cpp)
target_link_libraries(planner_completeness PRIVATE fg::planner CLI11::CLI11)

# Times both variants on a case file (the issue's exact CLI and output).
add_executable(planner_bench tools/planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE fg::planner CLI11::CLI11)

# Writes seeded random case files for planner_bench.
add_executable(planner_cases tools/planner_cases.cpp)
target_link_libraries(planner_cases PRIVATE fg::planner CLI11::CLI11)
