# core: grain store, cells, neighbour and contact lists, integrator, parameters. No scene, SIMD or threads.
add_library(dem2d_core STATIC
  for_each_piece.cpp
  particle_store.cpp
  cell_grid.cpp
  neighbor_list.cpp
  pair_colouring.cpp
  contact_params.cpp
  velocity_verlet.cpp
  observables.cpp
  stability_guard.cpp)
target_include_directories(dem2d_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dem2d_core PUBLIC dem2d_options)
# the integrator's wrap and the rebuild test select instead of branching; GCC if-converts (and so
# vectorises) such loops only when it may assume that floating-point operations do not trap,
# which dem2d never asks them to do (results are unchanged: the same IEEE operations)
set_source_files_properties(velocity_verlet.cpp neighbor_list.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
# the kick and drift clears the forces it consumed while they are in cache; without this GCC splits
# those stores out of the loop into three memsets, i.e. three more passes over the store per step
# (callgrind: 16 instructions a grain-step in memset, called from kickAndDriftLoop)
# (GCC's flag: clang, the fuzz build's compiler, does not know it and does not split such loops)
set_property(SOURCE velocity_verlet.cpp APPEND PROPERTY COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-fno-tree-loop-distribute-patterns>")
