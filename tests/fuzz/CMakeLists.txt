# Fuzz targets, one per reader of untrusted input (libFuzzer, clang, ASan + UBSan: the `fuzz`
# preset). ctest runs each for DEM2D_FUZZ_SECONDS over the committed seed corpus and the kept
# regression inputs (label fuzz); scripts/fuzz.sh runs them for longer.
set(DEM2D_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz target runs under ctest")
# A fixed mutation seed, so that the suite's short runs explore the same inputs every time (a CI
# failure is then a change's, not the draw's); 0 draws a new seed per run, as scripts/fuzz.sh does.
set(DEM2D_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed for the ctest runs (0: random)")
set(fuzz_targets profile profile_schema campaign configuration lammps_data checkpoint resume profiles_csv)
foreach(target ${fuzz_targets})
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE dem2d_drivers)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/drivers ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_${target} PRIVATE DEM2D_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  # new inputs go to the build tree; the committed corpus and regressions are only read
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  add_test(NAME fuzz.${target}
           COMMAND fuzz_${target} -seed=${DEM2D_FUZZ_SEED} -max_total_time=${DEM2D_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -malloc_limit_mb=1024 -print_final_stats=1
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${target}-
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz
                       # no start-up timing of the SIMD kernels: under the sanitizers, and beside other work,
                       # it took longer than a unit's 10 s (fuzz.campaign, 2026-12-21)
                       ENVIRONMENT "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1;ASAN_OPTIONS=detect_leaks=1;OMP_WAIT_POLICY=passive;DEM2D_KERNEL_TIMING=off")
endforeach()
