// The error of the mean of a correlated time series by blocking (Flyvbjerg & Petersen, J. Chem.
// Phys. 91, 461 (1989)), with the blocking level chosen automatically by Jonsson's test
// (Phys. Rev. E 98, 043304 (2018)): the series is halved by averaging neighbours until the
// blocks are uncorrelated by a chi-square test on their lag-1 autocovariances, then halved twice
// more (see the source: the test's level still leaves the error a few per cent low).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace dem2d {

struct BlockingEstimate {
    double mean = 0;
    double error = 0;             // standard error of the mean at the chosen level
    double correlationTime = 0;   // integrated, in samples: (error^2 n / variance - 1) / 2
    std::size_t samples = 0;      // used: the largest power of two in the series, its most recent samples
    std::size_t level = 0;        // halvings applied at the chosen level
    std::size_t levels = 0;       // halvings possible (log2 samples)
    bool converged = false;       // the test accepted a level with at least 16 blocks left
    std::vector<double> errorByLevel;  // the naive error after each number of halvings
};

// Needs at least 32 samples (converged = false below). The most recent 2^d samples are used.
BlockingEstimate blockingAnalysis(std::span<const double> series);

}  // namespace dem2d
