# tests: one doctest executable; TEST_SUITE names become CTest labels (unit, physics, slow, ...).
include(doctest)
add_executable(dem_tests
  test_main.cpp
  test_binary_collision.cpp
  test_conservation.cpp
  test_contact_history.cpp
  test_neighbor_list.cpp
  test_profile_loader.cpp
  test_configuration_file.cpp
  test_extremes.cpp
  test_reproducibility.cpp
  test_thread_team.cpp
  test_shear_cell.cpp
  test_restart.cpp
  test_output_files.cpp
  test_kernel_variants.cpp
  test_rheology_analysis.cpp
  test_analyze_command.cpp
  test_starting_states.cpp
  test_servos.cpp
  test_blocking_analysis.cpp
  test_campaign.cpp
  test_numerics_accuracy.cpp
  test_tiers.cpp
  test_rotation_free.cpp
  test_time_step_independence.cpp
  test_time_resolved.cpp
  test_contact_law.cpp
  test_verify.cpp
  test_fuzz_regressions.cpp
  test_hostile_inputs.cpp
  test_operations.cpp
  test_stage_access.cpp
  test_sampled_observables.cpp)
target_link_libraries(dem_tests PRIVATE dem2d_drivers doctest::doctest OpenMP::OpenMP_CXX)
target_include_directories(dem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dem_tests PRIVATE DEM2D_SOURCE_DIR="${CMAKE_SOURCE_DIR}" DEM2D_BINARY="$<TARGET_FILE:dem2d>")
add_dependencies(dem_tests dem2d)  # the sweep tests run the program
# passive waiting: OpenMP threads must not spin on a 2-core machine shared by parallel tests
doctest_discover_tests(dem_tests ADD_LABELS 1 PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
# every case must get its suite as a label (the presets filter by it): check_labels.py says why not
add_test(NAME ctest.labels COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_labels.py ${CMAKE_CTEST_COMMAND}
                                   ${CMAKE_BINARY_DIR})
set_tests_properties(ctest.labels PROPERTIES LABELS unit)

# the folders are the layers: no include points upward (ARCHITECTURE.md)
add_test(NAME layers.no-upward-include COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_SOURCE_DIR})
set_tests_properties(layers.no-upward-include PROPERTIES LABELS unit)

# driver smoke tests: the dem2d program end to end
add_test(NAME driver.run COMMAND dem2d run ${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml --quiet
         --out ${CMAKE_CURRENT_BINARY_DIR}/smoke-run)
# DEM2D_KERNEL_TIMING=off (the fuzz targets' setting): no start-up timing, the table's first SIMD
# variant that runs here, which is AVX2 on every host that runs SIMD at all (AVX-512 hosts run it too)
add_test(NAME driver.kernel-timing-off COMMAND dem2d run ${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml --set numerics.kernel=simd
         --out ${CMAKE_CURRENT_BINARY_DIR}/smoke-untimed)
set_tests_properties(driver.kernel-timing-off PROPERTIES ENVIRONMENT DEM2D_KERNEL_TIMING=off
                     PASS_REGULAR_EXPRESSION "kernel hooke\\.coulomb\\.simd-avx2")
add_test(NAME driver.profile COMMAND dem2d profile ${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml --set contact.friction=0)
set_tests_properties(driver.profile PROPERTIES PASS_REGULAR_EXPRESSION "friction = 0")
add_test(NAME driver.bad-profile COMMAND dem2d profile ${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml --set contact.kn=-1)
set_tests_properties(driver.bad-profile PROPERTIES WILL_FAIL TRUE)
add_test(NAME driver.restart-from-configuration COMMAND dem2d run ${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml --quiet
         --set scene.initial_configuration=${CMAKE_CURRENT_BINARY_DIR}/smoke-run/final.config
         --out ${CMAKE_CURRENT_BINARY_DIR}/smoke-restart)
set_tests_properties(driver.restart-from-configuration PROPERTIES DEPENDS driver.run)
# a disk that refuses a write: exit 6 (I/O failure) with the system's reason, not 1 (bad input)
add_test(NAME driver.io-failure-exit-code
         COMMAND sh -c "'$<TARGET_FILE:dem2d>' run '${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml' --quiet --out /dev/null/run; test $? -eq 6")
add_test(NAME driver.io-failure-message COMMAND dem2d run ${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml --quiet --out /dev/null/run)
set_tests_properties(driver.io-failure-message PROPERTIES PASS_REGULAR_EXPRESSION "Not a directory.*exit 6: I/O failure")
set_tests_properties(driver.io-failure-exit-code driver.io-failure-message PROPERTIES LABELS driver-smoke)
# any command-line failure is exit 2 (dem2d exit-codes), never CLI11's own numbers (105, 106, 109...);
# --help and --version exit 0
add_test(NAME driver.bad-command-line-exit-code
         COMMAND sh -c "d='$<TARGET_FILE:dem2d>'; \"$d\" analyze /nonexistent/run 2>/dev/null; a=$?; \"$d\" run --no-such-option 2>/dev/null; b=$?; \"$d\" 2>/dev/null; c=$?; \"$d\" run --help >/dev/null; h=$?; \"$d\" --version >/dev/null; v=$?; echo $a $b $c $h $v; test \"$a $b $c $h $v\" = '2 2 2 0 0'")
set_tests_properties(driver.bad-command-line-exit-code PROPERTIES LABELS driver-smoke)
set_tests_properties(driver.run driver.kernel-timing-off driver.profile driver.bad-profile driver.restart-from-configuration
                     PROPERTIES LABELS driver-smoke)
add_test(NAME driver.sigterm-checkpoint
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signal_checkpoint.sh $<TARGET_FILE:dem2d>
                 ${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml ${CMAKE_CURRENT_BINARY_DIR}/sigterm-run)
set_tests_properties(driver.sigterm-checkpoint PROPERTIES LABELS driver-smoke)
add_test(NAME driver.sigkill-wall-time
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_checkpoint_time.sh $<TARGET_FILE:dem2d>
                 ${CMAKE_CURRENT_SOURCE_DIR}/smoke.toml ${CMAKE_CURRENT_BINARY_DIR}/sigkill-run)
set_tests_properties(driver.sigkill-wall-time PROPERTIES LABELS driver-smoke)

# determinism matrix: each thread count against one thread (the tests compare OMP_NUM_THREADS threads
# with 1), under OMP_NUM_THREADS = 2, 3 and 4
foreach(threads 2 3 4)
  # the thread team's own tests at this many threads too (label determinism: the tsan preset runs them)
  add_test(NAME determinism.thread-team-omp-${threads} COMMAND dem_tests "-sf=*test_thread_team.cpp")
  set_tests_properties(determinism.thread-team-omp-${threads} PROPERTIES
                       ENVIRONMENT "OMP_NUM_THREADS=${threads};OMP_WAIT_POLICY=passive" LABELS determinism)
  add_test(NAME determinism.omp-${threads} COMMAND dem_tests "-tc=*any thread count*")
  set_tests_properties(determinism.omp-${threads} PROPERTIES
                       ENVIRONMENT "OMP_NUM_THREADS=${threads};OMP_WAIT_POLICY=passive" LABELS determinism)
endforeach()
# under ThreadSanitizer (the tsan preset), a check of the checker: a deliberate race in the team's
# pieces must be reported (the probe is skipped in every other build)
if(CMAKE_CXX_FLAGS MATCHES "sanitize=thread")
  add_test(NAME determinism.tsan-sees-a-race COMMAND dem_tests "-tc=probe for ThreadSanitizer*" --no-skip)
  set_tests_properties(determinism.tsan-sees-a-race PROPERTIES LABELS determinism
                       PASS_REGULAR_EXPRESSION "ThreadSanitizer: data race")
endif()

# dem2d analyze from the command line, on copies of the committed results (it writes next to the data)
add_test(NAME driver.analyze
         COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/analyze-cli' && mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/analyze-cli' && cp -r '${CMAKE_SOURCE_DIR}/docs/results/shear_cell_Yb0.9' '${CMAKE_SOURCE_DIR}/docs/results/microrheometer' '${CMAKE_CURRENT_BINARY_DIR}/analyze-cli/' && '$<TARGET_FILE:dem2d>' analyze '${CMAKE_CURRENT_BINARY_DIR}/analyze-cli/shear_cell_Yb0.9' '${CMAKE_CURRENT_BINARY_DIR}/analyze-cli/microrheometer' --mu-c 0.27 --mu-2 0.65 --i0 0.3 --no-plots")
set_tests_properties(driver.analyze PROPERTIES LABELS driver-smoke
                     PASS_REGULAR_EXPRESSION "shear_cell_Yb0.9: non-local model converged")
add_test(NAME driver.analyze-bad-boundary
         COMMAND dem2d analyze ${CMAKE_SOURCE_DIR}/docs/results/shear_cell_Yb0.9 --wall-boundary sticky --no-plots)
set_tests_properties(driver.analyze-bad-boundary PROPERTIES LABELS driver-smoke WILL_FAIL TRUE)

# LAMMPS reads what dem2d writes and dem2d reads what LAMMPS writes (installs Debian's lammps if
# missing; skipped, saying why, where it cannot)
add_test(NAME lammps.roundtrip
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lammps_roundtrip.sh $<TARGET_FILE:dem2d> ${CMAKE_CURRENT_BINARY_DIR}/lammps-roundtrip)
set_tests_properties(lammps.roundtrip PROPERTIES LABELS lammps SKIP_RETURN_CODE 77)
# mu(I) and phi(I) of the Hertz law side by side with LAMMPS at fixed volume from one state (issue 27;
# ~3 min on a free core, ~10 beside a campaign; the full study: lammps_rheology.sh DEM2D WORK full, docs/contact_laws.md)
add_test(NAME lammps.rheology_hertz
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lammps_rheology.sh $<TARGET_FILE:dem2d> ${CMAKE_CURRENT_BINARY_DIR}/lammps-rheology)
set_tests_properties(lammps.rheology_hertz PROPERTIES LABELS "lammps;slow" SKIP_RETURN_CODE 77)

# campaigns: a sweep stopped by SIGTERM resumes to the same campaign.csv; the emitted plan runs
# under GNU parallel and under a single-node Slurm (each installs what it needs, or is skipped
# saying why)
add_test(NAME sweep.sigterm-resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_signal.sh $<TARGET_FILE:dem2d>
                 ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/tiny.toml ${CMAKE_CURRENT_BINARY_DIR}/sweep-signal)
set_tests_properties(sweep.sigterm-resume PROPERTIES LABELS driver-smoke)
# a sweep never removes what it did not write, refuses a second sweep, dies with its points'
# checkpoints, keeps a checkpoint through a full disk (issue 39)
add_test(NAME sweep.safety
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_safety.sh $<TARGET_FILE:dem2d> ${CMAKE_CURRENT_SOURCE_DIR}/campaigns
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep-safety)
set_tests_properties(sweep.safety PROPERTIES LABELS driver-smoke TIMEOUT 300)
add_test(NAME sweep.gnu-parallel
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_engines.sh parallel $<TARGET_FILE:dem2d>
                 ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/tiny.toml ${CMAKE_CURRENT_BINARY_DIR}/sweep-parallel)
set_tests_properties(sweep.gnu-parallel PROPERTIES LABELS parallel SKIP_RETURN_CODE 77)
add_test(NAME sweep.slurm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_engines.sh slurm $<TARGET_FILE:dem2d>
                 ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/tiny.toml ${CMAKE_CURRENT_BINARY_DIR}/sweep-slurm)
set_tests_properties(sweep.slurm PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600)

# the benchmark dashboard in a real browser (headless Chromium): loads clean, every panel drawn,
# summary numbers equal the JSON's, malformed or foreign JSON refused
add_test(NAME dashboard.browser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_browser.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dashboard-browser)
set_tests_properties(dashboard.browser PROPERTIES LABELS browser)

# the Python package (python/dem2d): its tests (pytest: the models equal to the C++ on the committed
# points, the compact copy, the readers, ASE and VTK opening the snapshots, dem2d analyze on a fixture
# run against the package's own side fits) and its types (mypy, Debian's)
add_test(NAME python.pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
set_tests_properties(python.pytest PROPERTIES LABELS "python;paper" WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;DEM2D_BINARY=$<TARGET_FILE:dem2d>;DEM2D_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/python-tests")
add_test(NAME python.mypy COMMAND /usr/bin/python3 -m mypy --strict --config-file ${CMAKE_SOURCE_DIR}/python/pyproject.toml
                                  --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/mypy-cache ${CMAKE_SOURCE_DIR}/python/dem2d)
set_tests_properties(python.mypy PROPERTIES LABELS python)

# the studies (studies/: the paper reproduction, the decisive campaign, the speed-accuracy study, LAMMPS's
# rheology; the model side has its own test below): their tests and their types, on the library
add_test(NAME studies.pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider --import-mode=importlib
                                     --ignore=${CMAKE_SOURCE_DIR}/studies/model_side ${CMAKE_SOURCE_DIR}/studies)
set_tests_properties(studies.pytest PROPERTIES LABELS "python;paper" WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python:${CMAKE_SOURCE_DIR};DEM2D_BINARY=$<TARGET_FILE:dem2d>;DEM2D_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/studies-tests")
add_test(NAME studies.mypy COMMAND /usr/bin/python3 -m mypy --config-file ${CMAKE_SOURCE_DIR}/python/pyproject.toml
                                   --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/mypy-cache-studies
                                   -p studies.paper -p studies.decisive -p studies.speed_accuracy -p studies.lammps_rheology)
set_tests_properties(studies.mypy PROPERTIES LABELS python WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     ENVIRONMENT "MYPYPATH=${CMAKE_SOURCE_DIR}/python:${CMAKE_SOURCE_DIR}")
# the model-side study's scripts import one another by file (they are run as scripts, not as a package)
add_test(NAME studies.mypy-model-side COMMAND /usr/bin/python3 -m mypy --config-file ${CMAKE_SOURCE_DIR}/python/pyproject.toml
                                             --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/mypy-cache-model-side
                                             ${CMAKE_SOURCE_DIR}/studies/model_side/model_side.py
                                             ${CMAKE_SOURCE_DIR}/studies/model_side/experiments.py
                                             ${CMAKE_SOURCE_DIR}/studies/model_side/report.py)
set_tests_properties(studies.mypy-model-side PROPERTIES LABELS python WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     ENVIRONMENT "MYPYPATH=${CMAKE_SOURCE_DIR}/python:${CMAKE_SOURCE_DIR}")

# issue 40's model side (studies/model_side): the verdicts and the results page's first table recomputed
# from the committed CSVs, the per-run model numbers recomputed by the built program
add_test(NAME paper.model-side COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/studies/model_side)
set_tests_properties(paper.model-side PROPERTIES LABELS paper WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python:${CMAKE_SOURCE_DIR};DEM2D_BINARY=$<TARGET_FILE:dem2d>")

# the paper's figures from the committed campaigns: the package's side fits, Eq. 5 and its exact form
# equal dem2d analyze's numbers for every committed point, and every figure is written
add_test(NAME paper.figures
         COMMAND sh -c "/usr/bin/python3 -m studies.paper.paper_figures --check && rm -rf '${CMAKE_CURRENT_BINARY_DIR}/paper-figures' && /usr/bin/python3 -m studies.paper.paper_figures --out '${CMAKE_CURRENT_BINARY_DIR}/paper-figures' && for f in fig1c_ell fig3a_linearity fig3b_collapse fig3c_band_width fig3d_rate_vs_Ym fig4_profiles fig5_R; do test -s '${CMAKE_CURRENT_BINARY_DIR}/paper-figures/'$f.png && test -s '${CMAKE_CURRENT_BINARY_DIR}/paper-figures/'$f.csv || exit 1; done")
set_tests_properties(paper.figures PROPERTIES LABELS paper WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python:${CMAKE_SOURCE_DIR}")

# the manual (issue 43): built with warnings as errors (the fixture the others need); its reference
# holds every profile key, command, option, exit code, summary entry, run file and Python module the
# program has (docs/check_reference.py, from the program and runs of its own); every command of
# Getting started and the how-to pages runs (docs/run_tutorials.py); the index and a reference page
# open in headless Chromium with no console message
add_test(NAME docs.manual COMMAND ${CMAKE_SOURCE_DIR}/scripts/build_manual.sh $<TARGET_FILE:dem2d> ${CMAKE_CURRENT_BINARY_DIR}/manual/html)
set_tests_properties(docs.manual PROPERTIES LABELS docs FIXTURES_SETUP manual TIMEOUT 300)
add_test(NAME docs.reference-complete
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/docs/check_reference.py $<TARGET_FILE:dem2d> ${CMAKE_CURRENT_BINARY_DIR}/manual/html)
set_tests_properties(docs.reference-complete PROPERTIES LABELS docs FIXTURES_REQUIRED manual)
add_test(NAME docs.tutorials COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/docs/run_tutorials.py $<TARGET_FILE:dem2d> ${CMAKE_CURRENT_BINARY_DIR}/tutorials)
set_tests_properties(docs.tutorials PROPERTIES LABELS docs TIMEOUT 600)
add_test(NAME docs.browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/manual_browser.sh ${CMAKE_CURRENT_BINARY_DIR}/manual/html ${CMAKE_CURRENT_BINARY_DIR}/manual-browser)
set_tests_properties(docs.browser PROPERTIES LABELS "docs;browser" FIXTURES_REQUIRED manual)
add_test(NAME docs.readme COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_readme.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs.readme PROPERTIES LABELS docs)
