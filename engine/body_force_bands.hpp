// Where the shear cell's body forces act and how large they are: boundary layers and the band's lines.
#pragma once

namespace dem2d {

// Body-force bands placed relative to the walls: a boundary layer of thickness
// `layerThickness` above the bottom wall's surface and below the top wall's, and
// two lines of grains (width `lineWidth`) at mid-gap +- `lineOffset`.
struct BodyForceBands {
    double wallSurface = 0.5;     // distance from a wall's centre line to its surface (reduced, d)
    double layerThickness = 0;    // Delta (reduced, d)
    double layerForce = 0;        // total z force per layer, toward the middle: (P_b - P_w) L_x (reduced, P_w d)
    double lineOffset = 0;        // H_m (reduced, d)
    double lineWidth = 1;         // (reduced, d)
    double lineForce = 0;         // x force on the lower line, opposite on the upper: (tau_b - tau_m) L_x
    bool lines = false;
};

}  // namespace dem2d
