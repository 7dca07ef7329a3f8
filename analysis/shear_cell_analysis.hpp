// One shear cell (or micro-rheometer) against the rheology models, from its measured profiles:
// where Y crosses 1, gammadot_b there, the relaxation length, the band's gammadot_m and R, the
// linear theory's predictions (Eq. 5, its exact form, R for both joins) and the full non-local
// model solved on the measured Y(z) and P(z), with no adjustable parameter.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "calibration.hpp"
#include "nonlocal_linear.hpp"

namespace dem2d {

// The measured slab profiles a cell is analysed from (z from the cell middle, reduced).
struct CellProfiles {
    std::vector<double> z, ux, uxError, gammadot, gammadotError, pressure, tau, inertialNumber, phi;
};

// What the cell was asked to be, and what its own summary measured.
struct CellSetup {
    double hB = 0, hM = 0, lineWidth = 0;  // (d)
    bool hasBand = false;
    bool uniformBulk = true;  // no band, or lines that exert nothing (Y_m = Y_b): one sinh across the bulk
    double runMuC = 0;        // the mu_c the run's own Y used
    double yieldBulkMeasured = 0, yieldBulkMeasuredError = 0, yieldBandMeasured = 0;  // with runMuC
    double grainDensity = 0;  // rho = m / (pi d^2 / 4)
};

// The non-local model's condition at the ends of the free-grain region.
enum class WallBoundary { Local, Measured, NoFlux };
WallBoundary wallBoundaryByName(const std::string& name);  // local, measured, no-flux; std::invalid_argument

struct MeasuredValue {
    double value = 0, error = 0;
};

struct CellAnalysis {
    double muC = 0;                          // in force: Y re-expressed with it
    std::optional<double> nu;
    // measured
    double yieldBulk = 0, bulkBoundaryTop = 0, bulkBoundaryBottom = 0, gammadotB = 0, hBMeasured = 0;
    std::optional<MeasuredValue> ell;        // uniform bulk: the sinh fit over |z| <= H_b + H_m - 1
    double ellFitChi2PerDof = 0, ellFitWindow = 0;
    // the band (micro-rheometer)
    double yieldBand = 0;
    std::optional<MeasuredValue> gammadotM;  // band fit of gammadot at z = 0
    std::string gammadotMMethod;
    bool gammadotMResolved = false;
    std::optional<MeasuredValue> rTop, rBottom;  // |gammadot| outer over inner at the band's edge
    std::string rConvention;
    // the linear theory (needs nu and a creeping cell)
    std::optional<double> linearEll;          // uniform bulk: sqrt(nu / (1 - Y_b))
    std::optional<MicroRheometerGeometry> geometry;
    std::string linearNote;                   // why there is no prediction
    // the non-local model
    struct Solver {
        bool run = false;
        std::string status, boundaries, message;
        bool converged = false;
        int iterations = 0;
        double maxResidual = 0, domainBottom = 0, domainTop = 0;
        std::size_t gridPoints = 0;
        std::optional<double> gammadotB, gammadotM, ell;
        // through the data's estimators (PROTOCOL-2 B.1): the model's u_x averaged over the data's slabs,
        // the core's slope, the slope beside the lines, R_edge and r = gammadot_b / |core slope|
        std::optional<double> gammadotMCore, gammadotBeside, rEdge, ratioCore;
        std::optional<double> gridCheckGammadotB, gridCheckMaxI;
        std::string gridCheckNote;
        // the model profiles (and, in a band, the linear ones scaled to the measured gammadot_m)
        std::vector<double> z, yieldInput, pressureInput, inertialNumber, gammadot, ux, linearGe, linearFluidity;
    } solver, solverFluidity;  // solved in I (the gradient expansion's join) and in f = I / |Y| (the fluidity's)
    // the linear model through the same windows: R_edge of the window-consistent nulls, per join, at
    // ell_m = ell(Y_m) and at the fixed ell_m of linearNullEllM (PROTOCOL-2 B.2)
    struct LinearNulls {
        std::optional<double> rEdgeGe, rEdgeFluidity, ratioCoreGe, ratioCoreFluidity;
        std::vector<double> ellM, rEdgeGeAtEllM, rEdgeFluidityAtEllM;
    } linearNulls;
    double shearRateRatio() const { return gammadotM ? gammadotB / std::abs(gammadotM->value) : std::nan(""); }
};

// The fixed band lengths ell_m the linear nulls are also evaluated at (d).
inline constexpr double c_linearNullEllM[] = {1.0, 2.0, 3.0};

CellAnalysis analyseCell(const CellProfiles& profiles, const CellSetup& setup, const Calibration& cal,
                         WallBoundary wallBoundary);

}  // namespace dem2d
