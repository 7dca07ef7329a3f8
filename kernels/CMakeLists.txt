# kernels: the contact law, the reference and fast pair kernels, the kernel table. Uses core.
add_library(dem2d_kernels STATIC
  reference_kernel.cpp
  kernel_table.cpp
  rigid_walls.cpp
  body_forces.cpp)
target_link_libraries(dem2d_kernels PUBLIC dem2d_core)
