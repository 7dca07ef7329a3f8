# analysis: coarse-grained profiles, fits and model curves. Depends only on core and Eigen.
add_library(dem2d_analysis STATIC
  slab_profiles.cpp
  profile_fits.cpp)
target_link_libraries(dem2d_analysis PUBLIC dem2d_core Eigen3::Eigen)
