// Structure-of-arrays grain store: insertion, padding and identity-preserving re-ordering.
#include "particle_store.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace dem2d {

namespace {

std::size_t roundUp(std::size_t n, std::size_t multiple) {
    return (n + multiple - 1) / multiple * multiple;
}

// 1/I of a uniform disk of mass m and radius r: 8 / (m (2r)^2); 0 for an immovable grain (m = 0).
double inverseDiskInertia(double mass, double radius) {
    const double diameter = 2 * radius;
    return mass > 0 ? 8 / (mass * diameter * diameter) : 0;
}

template <class T>
void permuteArray(AlignedVector<T>& array, std::span<const std::uint32_t> order, std::size_t n) {
    AlignedVector<T> sorted(array.size());
    for (std::size_t k = 0; k < n; ++k) sorted[k] = array[order[k]];
    std::copy(array.begin() + static_cast<std::ptrdiff_t>(n), array.end(),
              sorted.begin() + static_cast<std::ptrdiff_t>(n));
    array.swap(sorted);
}

}  // namespace

void ParticleStore::resizePadded(std::size_t n) {
    const std::size_t padded = roundUp(std::max<std::size_t>(n, 1), c_lanePadding);
    for (auto* a : {&x, &z, &vx, &vz, &fx, &fz, &radius, &invMass}) a->resize(padded, 0.0);
    if (rotation_)
        for (auto* a : {&omega, &torque, &invInertia}) a->resize(padded, 0.0);
    id.resize(padded, 0);
    kind.resize(padded, GrainKind::Free);
}

std::size_t ParticleStore::add(const GrainState& grain) {
    if (!(grain.radius > 0)) throw std::invalid_argument("grain radius must be positive");
    if (grain.mass < 0) throw std::invalid_argument("grain mass must be non-negative");
    const std::size_t i = size_;
    resizePadded(size_ + 1);
    x[i] = grain.x;
    z[i] = grain.z;
    vx[i] = grain.vx;
    vz[i] = grain.vz;
    fx[i] = fz[i] = 0;
    radius[i] = grain.radius;
    invMass[i] = grain.mass > 0 ? 1 / grain.mass : 0;
    if (rotation_) {
        omega[i] = grain.omega;
        torque[i] = 0;
        invInertia[i] = inverseDiskInertia(grain.mass, grain.radius);
    }
    id[i] = static_cast<std::uint32_t>(indexOfId_.size());
    kind[i] = grain.kind;
    indexOfId_.push_back(static_cast<std::uint32_t>(i));
    ++size_;
    return i;
}

void ParticleStore::permute(std::span<const std::uint32_t> order, const ForEachPiece& forEach) {
    if (order.size() != size_) throw std::invalid_argument("permutation size differs from grain count");
    std::vector<AlignedVector<double>*> reals{&x, &z, &vx, &vz, &fx, &fz, &radius, &invMass};
    if (rotation_) reals.insert(reals.end(), {&omega, &torque, &invInertia});
    // one piece per array, the ids and kinds the last two
    forEach(reals.size() + 2, [&](std::size_t piece) {
        if (piece < reals.size()) permuteArray(*reals[piece], order, size_);
        else if (piece == reals.size()) permuteArray(id, order, size_);
        else permuteArray(kind, order, size_);
    });
    for (std::size_t k = 0; k < size_; ++k) indexOfId_[id[k]] = static_cast<std::uint32_t>(k);
}

GrainState ParticleStore::grain(std::size_t i) const {
    GrainState g;
    g.x = x[i];
    g.z = z[i];
    g.vx = vx[i];
    g.vz = vz[i];
    g.omega = spinOf(i);
    g.radius = radius[i];
    g.mass = invMass[i] > 0 ? 1 / invMass[i] : 0;
    g.kind = kind[i];
    return g;
}

void ParticleStore::setRotation(bool on) {
    if (on == rotation_) return;
    rotation_ = on;
    if (!on) {
        // swap with empty vectors: clear() would keep the memory
        AlignedVector<double>().swap(omega);
        AlignedVector<double>().swap(torque);
        AlignedVector<double>().swap(invInertia);
        return;
    }
    omega.assign(paddedSize(), 0.0);
    torque.assign(paddedSize(), 0.0);
    invInertia.assign(paddedSize(), 0.0);
    for (std::size_t k = 0; k < size_; ++k)
        invInertia[k] = inverseDiskInertia(invMass[k] > 0 ? 1 / invMass[k] : 0, radius[k]);
}

void ParticleStore::clearForces() {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fz.begin(), fz.end(), 0.0);
    std::fill(torque.begin(), torque.end(), 0.0);
}

}  // namespace dem2d
