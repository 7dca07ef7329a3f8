// Uniform cell grid over the box, cells numbered in Morton order; bins grains by cell.
#pragma once

#include <cstdint>
#include <vector>

#include "for_each_piece.hpp"
#include "particle_store.hpp"
#include "periodic_box.hpp"

namespace dem2d {

class CellGrid {
public:
    // Cells at least minCellSize wide. When z is not periodic the grid spans the
    // grains' z range [zMin, zMax].
    CellGrid(const PeriodicBox& box, double minCellSize, double zMin, double zMax);

    int cellsX() const { return nx_; }
    int cellsZ() const { return nz_; }
    std::size_t cellCount() const { return static_cast<std::size_t>(nx_) * nz_; }

    // Rank of the cell holding (x, z) in Morton order (0 .. cellCount-1).
    std::uint32_t cellRankOf(double x, double z) const;

    // Order of grains sorted by cell rank, then by stable id within a cell, and
    // the start of each cell's range in that order (cellCount + 1 entries). The binning and the
    // sorts within cells run as pieces; the order is the same however they run.
    void sortByCell(const ParticleStore& store, std::vector<std::uint32_t>& order,
                    std::vector<std::uint32_t>& cellStart, const ForEachPiece& forEach = inOrder) const;

    // The distinct cells (by rank) adjacent to the cell of rank r, itself included,
    // with periodic wrap; fewer than 9 on small or non-periodic grids. Across a
    // Lees-Edwards boundary the image row is shifted (by a static offset or one that
    // moves with the shear): the few cells of the row beyond that the shift brings next to
    // this one are listed (with the unshifted three), in increasing x, so that the cost does
    // not grow with the box's width.
    void neighbourCells(std::uint32_t rank, std::vector<std::uint32_t>& out) const;

private:
    // The columns (increasing) of the row beyond a sheared boundary whose cells can hold neighbours
    // of column cx's grains, the row's images shifted by `shift` along x.
    std::vector<int> shiftedColumns(int cx, double shift) const;

    PeriodicBox box_;
    double zMin_ = 0;
    double cellX_ = 1, cellZ_ = 1;
    int nx_ = 1, nz_ = 1;
    std::vector<std::uint32_t> rankOfCell_;  // by cz * nx + cx
    std::vector<std::uint32_t> cellOfRank_;
};

}  // namespace dem2d
