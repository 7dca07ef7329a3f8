// Slab profiles: exact disk areas per slab, kinetic and branch-distributed contact stress, block averages.
#include "slab_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace dem2d {

namespace {

// The part of a unit disk below t (its centre at 0), t in [-1, 1]: the formula of every area here.
double unitDiskBelow(double t) { return t * std::sqrt(1 - t * t) + std::asin(t) + 0.5 * std::numbers::pi; }

// The formula's values at the clamps, computed by it once at run time (a volatile argument keeps the
// compiler from folding them another way): a boundary that misses the disk costs no asin.
double unitDiskBelowAt(double t) {
    volatile double v = t;
    return unitDiskBelow(v);
}
const double c_belowNone = unitDiskBelowAt(-1.0), c_belowAll = unitDiskBelowAt(1.0);

// std::floor's value as an integer, in a few instructions (the portable build has no floor
// instruction): below 2^52 in magnitude the truncation is exact and one step down corrects a negative
// fraction; beyond, a double is an integer already; NaN goes to std::floor. (-0.0 gives +0.0: the same
// integer, which is all its callers use.)
double floorOf(double x) {
    if (!(std::abs(x) < 0x1p52)) return std::floor(x);
    const double t = static_cast<double>(static_cast<std::int64_t>(x));
    return t > x ? t - 1 : t;
}

}  // namespace

double diskAreaBelow(double zc, double r, double h) {
    const double t = std::clamp((h - zc) / r, -1.0, 1.0);
    return r * r * (t == -1.0 ? c_belowNone : t == 1.0 ? c_belowAll : unitDiskBelow(t));
}

double diskAreaBetween(double zc, double r, double a, double b) { return diskAreaBelow(zc, r, b) - diskAreaBelow(zc, r, a); }

SlabProfiles::SlabProfiles(double zMin, double width, std::size_t count, double lx, std::size_t blocks,
                           std::size_t samplesPerBlock)
    : zMin_(zMin), width_(width), count_(count), lx_(lx), blocks_(blocks), samplesPerBlock_(samplesPerBlock),
      sums_(count * c_fieldCount, 0.0) {
    if (!(width > 0) || count == 0 || blocks < 2 || samplesPerBlock == 0)
        throw std::invalid_argument("slab profiles need a positive width, slabs, >= 2 blocks and samples per block");
}

namespace {

// The slab grid of a sample, by value: its bounds then stay in registers while the sums are written
// (members read through `this` might alias the sums, and would be loaded again after every write).
struct SlabGrid {
    double zMin, width;
    std::size_t count;
    double zPeriod;  // > 0: a doubly periodic box, heights and branch vectors wrap
    double* sums;    // count * c_fieldCount

    double& sum(std::size_t slab, SlabProfiles::Field f) const { return sums[slab * SlabProfiles::c_fieldCount + f]; }

    double wrapped(double z) const {
        if (zPeriod > 0) z -= zPeriod * std::floor((z - zMin) / zPeriod);
        return z;
    }

    // floor(q) >= 0 exactly when q >= 0, floor(q) < count exactly when q < count (an integer), and on
    // [0, count) floor is the truncation: the slab of floor's formula without the floor (the portable
    // SSE2 build has no instruction for it, and a sample takes ~10 000 slab indices)
    long slabOf(double z) const {
        const double q = (z - zMin) / width;
        return q >= 0 && q < static_cast<double>(count) ? static_cast<long>(q) : -1;  // NaN: no slab
    }
};

// A free grain at z (relative to the origin, wrapped): its area in each slab it touches (and in its
// periodic images), and its mass, momentum, kinetic tensor and diameter in the slab of its centre.
void addGrain(const SlabGrid g, const ParticleStore& s, std::size_t k, double z) {
    using F = SlabProfiles::Field;
    const double zMax = g.zMin + g.width * static_cast<double>(g.count), r = s.radius[k];
    const double images[3] = {0.0, g.zPeriod, -g.zPeriod};
    for (int im = 0; im < (g.zPeriod > 0 ? 3 : 1); ++im) {
        const double zc = z + images[im];
        if (zc + r < g.zMin || zc - r > zMax) continue;
        const long first = std::max(0L, g.slabOf(std::max(zc - r, g.zMin)));
        const long last = g.slabOf(std::min(zc + r, zMax - 1e-12 * g.width));
        // diskAreaBetween(zc, r, a, a + width) slab by slab, the area below a slab's lower boundary
        // taken from the slab beneath where the two boundaries are the same number (bitwise the
        // same sums: the same function of the same arguments)
        double shared = std::numeric_limits<double>::quiet_NaN(), belowShared = 0;
        for (long j = first; j >= 0 && j <= last; ++j) {
            const double a = g.zMin + static_cast<double>(j) * g.width, b = a + g.width;
            const double belowA = a == shared ? belowShared : diskAreaBelow(zc, r, a);
            belowShared = diskAreaBelow(zc, r, b);
            shared = b;
            g.sum(static_cast<std::size_t>(j), F::c_area) += belowShared - belowA;
        }
    }
    const long slab = g.slabOf(z);
    if (slab < 0) return;
    const auto j = static_cast<std::size_t>(slab);
    const double m = s.invMass[k] > 0 ? 1 / s.invMass[k] : 0, vx = s.vx[k], vz = s.vz[k];
    g.sum(j, F::c_count) += 1;
    g.sum(j, F::c_mass) += m;
    g.sum(j, F::c_momentumX) += m * vx;
    g.sum(j, F::c_momentumZ) += m * vz;
    g.sum(j, F::c_kinXX) += m * vx * vx;
    g.sum(j, F::c_kinZZ) += m * vz * vz;
    g.sum(j, F::c_kinXZ) += m * vx * vz;
    g.sum(j, F::c_diameter) += 2 * r;
}

// A contact: each end on a free grain counts one contact (and one sliding) in the slab of that
// grain's centre; the stress F r is distributed along the branch vector by its length inside each slab.
void addContact(const SlabGrid g, const ContactSample& c, double zOrigin) {
    using F = SlabProfiles::Field;
    const double zi = g.wrapped(c.zi - zOrigin);
    for (const auto& [isFree, zEnd] : {std::pair{c.freeI, zi}, std::pair{c.freeJ, g.wrapped(c.zj - zOrigin)}}) {
        const long slab = isFree ? g.slabOf(zEnd) : -1;
        if (slab < 0) continue;
        g.sum(static_cast<std::size_t>(slab), F::c_contactEnds) += 1;
        if (c.sliding) g.sum(static_cast<std::size_t>(slab), F::c_slidingEnds) += 1;
    }
    const auto count = static_cast<long>(g.count);
    const double fx = c.fx, fz = c.fz, dx = c.dx, dz = c.dz;
    auto deposit = [&](long j, double fraction) {
        if (g.zPeriod > 0) j = ((j % count) + count) % count;
        if (j < 0 || j >= count) return;
        const auto slab = static_cast<std::size_t>(j);
        g.sum(slab, F::c_contactXX) += fraction * fx * dx;
        g.sum(slab, F::c_contactZZ) += fraction * fz * dz;
        g.sum(slab, F::c_contactXZ) += fraction * fx * dz;  // F_x r_z
        g.sum(slab, F::c_contactZX) += fraction * fz * dx;
    };
    // a blown-up state (its guard reports it): a branch not finite, longer than the grid, or far outside it
    const double lo = std::min(zi, zi - dz), hi = std::max(zi, zi - dz);
    const double span = hi - lo, slabs = static_cast<double>(g.count);
    if (!std::isfinite(lo) || !std::isfinite(hi) || span > g.width * slabs) return;
    const double firstSlab = floorOf((lo - g.zMin) / g.width), lastSlab = floorOf((hi - g.zMin) / g.width);
    if (firstSlab < -2 * slabs || lastSlab > 3 * slabs) return;
    const long first = static_cast<long>(firstSlab);
    const long last = static_cast<long>(lastSlab);
    if (span < 1e-12 || first == last) return deposit(first, 1.0);
    for (long j = first; j <= last; ++j) {
        const double a = g.zMin + static_cast<double>(j) * g.width;
        const double inside = std::min(hi, a + g.width) - std::max(lo, a);
        if (inside > 0) deposit(j, inside / span);
    }
}

}  // namespace

void SlabProfiles::addSample(const ParticleStore& s, double zOrigin, double zPeriod,
                             std::span<const ContactSample> contacts, std::span<const BodyForceSample> bodyForces) {
    const SlabGrid grid{zMin_, width_, count_, zPeriod, sums_.data()};
    for (std::size_t k = 0; k < s.size(); ++k)
        if (s.kind[k] == GrainKind::Free) addGrain(grid, s, k, grid.wrapped(s.z[k] - zOrigin));
    for (const ContactSample& c : contacts) addContact(grid, c, zOrigin);
    for (const BodyForceSample& b : bodyForces) {
        const long slab = grid.slabOf(grid.wrapped(b.z - zOrigin));
        if (slab < 0) continue;
        grid.sum(static_cast<std::size_t>(slab), c_bodyX) += b.fx;
        grid.sum(static_cast<std::size_t>(slab), c_bodyZ) += b.fz;
    }
    if (++samplesInBlock_ == samplesPerBlock_) closeBlock();
}

void SlabProfiles::closeBlock() {
    for (double& v : sums_) v /= static_cast<double>(samplesPerBlock_);
    blockMeans_.insert(blockMeans_.end(), sums_.begin(), sums_.end());
    std::fill(sums_.begin(), sums_.end(), 0.0);
    samplesInBlock_ = 0;
    ++blocksDone_;
}

SlabProfiles::BlockValues SlabProfiles::blockValues(double muC, double density) const {
    const std::size_t nb = blocksDone_;
    const double slabArea = lx_ * width_;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    BlockValues out;
    out.names = {"phi",         "number_density_per_d2", "ux_d_per_t0",   "uz_d_per_t0",
                 "dvx_rms_d_per_t0", "dvz_rms_d_per_t0",  "sigma_xx_Pw",   "sigma_zz_Pw",
                 "sigma_xz_Pw", "sigma_zx_Pw",           "P_Pw",          "tau_Pw",
                 "body_fx_Pw_per_d", "body_fz_Pw_per_d",  "gammadot_per_t0", "I",
                 "mu",          "Y",                     "mean_diameter_d", "Z",
                 "sliding_fraction"};
    const std::size_t columns = out.names.size();
    out.blocks = nb;
    out.slabs = count_;
    out.values.assign(nb * count_ * columns, nan);
    auto at = [&](std::size_t b, std::size_t k, std::size_t c) -> double& {
        return out.values[(b * count_ + k) * columns + c];
    };
    for (std::size_t b = 0; b < nb; ++b) {
        const double* block = &blockMeans_[b * count_ * c_fieldCount];
        for (std::size_t k = 0; k < count_; ++k) {
            const double* f = block + k * c_fieldCount;
            const double mass = f[c_mass];
            at(b, k, 0) = f[c_area] / slabArea;
            at(b, k, 1) = f[c_count] / slabArea;
            const double ux = mass > 0 ? f[c_momentumX] / mass : nan;
            const double uz = mass > 0 ? f[c_momentumZ] / mass : nan;
            at(b, k, 2) = ux;
            at(b, k, 3) = uz;
            const double kxx = mass > 0 ? f[c_kinXX] - mass * ux * ux : 0;
            const double kzz = mass > 0 ? f[c_kinZZ] - mass * uz * uz : 0;
            const double kxz = mass > 0 ? f[c_kinXZ] - mass * ux * uz : 0;
            at(b, k, 4) = mass > 0 ? std::sqrt(std::max(0.0, kxx / mass)) : nan;
            at(b, k, 5) = mass > 0 ? std::sqrt(std::max(0.0, kzz / mass)) : nan;
            // Cauchy stress, tension positive: sigma_ij = -(1/A)(sum m u_i u_j + sum F_i r_j)
            at(b, k, 6) = -(kxx + f[c_contactXX]) / slabArea;
            at(b, k, 7) = -(kzz + f[c_contactZZ]) / slabArea;
            at(b, k, 8) = -(kxz + f[c_contactXZ]) / slabArea;
            at(b, k, 9) = -(kxz + f[c_contactZX]) / slabArea;
            at(b, k, 10) = -at(b, k, 7);
            at(b, k, 11) = at(b, k, 8);
            at(b, k, 12) = f[c_bodyX] / slabArea;
            at(b, k, 13) = f[c_bodyZ] / slabArea;
            at(b, k, 18) = f[c_count] > 0 ? f[c_diameter] / f[c_count] : nan;
            at(b, k, 19) = f[c_count] > 0 ? f[c_contactEnds] / f[c_count] : nan;
            at(b, k, 20) = f[c_contactEnds] > 0 ? f[c_slidingEnds] / f[c_contactEnds] : nan;
        }
        for (std::size_t k = 0; k < count_; ++k) {
            // shear rate by central differences (one-sided at the ends)
            const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == count_ ? k : k + 1;
            const double gammadot =
                hi > lo ? (at(b, hi, 2) - at(b, lo, 2)) / (width_ * static_cast<double>(hi - lo)) : nan;
            const double pressure = at(b, k, 10), tau = at(b, k, 11);
            at(b, k, 14) = gammadot;
            at(b, k, 15) = pressure > 0 ? std::abs(gammadot) / std::sqrt(pressure / density) : nan;
            at(b, k, 16) = pressure > 0 ? tau / pressure : nan;
            at(b, k, 17) = muC > 0 ? at(b, k, 16) / muC : std::numeric_limits<double>::quiet_NaN();  // no mu_c, no Y
        }
    }
    return out;
}

std::vector<ProfileColumn> SlabProfiles::columns(double muC, double density) const {
    if (blocksDone_ < 2) throw std::runtime_error("profiles need at least 2 completed averaging blocks");
    const BlockValues v = blockValues(muC, density);
    std::vector<ProfileColumn> out(v.names.size());
    for (std::size_t c = 0; c < v.names.size(); ++c) {
        out[c].name = v.names[c];
        out[c].mean.assign(count_, std::numeric_limits<double>::quiet_NaN());
        out[c].error.assign(count_, std::numeric_limits<double>::quiet_NaN());
        for (std::size_t k = 0; k < count_; ++k) {
            double sum = 0, sum2 = 0;
            std::size_t n = 0;
            for (std::size_t b = 0; b < v.blocks; ++b) {
                const double x = v.value(b, k, c);
                if (!std::isfinite(x)) continue;
                sum += x;
                sum2 += x * x;
                ++n;
            }
            if (n == 0) continue;
            const double mean = sum / static_cast<double>(n);
            out[c].mean[k] = mean;
            if (n >= 2) {
                const double variance = std::max(0.0, (sum2 - static_cast<double>(n) * mean * mean) / static_cast<double>(n - 1));
                out[c].error[k] = std::sqrt(variance / static_cast<double>(n));
            }
        }
    }
    return out;
}

}  // namespace dem2d
