# run: one run of a profile from its scene to its outputs (RunSession: phases, sampling, adaptive
# length, progress, checkpoints and their judged restore, outputs). Uses profile, scenes, io, engine.
add_library(dem2d_run STATIC
  run_session.cpp
  run_sampling.cpp
  run_adaptive.cpp
  run_outputs.cpp
  run_checkpoint.cpp
  run_restore_checks.cpp
  progress_meter.cpp
  profile_sampling.cpp
  profile_tables.cpp)
target_include_directories(dem2d_run PUBLIC ${CMAKE_SOURCE_DIR} ${DEM2D_GENERATED_DIR})
add_dependencies(dem2d_run dem2d_version)
target_link_libraries(dem2d_run PUBLIC dem2d_profile dem2d_scenes dem2d_io dem2d_engine dem2d_analysis
                      tomlplusplus::tomlplusplus fmt::fmt OpenMP::OpenMP_CXX)
