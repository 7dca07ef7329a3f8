# drivers: the dem2d program (command line, run session, profile loading, analysis command) over
# its parts, each a library of its own with one-way dependencies:
#   engine/  the simulation and its step pipeline (kernels, core)
#   io/      the files dem2d reads and writes (engine types, core)
#   scenes/  one file per scene, starting states (engine, io, analysis)
add_custom_target(dem2d_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/version.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.hpp
  COMMENT "version.hpp: the commit being built")

add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(scenes)

# the committed calibration, built in (drivers/calibrated_mu_c.hpp); CMake reconfigures when it changes
file(READ ${CMAKE_SOURCE_DIR}/profiles/calibration/mu_c.toml DEM2D_CALIBRATION_TOML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/profiles/calibration/mu_c.toml)
configure_file(calibration_table.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/calibration_table.cpp @ONLY)

add_library(dem2d_drivers STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/calibration_table.cpp
  calibrated_mu_c.cpp
  profile_schema.cpp
  profile_loader.cpp
  profile_budget.cpp
  field_range.cpp
  stability_bounds.cpp
  tier_profile.cpp
  progress_meter.cpp
  run_command.cpp
  analyze_command.cpp
  analysis_files.cpp
  python_plots.cpp
  run_session.cpp
  run_sampling.cpp
  run_adaptive.cpp
  run_outputs.cpp
  run_checkpoint.cpp
  run_restore_checks.cpp
  verify_command.cpp
  ensemble_stats.cpp
  profile_sampling.cpp
  profile_tables.cpp
  campaign/campaign_plan.cpp
  campaign/campaign_lock.cpp
  campaign/point_state.cpp
  campaign/campaign_table.cpp
  campaign/sweep_command.cpp)
target_include_directories(dem2d_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(dem2d_drivers dem2d_version)
target_link_libraries(dem2d_drivers PUBLIC dem2d_scenes dem2d_io dem2d_engine dem2d_analysis
                      tomlplusplus::tomlplusplus fmt::fmt OpenMP::OpenMP_CXX)

add_executable(dem2d main.cpp)
target_link_libraries(dem2d PRIVATE dem2d_drivers CLI11::CLI11)
# `cmake --install build/release --prefix DIR`: a copy of the program that rebuilds never touch
# (long campaigns run from one)
install(TARGETS dem2d RUNTIME DESTINATION bin)
# the Python package (plots, readers, figures) where the installed program finds it, and a link to it
# in the build tree for the program built there (drivers/python_plots.hpp)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/python/dem2d DESTINATION share/dem2d/python PATTERN "__pycache__" EXCLUDE)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/python ${CMAKE_BINARY_DIR}/python SYMBOLIC)
