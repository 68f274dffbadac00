# Benchmarks (Google Benchmark or p50/p99/max harnesses). Never timed unit tests: ctest only smoke-runs each one
# briefly (label bench_smoke) so they keep building and running; the figures come from running them by hand.
find_package(benchmark REQUIRED)

# pavise_add_benchmark(NAME <name> SOURCES <files...> [LIBS <libs...>] [SMOKE_ARGS <args...>])
function(pavise_add_benchmark)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS;SMOKE_ARGS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE pavise_host pavise::tables benchmark::benchmark ${B_LIBS})
  pavise_target_warnings(${B_NAME})
  if(NOT B_SMOKE_ARGS)
    set(B_SMOKE_ARGS --benchmark_min_time=0.001)
  endif()
  if(PAVISE_BUILD_TESTS)
    add_test(NAME smoke_${B_NAME} COMMAND ${B_NAME} ${B_SMOKE_ARGS})
    set_tests_properties(smoke_${B_NAME} PROPERTIES LABELS bench_smoke)
  endif()
endfunction()

# ---- benchmarks, one line each --------------------------------------------------------------------------------
pavise_add_benchmark(NAME bench_quartic SOURCES bench_quartic.cpp)
# pavise::pm (portable sin, cos, sincos, atan2, asin, acos) vs the host libm, side by side with the ratio.
pavise_add_benchmark(NAME bench_portable_math SOURCES bench_portable_math.cpp)
pavise_add_benchmark(NAME bench_collision SOURCES bench_collision.cpp LIBS fcl)
# The runtime motion check vs FCL on the same configurations, segments and planned trajectories.
pavise_add_benchmark(NAME bench_motion_check SOURCES bench_motion_check.cpp LIBS fcl)
# Analytic IK vs KDL NR_JL (TRAC-IK methodology) + Google Benchmarks of FK/IK. Full run: bench_ik (10,000 poses).
find_package(orocos_kdl REQUIRED)
find_package(kdl_parser REQUIRED)
pavise_add_benchmark(NAME bench_ik SOURCES bench_ik.cpp LIBS pavise_host ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES}
                     SMOKE_ARGS --poses 50 --benchmark_min_time=0.001)
if(PAVISE_BUILD_TESTS)
  set_tests_properties(smoke_bench_ik PROPERTIES PASS_REGULAR_EXPRESSION "comparison: 50 random reachable poses")
endif()
target_include_directories(bench_ik PRIVATE ${kdl_parser_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})
# plan_block latency p50/p99/max on the default table (a harness, not Google Benchmark: percentiles over throws).
# Both spellings of its flags work (the README writes --throws=20000); the smoke runs check the count was taken.
pavise_add_benchmark(NAME bench_plan SOURCES bench_plan.cpp SMOKE_ARGS --throws 200)
if(PAVISE_BUILD_TESTS)
  add_test(NAME smoke_bench_plan_equals COMMAND bench_plan --throws=150 --seed=2 --arc=full)
  set_tests_properties(smoke_bench_plan PROPERTIES PASS_REGULAR_EXPRESSION "200 throws of the .*right-half arc")
  set_tests_properties(smoke_bench_plan_equals PROPERTIES LABELS bench_smoke
                       PASS_REGULAR_EXPRESSION "150 throws of the .* \\(seed 2, full arc\\)")
  add_test(NAME bench_plan_refuses_unknown_flags COMMAND bench_plan --thrown=5)
  add_test(NAME bench_plan_refuses_unknown_arc COMMAND bench_plan --throws=5 --arc=left)
  set_tests_properties(bench_plan_refuses_unknown_flags bench_plan_refuses_unknown_arc PROPERTIES LABELS bench_smoke
                       WILL_FAIL TRUE)
endif()
# Retiming from a moving state: per-call p50/p99/max pass + Google Benchmarks (bar: <= 2 us per 7-joint retime).
pavise_add_benchmark(NAME bench_retiming SOURCES bench_retiming.cpp
                     SMOKE_ARGS --states=64 --rounds=1 --benchmark_min_time=0.001)
# Planner::replan latency p50/p99/max over seeded mid-motion scenarios, with outcomes and the largest counted work.
pavise_add_benchmark(NAME bench_replan SOURCES bench_replan.cpp SMOKE_ARGS --scenarios=200)
# The start-up table-integrity check (validate_table + CRC-32 of the table's data), per table: ms per call, MB/s.
pavise_add_benchmark(NAME bench_table_integrity SOURCES bench_table_integrity.cpp)
# Blocker::update latency p50/p99/max over the stereo streams of seeded throws, by what the update did (bar: p99 <= 50 us).
pavise_add_benchmark(NAME bench_blocker SOURCES bench_blocker.cpp SMOKE_ARGS --throws=5)
