// The files of `dem2d analyze`: the calibration (calibration.toml and its tables), and each cell's
// analysis.toml and model_profiles.csv, written from the analysis library's typed results.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "analysis/calibration.hpp"
#include "analysis/shear_cell_analysis.hpp"

namespace dem2d {

// A calibration.toml written by an earlier analyze: mu(I) and nu where present (phi(I) and the
// near-yield law are not needed again). Throws std::runtime_error naming the file.
Calibration loadCalibrationFile(const std::string& path);

std::string calibrationToml(const Calibration& cal);
std::string localPointsCsv(std::span<const LocalRheologyPoint> points);                          // mu_phi_points.csv
std::string ellPointsCsv(std::span<const EllPoint> points, std::span<const ChiPoint> chi);       // ell_points.csv
std::string muPhiModelCsv(const CalibrationCurves& curves);                                      // mu_phi_model.csv
std::string ellModelCsv(const CalibrationCurves& curves);                                        // ell_model.csv

// analysis.toml of one cell (the key names dem2d's scripts and the Python package read).
std::string cellAnalysisToml(const CellAnalysis& a, const Calibration& cal, const std::string& runDirectory,
                             bool hasBand, const std::string& wallBoundary);
// model_profiles.csv of one cell; "" when the model was not solved.
std::string modelProfilesCsv(const CellAnalysis& a);

}  // namespace dem2d
