// Every per-sample observable a run can measure, declared once: its series name (the key of its
// mean in summary.toml, of its blocking estimate in [blocking] and of measure.target_observable),
// its unit, the scenes that sample it and what it is. The scenes and the run add their samples by
// these entries; `dem2d profile --observables` prints the table, from which the manual's reference
// is generated; a test samples every scene and fails on a series the table lacks.
#pragma once

#include <string>
#include <string_view>

namespace dem2d {

struct SampledObservable {
    std::string_view name;
    std::string_view unit;    // of the reduced units: P_w, d, 1/t0, or 1
    std::string_view scenes;  // which scenes sample it
    std::string_view doc;
};

namespace sampled {
inline constexpr SampledObservable c_pressureBox{
    "pressure_box_Pw", "P_w", "periodic_packing, lees_edwards",
    "-sigma_zz of the whole box (kinetic and contact parts): the normal stress the servo holds"};
inline constexpr SampledObservable c_shearStressBox{"shear_stress_box_Pw", "P_w", "periodic_packing, lees_edwards",
                                                    "sigma_xz of the whole box"};
inline constexpr SampledObservable c_packingFraction{"packing_fraction", "1", "periodic_packing, lees_edwards",
                                                     "the grains' area over the box's"};
inline constexpr SampledObservable c_mu{"mu", "1", "lees_edwards",
                                        "the stress ratio sigma_xz / -sigma_zz of the same sample"};
inline constexpr SampledObservable c_wallNormalStress{"wall_normal_stress_Pw", "P_w", "shear_cell, microrheometer",
                                                      "the normal force the grains exert on a wall, per unit length"};
inline constexpr SampledObservable c_wallShearStress{
    "wall_shear_stress_Pw", "P_w", "shear_cell, microrheometer",
    "the tangential force on the walls per unit length: tau, which the yield controller reads"};
inline constexpr SampledObservable c_gap{"gap_d", "d", "shear_cell, microrheometer", "the distance between the walls"};
inline constexpr SampledObservable c_gammadotMid{
    "gammadot_mid_per_t0", "1/t0", "shear_cell, microrheometer",
    "the least-squares slope of u_x(z) over the free grains within (H_b + H_m) / 2 of mid-gap"};
inline constexpr SampledObservable c_gammadotBand{
    "gammadot_band_per_t0", "1/t0", "microrheometer",
    "the same slope over the band's core (|z| < H_m - line_width / 2): the band's shear rate"};
inline constexpr SampledObservable c_bandLayering{
    "band_layering", "1", "microrheometer",
    "the largest |sum exp(i q z)| / n over the band core's grains, q = 2 pi / (0.75 ... 1.15 d): 1 for grains "
    "in layers, ~1/sqrt(n) for none"};
inline constexpr SampledObservable c_overlapMean{"overlap_mean", "1", "all",
                                                 "the mean overlap delta / (R_i + R_j) over the touching pairs"};
inline constexpr SampledObservable c_overlapMax{
    "overlap_max", "1", "all",
    "the largest overlap delta / (R_i + R_j) at any step since the last sample (not only at samples)"};
}  // namespace sampled

inline constexpr SampledObservable c_sampledObservables[] = {
    sampled::c_pressureBox,      sampled::c_shearStressBox,  sampled::c_packingFraction, sampled::c_mu,
    sampled::c_wallNormalStress, sampled::c_wallShearStress, sampled::c_gap,             sampled::c_gammadotMid,
    sampled::c_gammadotBand,     sampled::c_bandLayering,    sampled::c_overlapMean,     sampled::c_overlapMax,
};

// The table as text: plain columns, or a Markdown table (the manual's reference).
std::string sampledObservablesTable(bool markdown);

}  // namespace dem2d
