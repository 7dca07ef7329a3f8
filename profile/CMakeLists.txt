# profile: a run profile read and checked: the schema (every key once), the loader, the tiers, the
# stability map's warnings, the committed calibration's mu_c (built in), the budget of what a profile
# asks of the machine. Uses the scenes' settings and registry, the kernel table, io's TOML.
file(READ ${CMAKE_SOURCE_DIR}/profiles/calibration/mu_c.toml DEM2D_CALIBRATION_TOML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/profiles/calibration/mu_c.toml)
configure_file(calibration_table.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/calibration_table.cpp @ONLY)
add_library(dem2d_profile STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/calibration_table.cpp
  calibrated_mu_c.cpp
  profile_schema.cpp
  profile_loader.cpp
  profile_budget.cpp
  field_range.cpp
  stability_bounds.cpp
  tier_profile.cpp)
target_include_directories(dem2d_profile PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dem2d_profile PUBLIC dem2d_scenes dem2d_io dem2d_kernels dem2d_analysis tomlplusplus::tomlplusplus fmt::fmt)
