// DEM2D_AVX2_CLONE: an AVX2 copy of a hot loop next to the portable one, chosen when the program
// loads (GCC's target_clones), so that a portable build still runs AVX2 loops where it can.
// Clang 14 cannot clone function templates; the builds that use clang (the fuzz targets) need no
// speed, so there it is nothing.
#pragma once

#if defined(__clang__)
#define DEM2D_AVX2_CLONE
#else
#define DEM2D_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#endif
