# kernels: the contact law, the reference and SIMD pair kernels, walls, body forces, the kernel table.
# Uses core. Each SIMD architecture is one translation unit compiled with that architecture's flags;
# everything else stays portable (no -march=native).
add_library(dem2d_kernels STATIC
  reference_kernel.cpp
  kernel_table.cpp
  kernel_choice.cpp
  rigid_walls.cpp
  body_forces.cpp
  simd_kernel_avx2.cpp
  simd_kernel_avx512.cpp)
# DEM2D_KERNEL_ARCH names the inline namespace of the law in that TU (contact_law.hpp)
set_source_files_properties(simd_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2"
                            COMPILE_DEFINITIONS "DEM2D_KERNEL_ARCH=avx2")
# GCC 12 warns falsely inside its own AVX-512 headers (_mm512_undefined_pd / _mm256_undefined_pd
# are reported as uninitialized)
set_source_files_properties(simd_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
  "-mavx512f;-mavx512dq;-mavx512cd;-mavx512bw;-mavx512vl;-Wno-maybe-uninitialized;-Wno-uninitialized"
  COMPILE_DEFINITIONS "DEM2D_KERNEL_ARCH=avx512")
target_link_libraries(dem2d_kernels PUBLIC dem2d_core xsimd)
# the band loops select instead of branching: GCC vectorises them only when it may assume that
# floating-point operations do not trap (dem2d never enables traps; results are unchanged)
set_source_files_properties(body_forces.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
