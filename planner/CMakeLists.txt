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
target_link_libraries(planner_completeness PRIVATE fg::planner fg::common CLI11::CLI11)

# Times both variants on a case file (the issue's exact CLI and output).
add_executable(planner_bench tools/planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE fg::planner fg::common CLI11::CLI11)

# Writes seeded random case files for planner_bench.
add_executable(planner_cases tools/planner_cases.cpp)
target_link_libraries(planner_cases PRIVATE fg::planner fg::common CLI11::CLI11)

# fg::planner_service: plan_request_t -> plan_t (validation, both algorithms, the reply); still no
# transport, so tests drive it directly.
add_library(fg_planner_service src/service.cpp)
add_library(fg::planner_service ALIAS fg_planner_service)
target_link_libraries(fg_planner_service PUBLIC fg::planner fg::lcmtypes PRIVATE fg::common)

# fg::planner_node: the LCM transport of the service (subscribe PLAN_REQUEST, reply on PLAN).
add_library(fg_planner_node src/node.cpp)
add_library(fg::planner_node ALIAS fg_planner_node)
target_link_libraries(fg_planner_node PUBLIC fg::planner_service fg::common)

# The planner process (PLAN_REQUEST -> PLAN).
add_executable(planner planner_main.cpp)
target_link_libraries(planner PRIVATE fg::planner_node CLI11::CLI11)

# Google Benchmark: both variants and the LCM request/reply round trip (prints its p99).
add_executable(planner_microbench bench/planner_microbench.cpp)
target_link_libraries(planner_microbench PRIVATE fg::planner_node benchmark::benchmark)
