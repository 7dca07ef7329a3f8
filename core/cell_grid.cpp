// Morton-ordered cell grid: construction, binning by counting sort, neighbour cells.
#include "cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "morton.hpp"
#include "stability_guard.hpp"

namespace dem2d {

CellGrid::CellGrid(const PeriodicBox& box, double minCellSize, double zMin, double zMax) : box_(box) {
    if (!(minCellSize > 0)) throw std::invalid_argument("cell size must be positive");
    const double extentZ = box.periodicZ ? box.lz : std::max(zMax - zMin, minCellSize);
    zMin_ = box.periodicZ ? 0.0 : zMin;
    // Morton codes use 16 bits per axis; and no grid of more than 2^22 cells (a huge, nearly empty box
    // gets wider cells: still at least the cutoff wide, so the search stays exact). Clamped as doubles,
    // before the conversion (a double beyond int's range does not convert).
    constexpr double c_maxCellsPerSide = 1 << 15, c_maxCells = 1 << 22;
    auto cellsAlong = [&](double extent) {
        return std::clamp(std::floor(extent / minCellSize), 1.0, c_maxCellsPerSide);  // NaN: refused above
    };
    // a box or a grain range that is not finite comes from a state that blew up: an instability (the
    // step that met it rethrows with its number), not a programming error
    if (!std::isfinite(box.lx) || !std::isfinite(extentZ))
        throw InstabilityError(0, "position", "a position or the box is no longer finite (the state blew up)");
    double nx = cellsAlong(box.lx), nz = cellsAlong(extentZ);
    if (nx * nz > c_maxCells) {
        const double shrink = std::sqrt(nx * nz / c_maxCells);
        nx = std::max(1.0, std::floor(nx / shrink));
        nz = std::max(1.0, std::floor(nz / shrink));
    }
    nx_ = static_cast<int>(nx);
    nz_ = static_cast<int>(nz);
    cellX_ = box.lx / nx_;
    cellZ_ = extentZ / nz_;

    // rank cells by their Morton code
    std::vector<std::uint32_t> codes(cellCount());
    for (int cz = 0; cz < nz_; ++cz)
        for (int cx = 0; cx < nx_; ++cx)
            codes[static_cast<std::size_t>(cz) * nx_ + cx] =
                mortonCode(static_cast<std::uint32_t>(cx), static_cast<std::uint32_t>(cz));
    cellOfRank_.resize(cellCount());
    std::iota(cellOfRank_.begin(), cellOfRank_.end(), 0u);
    std::sort(cellOfRank_.begin(), cellOfRank_.end(),
              [&](std::uint32_t a, std::uint32_t b) { return codes[a] < codes[b]; });
    rankOfCell_.resize(cellCount());
    for (std::size_t r = 0; r < cellCount(); ++r) rankOfCell_[cellOfRank_[r]] = static_cast<std::uint32_t>(r);
}

std::uint32_t CellGrid::cellRankOf(double x, double z) const {
    double xw = x, zw = z;
    box_.wrap(xw, zw);
    // clamped as doubles first: a grain far outside a walled cell's range still converts
    const int cx = static_cast<int>(std::clamp(xw / cellX_, 0.0, static_cast<double>(nx_ - 1)));
    const int cz = static_cast<int>(std::clamp((zw - zMin_) / cellZ_, 0.0, static_cast<double>(nz_ - 1)));
    return rankOfCell_[static_cast<std::size_t>(cz) * nx_ + cx];
}

void CellGrid::sortByCell(const ParticleStore& store, std::vector<std::uint32_t>& order,
                          std::vector<std::uint32_t>& cellStart, const ForEachPiece& forEach) const {
    // key (cell rank, stable id): the order depends only on positions and ids, never on the order
    // the grains were in before. A counting sort by rank (O(n), where a comparison sort of the keys
    // cost n log n indirect loads), then each cell's few grains by id
    constexpr std::size_t c_grainsPerPiece = 8192, c_cellsPerPiece = 4096;
    const std::size_t n = store.size();
    std::vector<std::uint32_t> rank(n);
    forEach(piecesOf(n, c_grainsPerPiece), [&](std::size_t piece) {
        const std::size_t end = std::min(n, (piece + 1) * c_grainsPerPiece);
        for (std::size_t i = piece * c_grainsPerPiece; i < end; ++i) rank[i] = cellRankOf(store.x[i], store.z[i]);
    });
    cellStart.assign(cellCount() + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cellStart[rank[i] + 1];
    std::partial_sum(cellStart.begin(), cellStart.end(), cellStart.begin());
    order.resize(n);
    std::vector<std::uint32_t> next(cellStart.begin(), cellStart.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[next[rank[i]]++] = static_cast<std::uint32_t>(i);
    const std::size_t cells = cellCount();
    forEach(piecesOf(cells, c_cellsPerPiece), [&](std::size_t piece) {
        const std::size_t end = std::min(cells, (piece + 1) * c_cellsPerPiece);
        for (std::size_t c = piece * c_cellsPerPiece; c < end; ++c)
            std::sort(order.begin() + cellStart[c], order.begin() + cellStart[c + 1],
                      [&](std::uint32_t a, std::uint32_t b) { return store.id[a] < store.id[b]; });
    });
}

std::vector<int> CellGrid::shiftedColumns(int cx, double shift) const {
    // x of this cell's grains: [cx w, (cx + 1) w); their neighbours beyond the boundary lie within the
    // cutoff (at most a cell width) of x + shift; a column of margin on each side for rounding
    const double first = std::floor((cx * cellX_ + shift - cellX_) / cellX_) - 1;
    const double last = std::floor(((cx + 1) * cellX_ + shift + cellX_) / cellX_) + 1;
    std::vector<int> columns;
    if (last - first + 1 >= nx_) {
        for (int x = 0; x < nx_; ++x) columns.push_back(x);
        return columns;
    }
    for (double c = first; c <= last; ++c) {
        const long x = static_cast<long>(c) % nx_;
        columns.push_back(static_cast<int>(x < 0 ? x + nx_ : x));
    }
    // and the unshifted ones (a grid two rows tall reaches the same row both ways): the columns come
    // in increasing x, as the whole row once did, so the list's order is what a scan of the whole row
    // gives, without the cells that hold no neighbour
    for (int dx = -1; dx <= 1; ++dx) columns.push_back((cx + dx + nx_) % nx_);
    std::sort(columns.begin(), columns.end());
    columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
    return columns;
}

void CellGrid::neighbourCells(std::uint32_t rank, std::vector<std::uint32_t>& out) const {
    const std::uint32_t cell = cellOfRank_[rank];
    const int cx = static_cast<int>(cell % static_cast<std::uint32_t>(nx_));
    const int cz = static_cast<int>(cell / static_cast<std::uint32_t>(nx_));
    out.clear();
    auto addOnce = [&](std::uint32_t r) {
        if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
    };
    for (int dz = -1; dz <= 1; ++dz) {
        int z = cz + dz;
        const bool crossesBoundary = z < 0 || z >= nz_;
        if (box_.periodicZ) z = (z + nz_) % nz_;
        else if (crossesBoundary) continue;
        if (crossesBoundary && box_.shiftedImages()) {
            // the row beyond is the image above (shifted by +offset) or below (-offset): its grains within
            // a cell width of this cell's x range, shifted back, are in these few columns
            for (const int x : shiftedColumns(cx, cz + dz >= nz_ ? -box_.shearOffset : box_.shearOffset))
                addOnce(rankOfCell_[static_cast<std::size_t>(z) * nx_ + x]);
            continue;
        }
        for (int dx = -1; dx <= 1; ++dx) {
            const int x = (cx + dx + nx_) % nx_;
            addOnce(rankOfCell_[static_cast<std::size_t>(z) * nx_ + x]);
        }
    }
}

}  // namespace dem2d
