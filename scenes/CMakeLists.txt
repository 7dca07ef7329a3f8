# scenes: one file per scene (periodic packing, Lees-Edwards, shear cell, micro-rheometer), the
# preparation of packings, the yield controller, and starting a scene from any saved state.
# Uses the engine, io and analysis.
add_library(dem2d_scenes STATIC
  scene.cpp
  scene_types.cpp
  sampled_observables.cpp
  starting_state.cpp
  packing_preparation.cpp
  periodic_packing_scene.cpp
  height_servo.cpp
  lees_edwards_scene.cpp
  yield_controller.cpp
  shear_cell_scene.cpp
  microrheometer_scene.cpp)
target_include_directories(dem2d_scenes PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dem2d_scenes PUBLIC dem2d_engine dem2d_io dem2d_analysis tomlplusplus::tomlplusplus fmt::fmt)
