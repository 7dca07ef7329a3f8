# engine: the simulation and its step pipeline (sequential and as an OpenMP task graph).
# Uses kernels and core; knows no scene, no profile and no file format.
add_library(dem2d_engine STATIC
  simulation.cpp
  step_tasks.cpp)
target_include_directories(dem2d_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dem2d_engine PUBLIC dem2d_kernels OpenMP::OpenMP_CXX)
