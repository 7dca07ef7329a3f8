# engine: the simulation and its step pipeline (sequential, over a thread team, or as an OpenMP task graph).
# Uses kernels and core; knows no scene, no profile and no file format.
add_library(dem2d_engine STATIC
  simulation.cpp
  step_stages.cpp
  thread_team.cpp
  block_order.cpp
  stop_request.cpp)
target_include_directories(dem2d_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dem2d_engine PUBLIC dem2d_kernels OpenMP::OpenMP_CXX)
if(DEM2D_FUZZ)
  # clang 14 crashes compiling this file's OpenMP taskloop; the fuzz targets never step a
  # simulation in parallel, so there the task graph is compiled as plain sequential code
  set_source_files_properties(step_stages.cpp PROPERTIES COMPILE_OPTIONS "-fno-openmp;-Wno-unknown-pragmas")
endif()
