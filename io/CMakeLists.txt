# io: the files dem2d reads and writes: configurations, LAMMPS data files, checkpoints (named
# fields), snapshots for viewers, TOML and CSV outputs, atomic writes, the plots drawn through the
# Python package, and the program's exit codes. Uses the engine's types and core.
add_library(dem2d_io STATIC
  atomic_file.cpp
  configuration_file.cpp
  csv_table.cpp
  lammps_data_file.cpp
  checkpoint_file.cpp
  simulation_checkpoint.cpp
  snapshot_files.cpp
  toml_output.cpp
  python_plots.cpp)
target_include_directories(dem2d_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dem2d_io PUBLIC dem2d_engine tomlplusplus::tomlplusplus fmt::fmt)
