// Structure-of-arrays store of every grain's state (free grains and wall grains).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "aligned_allocator.hpp"
#include "for_each_piece.hpp"

namespace dem2d {

// What a grain is; wall grains are moved by their wall, not by the integrator.
enum class GrainKind : std::uint8_t { Free = 0, Wall = 1 };

// Data of one grain, used to add grains and in tests; the store itself is SoA.
struct GrainState {
    double x = 0, z = 0;    // position (reduced, d)
    double vx = 0, vz = 0;  // velocity (reduced, d/t0)
    double omega = 0;       // angular velocity (reduced, 1/t0), counter-clockwise in (x, z)
    double radius = 0.5;    // (reduced, d)
    double mass = 1;        // (reduced, m); 0 marks an immovable grain
    GrainKind kind = GrainKind::Free;
};

// Every array holds size() live entries followed by padding up to a multiple of
// c_lanePadding, so that a SIMD loop may read whole batches past the last grain.
// Padding entries have zero radius and zero inverse mass.
// Grains keep a stable id: re-ordering (permute) never loses identity.
// The spin arrays (omega, torque, invInertia) exist only while rotation is on: without
// friction no contact exerts a torque, so a frictionless scene stores no spin at all
// (three doubles a grain less to allocate, permute, check and save).
struct ParticleStore {
    // Widest SIMD batch the kernels use: AVX-512 with float lanes.
    static constexpr std::size_t c_lanePadding = 16;

    AlignedVector<double> x, z, vx, vz;
    AlignedVector<double> fx, fz;
    AlignedVector<double> radius, invMass;
    AlignedVector<double> omega, torque, invInertia;  // empty when !hasRotation()
    AlignedVector<std::uint32_t> id;
    AlignedVector<GrainKind> kind;

    std::size_t size() const { return size_; }
    std::size_t paddedSize() const { return x.size(); }

    // Whether the store holds spins. Switching off frees the spin arrays (the grains' spins
    // are dropped); switching on allocates them with the grains at rest in rotation.
    bool hasRotation() const { return rotation_; }
    void setRotation(bool on);

    // Spin and torque of grain i, 0 without rotation (for output; kernels use the arrays).
    double spinOf(std::size_t i) const { return rotation_ ? omega[i] : 0.0; }
    double torqueOf(std::size_t i) const { return rotation_ ? torque[i] : 0.0; }

    // Appends a grain and returns its index; its id is the number of grains
    // added before it. Moment of inertia of a uniform disk, m D^2 / 8; the grain's
    // omega is dropped without rotation.
    std::size_t add(const GrainState& grain);

    // Reorders so that new index k holds the grain that was at order[k]; each array is a piece.
    void permute(std::span<const std::uint32_t> order, const ForEachPiece& forEach = inOrder);

    // State of the grain at index i (omega = 0 without rotation).
    GrainState grain(std::size_t i) const;

    // Index of each stable id (inverse of the id array), valid after any permute.
    std::size_t indexOfId(std::uint32_t grainId) const { return indexOfId_[grainId]; }

    void clearForces();

private:
    void resizePadded(std::size_t n);

    std::size_t size_ = 0;
    bool rotation_ = true;
    AlignedVector<std::uint32_t> indexOfId_;
};

}  // namespace dem2d
