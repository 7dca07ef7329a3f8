# bench: Google Benchmark programs; each also runs once as a CTest smoke test with a tiny minimum time.
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE dem2d_drivers benchmark::benchmark xsimd OpenMP::OpenMP_CXX)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
target_compile_definitions(bench_step PRIVATE
  DEM2D_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  DEM2D_COMPILE_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}"
  DEM2D_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  DEM2D_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_test(NAME bench.step-smoke COMMAND bench_step --sizes=200 --threads=1,2 --benchmark_min_time=0.01
         "--benchmark_filter=-BM_step_(cell|campaign)")
set_tests_properties(bench.step-smoke PROPERTIES LABELS bench-smoke ENVIRONMENT OMP_WAIT_POLICY=passive)
# the campaign step reads a committed state: an error (a state moved away) must fail, not skip
add_test(NAME bench.campaign-step-smoke COMMAND bench_step --benchmark_min_time=0.01 "--benchmark_filter=BM_step_campaign/")
set_tests_properties(bench.campaign-step-smoke PROPERTIES LABELS bench-smoke ENVIRONMENT OMP_WAIT_POLICY=passive
                     FAIL_REGULAR_EXPRESSION "ERROR OCCURRED|cannot open" PASS_REGULAR_EXPRESSION "BM_step_campaign/")
# the A/B script on one binary against itself: a row per benchmark, with both medians and their ratio
add_test(NAME bench.ab-compare-smoke
         COMMAND ${CMAKE_SOURCE_DIR}/bench/ab_compare.sh $<TARGET_FILE:bench_step> $<TARGET_FILE:bench_step> 2
                 --sizes=200 --threads=1 --benchmark_filter=BM_rebuild_live/ --benchmark_min_time=0.01)
# (the ratio's format, not its value: on a loaded machine one round descheduled gave 129.831)
set_tests_properties(bench.ab-compare-smoke PROPERTIES LABELS bench-smoke
                     PASS_REGULAR_EXPRESSION "BM_rebuild_live/200/real_time +[0-9.]+ +[0-9.]+ +[0-9]+\\.[0-9]+")

# the time step's accuracy where the answer is exact (binary restitution, elastic-gas energy)
add_executable(numerics_accuracy numerics_accuracy.cpp)
target_link_libraries(numerics_accuracy PRIVATE dem2d_drivers fmt::fmt)

# every output of a campaign point (3 t0 of the committed state) the same on one and two threads
add_test(NAME bench.same-outputs-smoke COMMAND ${CMAKE_SOURCE_DIR}/bench/same_outputs.sh $<TARGET_FILE:dem2d> $<TARGET_FILE:dem2d> 3 1 2)
set_tests_properties(bench.same-outputs-smoke PROPERTIES LABELS bench-smoke
                     PASS_REGULAR_EXPRESSION "same outputs: 1[0-9] files over 3 t0 \\(threads 1 and 2\\)")

# the sample-interval check on a few t0: one trajectory at both intervals (the final states byte-identical)
# and a row per profile column; its verdict on 4 t0 means nothing, so only the report is checked
add_test(NAME bench.sample-interval-smoke COMMAND ${CMAKE_SOURCE_DIR}/bench/sample_interval_check.sh $<TARGET_FILE:dem2d> 4 200)
set_tests_properties(bench.sample-interval-smoke PROPERTIES LABELS bench-smoke
                     PASS_REGULAR_EXPRESSION "byte-identical \\(the sampling did not feed back\\): \\*\\*True\\*\\*.*\\| phi \\| [0-9]+ \\|")
