# analysis: coarse-grained profiles, fits, the rheology models and the non-local solver.
# Depends only on core and Eigen.
add_library(dem2d_analysis STATIC
  block_average.cpp
  calibration.cpp
  shear_cell_analysis.cpp
  block_estimators.cpp
  stationarity.cpp
  blocking_analysis.cpp
  slab_profiles.cpp
  profile_fits.cpp
  rheology_fits.cpp
  nonlocal_linear.cpp
  nonlocal_solver.cpp
  model_estimators.cpp
  profile_table.cpp)
target_link_libraries(dem2d_analysis PUBLIC dem2d_core Eigen3::Eigen)
