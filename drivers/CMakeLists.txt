# drivers: the dem2d program, scenes, profiles, file formats and the step pipeline. Uses kernels and core.
file(READ ${CMAKE_SOURCE_DIR}/profiles/defaults.toml DEM2D_DEFAULTS_TOML)
configure_file(profile_defaults.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/profile_defaults.cpp @ONLY)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/profiles/defaults.toml)

add_library(dem2d_drivers STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/profile_defaults.cpp
  profile_loader.cpp
  simulation.cpp
  periodic_packing.cpp
  configuration_file.cpp
  atomic_file.cpp
  progress_meter.cpp
  run_command.cpp
  analyze_command.cpp
  run_session.cpp
  shear_cell_scene.cpp
  profile_sampling.cpp
  snapshot_files.cpp
  lammps_data_file.cpp
  checkpoint_file.cpp)
target_include_directories(dem2d_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(dem2d_drivers PRIVATE DEM2D_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(dem2d_drivers PUBLIC dem2d_kernels dem2d_analysis tomlplusplus::tomlplusplus fmt::fmt OpenMP::OpenMP_CXX)

add_executable(dem2d main.cpp)
target_link_libraries(dem2d PRIVATE dem2d_drivers CLI11::CLI11)
