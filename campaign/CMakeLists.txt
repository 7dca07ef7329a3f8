# campaign: dem2d sweep's parts: campaign plans (points with resolved profiles, checked whole), a
# point's state from its directory, the campaign's tables, the directory's lock, the scheduler of
# child dem2d processes. Uses profile and io.
add_library(dem2d_campaign STATIC
  campaign_plan.cpp
  campaign_lock.cpp
  point_state.cpp
  campaign_progress.cpp
  campaign_table.cpp
  ensemble_stats.cpp
  sweep_command.cpp)
target_include_directories(dem2d_campaign PUBLIC ${CMAKE_SOURCE_DIR} ${DEM2D_GENERATED_DIR})
add_dependencies(dem2d_campaign dem2d_version)
target_link_libraries(dem2d_campaign PUBLIC dem2d_profile dem2d_io tomlplusplus::tomlplusplus fmt::fmt)
