// The blocking error of a correlated series is honest: on AR(1) series with a known error of the
// mean, the pulls over many seeds are standard normal; a naive error would be ~4x too small.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include "analysis/blocking_analysis.hpp"
#include "core/random.hpp"

using namespace dem2d;

namespace {

double normal(Random& r) {
    const double u = 1 - r.uniform(), v = r.uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
}

// x_t = m + phi (x_{t-1} - m) + e_t, e_t ~ N(0, 1), started in its stationary distribution.
std::vector<double> ar1(std::size_t n, double phi, double m, Random& r) {
    std::vector<double> x(n);
    double y = normal(r) / std::sqrt(1 - phi * phi);
    for (auto& v : x) {
        y = phi * y + normal(r);
        v = m + y;
    }
    return x;
}

}  // namespace

TEST_SUITE("analysis") {
    TEST_CASE("blocking errors of AR(1) series are honest over 400 seeds (pulls standard normal)") {
        // phi = 0.95: integrated correlation time (1 + phi) / (2 (1 - phi)) = 19.5 samples; the
        // true standard error of the mean of n samples is sqrt((1 + phi) / (1 - phi) / (1 - phi^2) / n)
        // (to O(1/n)). Pull bounds as in the fit tests: 400 seeds give sampling errors of 0.05
        // (mean), 0.035 (spread), 0.023 (fraction within one error).
        const double phi = 0.95, m = 3.0;
        const std::size_t n = 1 << 16;
        const double trueError = std::sqrt((1 + phi) / (1 - phi) / (1 - phi * phi) / static_cast<double>(n));
        std::vector<double> pulls, ratios;
        double naive = 0, tau = 0;
        int converged = 0;
        for (int seed = 0; seed < 400; ++seed) {
            Random r(1000 + static_cast<std::uint64_t>(seed));
            const std::vector<double> x = ar1(n, phi, m, r);
            const BlockingEstimate b = blockingAnalysis(x);
            converged += b.converged;
            pulls.push_back((b.mean - m) / b.error);
            ratios.push_back(b.error / trueError);
            naive += b.errorByLevel.front() / trueError / 400;
            tau += b.correlationTime / 400;
        }
        const double k = static_cast<double>(pulls.size());
        const double mean = std::accumulate(pulls.begin(), pulls.end(), 0.0) / k;
        double var = 0, inside = 0;
        for (double p : pulls) var += (p - mean) * (p - mean), inside += std::abs(p) < 1;
        const double spread = std::sqrt(var / (k - 1));
        const double ratio = std::accumulate(ratios.begin(), ratios.end(), 0.0) / k;
        MESSAGE("AR(1) phi = 0.95: pull mean " << mean << ", spread " << spread << ", within 1 error " << inside / k
                                               << "; blocking error / true " << ratio << ", naive / true " << naive
                                               << ", correlation time " << tau << " samples (true 19.5)");
        CHECK(converged == 400);
        CHECK(std::abs(mean) < 0.2);
        CHECK(spread > 0.85);
        CHECK(spread < 1.15);
        CHECK(inside / k > 0.6);
        CHECK(inside / k < 0.76);
        CHECK(ratio == doctest::Approx(1.0).epsilon(0.1));  // the error itself is right on average
        CHECK(naive < 0.3);                                 // which the naive estimate is not
        CHECK(tau == doctest::Approx(19.5).epsilon(0.15));
    }

    TEST_CASE("blocking of uncorrelated data keeps the naive error -- and short series are flagged") {
        Random r(3);
        std::vector<double> x(4096);
        for (auto& v : x) v = normal(r);
        const BlockingEstimate b = blockingAnalysis(x);
        CHECK(b.converged);
        CHECK(b.error == doctest::Approx(1 / std::sqrt(4096.0)).epsilon(0.1));
        CHECK(b.level <= 2);
        const std::vector<double> shortSeries(20, 1.0);
        CHECK_FALSE(blockingAnalysis(shortSeries).converged);
    }
}
