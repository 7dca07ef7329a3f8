// Coarse-grained profiles in thin z-slabs, time-averaged in blocks for error bars (PHYSICS.md section 6).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/particle_store.hpp"

namespace dem2d {

// One contact's contribution to the stress: branch vector r = x_i - x_j (minimum
// image), the force F on i, and the z of both centres (relative to the profile origin).
struct ContactSample {
    double dx, dz;
    double fx, fz;
    double zi, zj;
    bool freeI = true, freeJ = true;  // whether each end is a free grain (it counts in that slab's Z)
    bool sliding = false;             // at the Coulomb limit
};

// A body force acting on a grain during the sample.
struct BodyForceSample {
    double z;
    double fx, fz;
};

// The measured profile of one quantity: mean and error (standard error over blocks) per slab.
struct ProfileColumn {
    std::string name;  // e.g. "P_Pw"; the unit follows the last underscore
    std::vector<double> mean, error;
};

class SlabProfiles {
public:
    // Slabs [zMin + k width, zMin + (k+1) width), k < count; z relative to the
    // profile origin given with each sample. lx: period along x (reduced, d).
    SlabProfiles(double zMin, double width, std::size_t count, double lx, std::size_t blocks,
                 std::size_t samplesPerBlock);

    // Accumulates one snapshot: free grains (wall grains count in neither the
    // kinetic nor the number terms), contacts (all, walls included) and body forces.
    // zOrigin: the z that profile coordinates are measured from. zPeriod: the box
    // period along z for a doubly periodic box (grains and branch vectors wrap), 0 if none.
    void addSample(const ParticleStore& store, double zOrigin, double zPeriod,
                   std::span<const ContactSample> contacts, std::span<const BodyForceSample> bodyForces);

    std::size_t completedBlocks() const { return blocksDone_; }
    std::size_t slabCount() const { return count_; }
    double slabCentre(std::size_t k) const { return zMin_ + (static_cast<double>(k) + 0.5) * width_; }
    double slabWidth() const { return width_; }
    double zMin() const { return zMin_; }  // the grid's lower edge, exactly as given (a checkpoint keeps it)

    // Means and block errors of every quantity: phi, number density, u_x, velocity
    // fluctuations, stresses (Cauchy, tension positive), P = -sigma_zz, tau = sigma_xz,
    // body-force densities, the derived gammadot, I, mu, Y (needs mu_c and rho), the grains' mean
    // diameter, the contacts per grain Z and the fraction of contacts sliding.
    std::vector<ProfileColumn> columns(double muC, double density) const;
    // The same quantities for each completed block on its own (the time-resolved profiles):
    // value(b, k, c) of block b, slab k, column c; names() as in columns().
    struct BlockValues {
        std::vector<std::string> names;
        std::size_t blocks = 0, slabs = 0;
        std::vector<double> values;
        double value(std::size_t b, std::size_t k, std::size_t c) const { return values[(b * slabs + k) * names.size() + c]; }
    };
    BlockValues blockValues(double muC, double density) const;
    std::size_t samplesPerBlock() const { return samplesPerBlock_; }
    std::size_t minimumBlocks() const { return blocks_; }

    // Raw state. Blocks keep closing after `blocks` (an adaptive run goes on): `blocks` is the
    // least number the errors need.
    const std::vector<double>& rawSums() const { return sums_; }
    const std::vector<double>& rawBlocks() const { return blockMeans_; }
    std::size_t rawSamplesInBlock() const { return samplesInBlock_; }

    // What a checkpoint keeps, declared once (io/saved_fields.hpp writes, reads and checks it); the
    // grid as laid, not recomputed from a centre, so that resumed profiles are bitwise. The period
    // and the least number of blocks come from the box and the profile.
    template <class V>
    friend void visitFields(V& v, SlabProfiles& p) {
        v("z_min", p.zMin_);
        v("slab_width", p.width_);
        v("slab_count", p.count_);
        v("sums", p.sums_);
        v("blocks", p.blockMeans_);
        v("samples_in_block", p.samplesInBlock_);
        v("blocks_done", p.blocksDone_);
        // an adaptive run's end moves: the block length is the one its first sample fixed
        v("samples_per_block", p.samplesPerBlock_);
    }

    // Quantities accumulated per slab.
    enum Field : std::size_t {
        c_area, c_count, c_mass, c_momentumX, c_momentumZ, c_kinXX, c_kinZZ, c_kinXZ,
        c_contactXX, c_contactZZ, c_contactXZ, c_contactZX, c_bodyX, c_bodyZ, c_diameter, c_contactEnds,
        c_slidingEnds, c_fieldCount
    };

private:
    double& sum(std::size_t slab, Field f) { return sums_[slab * c_fieldCount + f]; }
    void closeBlock();

    double zMin_, width_;
    std::size_t count_;
    double lx_;
    std::size_t blocks_, samplesPerBlock_;
    std::vector<double> sums_;        // current block: count_ * c_fieldCount
    std::vector<double> blockMeans_;  // closed blocks: blocks_ * count_ * c_fieldCount
    std::size_t samplesInBlock_ = 0, blocksDone_ = 0;
};

// Area of the part of a disk (centre zc, radius r) below height h, and between heights a < b.
double diskAreaBelow(double zc, double r, double h);
double diskAreaBetween(double zc, double r, double a, double b);

}  // namespace dem2d
