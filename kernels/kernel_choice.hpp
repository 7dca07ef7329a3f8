// Which SIMD variant is fastest on this CPU, measured: the widest is not always the fastest (on
// some CPUs AVX-512 gathers cost more than AVX2's). All double variants give the same bits, so
// the choice changes the speed of a run, never its result.
#pragma once

#include <vector>

#include "kernel_table.hpp"

namespace dem2d {

struct KernelTiming {
    const ContactKernel* kernel;
    double nsPerPair;  // one sweep over the synthetic packing, best of 15 (ns per listed pair)
};

// Times every SIMD variant of these axes that runs here on a fixed synthetic packing (8192
// grains on a jittered lattice, ~40 % of listed pairs touching, moved since the list was built),
// interleaved, best of 15 rounds (a sweep's time varies by 10-20 % on a shared host). ~30 ms.
std::vector<KernelTiming> timeSimdKernels(ContactLaw law, Friction friction, Precision precision);

// The fastest of them, measured once per process and then remembered. With the environment variable
// DEM2D_KERNEL_TIMING=off, nothing is timed: the first of them in the kernel table that runs here.
// That is for the fuzz targets, whose sanitizers make the timing outlast a unit's time limit.
const ContactKernel& fastestSimdKernel(ContactLaw law, Friction friction, Precision precision);

}  // namespace dem2d
