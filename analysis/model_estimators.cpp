// Estimators on model profiles.
#include "model_estimators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>


namespace dem2d {

namespace {

// u at x on the grid by linear interpolation (x inside the grid).
double at(std::span<const double> z, std::span<const double> u, double x) {
    const auto it = std::upper_bound(z.begin(), z.end(), x);
    const auto k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - z.begin(), 1, static_cast<std::ptrdiff_t>(z.size()) - 1));
    const double t = (x - z[k - 1]) / (z[k] - z[k - 1]);
    return u[k - 1] + t * (u[k] - u[k - 1]);
}

}  // namespace

std::vector<double> slabMeans(std::span<const double> zModel, std::span<const double> uModel,
                              std::span<const double> centres, double width) {
    if (zModel.size() != uModel.size() || zModel.size() < 2) throw std::invalid_argument("slabMeans: a grid of 2 points or more");
    std::vector<double> out;
    for (const double c : centres) {
        const double a = c - 0.5 * width, b = c + 0.5 * width;
        if (a < zModel.front() || b > zModel.back()) {
            out.push_back(std::nan(""));
            continue;
        }
        // the trapezoidal rule over [a, b] with the grid's points inside and the ends interpolated
        double integral = 0, zPrevious = a, uPrevious = at(zModel, uModel, a);
        for (std::size_t k = 0; k < zModel.size(); ++k) {
            if (zModel[k] <= a || zModel[k] >= b) continue;
            integral += 0.5 * (uPrevious + uModel[k]) * (zModel[k] - zPrevious);
            zPrevious = zModel[k], uPrevious = uModel[k];
        }
        integral += 0.5 * (uPrevious + at(zModel, uModel, b)) * (b - zPrevious);
        out.push_back(integral / width);
    }
    return out;
}

BandEstimates bandEstimates(std::span<const double> z, std::span<const double> ux, const BandWindows& w) {
    BandEstimates e;
    e.gammadotM = windowSlope(z, ux, 0.0, w.core);
    e.gammadotBeside = windowSlope(z, ux, w.besideLow, w.besideHigh);
    e.rEdge = std::abs(e.gammadotBeside) / std::abs(e.gammadotM);
    return e;
}

LinearProfile linearVelocityProfile(const MicroRheometerGeometry& g, JoinCondition join, std::size_t pointsPerD) {
    // three smooth pieces, [-(H_m + H_b), -H_m], [-H_m, H_m], [H_m, H_m + H_b]: the fluidity's rate jumps at
    // the band's edges, so each piece is integrated with its own one-sided rates there (trapezoidal rule)
    const double half = g.hM + g.hB;
    const double breaks[] = {-half, -g.hM, g.hM, half};
    LinearProfile p;
    double u = 0;
    for (int piece = 0; piece < 3; ++piece) {
        const double a = breaks[piece], b = breaks[piece + 1];
        const auto n = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil((b - a) * static_cast<double>(pointsPerD))));
        const double inside = 1e-9 * (b - a);  // the piece's own side of a jump
        auto rate = [&](double z) { return linearShearRate(g, join, 1.0, std::clamp(z, a + inside, b - inside)); };
        double previous = rate(a);
        if (piece == 0) p.z.push_back(a), p.ux.push_back(u);
        for (std::size_t k = 1; k <= n; ++k) {
            const double z = a + (b - a) * static_cast<double>(k) / static_cast<double>(n), r = rate(z);
            u += 0.5 * (previous + r) * (b - a) / static_cast<double>(n);
            previous = r;
            if (k == n && piece < 2) continue;  // the next piece's first point is this one
            p.z.push_back(z), p.ux.push_back(u);
        }
        if (piece < 2) p.z.push_back(b), p.ux.push_back(u);
    }
    const double middle = at(p.z, p.ux, 0.0);
    for (double& v : p.ux) v -= middle;
    return p;
}

}  // namespace dem2d
