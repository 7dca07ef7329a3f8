# engine: the simulation and its step pipeline (in order, on one thread or over a thread team).
# Uses kernels and core; knows no scene, no profile and no file format.
add_library(dem2d_engine STATIC
  simulation.cpp
  step_stages.cpp
  thread_team.cpp
  block_order.cpp
  stop_request.cpp)
target_include_directories(dem2d_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dem2d_engine PUBLIC dem2d_kernels OpenMP::OpenMP_CXX)
