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

# the time step's accuracy where the answer is exact (binary restitution, elastic-gas energy)
add_executable(numerics_accuracy numerics_accuracy.cpp)
target_link_libraries(numerics_accuracy PRIVATE dem2d_drivers fmt::fmt)
