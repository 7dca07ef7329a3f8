// The saved fields of the engine's state structs, each declared once (io/saved_fields.hpp): the
// checkpoint writes, reads and checks them from these lists.
#pragma once

#include "core/force_diagnostics.hpp"
#include "core/neighbor_list.hpp"
#include "core/periodic_box.hpp"
#include "engine/body_force_bands.hpp"
#include "kernels/rigid_walls.hpp"
#include "saved_fields.hpp"

namespace dem2d {

template <class V>
void visitFields(V& v, PeriodicBox& b) {
    v("lx", b.lx);
    v("lz", b.lz);
    v("periodic_z", b.periodicZ);
    v("shear_offset", b.shearOffset);
    v("shear_velocity", b.shearVelocity);
    v("shear_displacement", b.shearDisplacement);
}

template <class V>
void visitFields(V& v, RigidWall& w) {
    v("grain_ids", w.grainIds);
    v("z", w.z);
    v("vx", w.vx);
    v("vz", w.vz);
    v("mass", w.mass);
    v("damping", w.damping);
    v("drive", w.drive);
    v("applied_fx", w.appliedFx);
    v("applied_fz", w.appliedFz);
    v("contact_fx", w.contactFx);
    v("contact_fz", w.contactFz);
}

template <class V>
void visitFields(V& v, ForceDiagnostics& d) {
    v("max_overlap_fraction", d.maxOverlapFraction);
    v("max_overlap_id_i", d.maxOverlapIdI);
    v("max_overlap_id_j", d.maxOverlapIdJ);
    v("virial_xx", d.virialXX);
    v("virial_zz", d.virialZZ);
    v("virial_xz", d.virialXZ);
    v("virial_zx", d.virialZX);
    v("contacts", d.contacts);
}

// The neighbour list as a checkpoint keeps it: restoring it continues bitwise (its sum of radii is
// derived from the store, never saved).
template <class V>
void visitFields(V& v, NeighborList::State& s) {
    v("i", s.pairs.i);
    v("j", s.pairs.j);
    v("xi", s.pairs.xi);
    v("colour_start", s.pairs.colourStart);
    v("block_segment_start", s.pairs.blockSegmentStart);
    v("phase_block_start", s.pairs.phaseBlockStart);
    v("x0", s.x0);
    v("z0", s.z0);
    v("cutoff", s.cutoff);
    v("offset0", s.offset0);
    v("rebuild_count", s.rebuildCount);
}

template <class V>
void visitFields(V& v, BodyForceBands& b) {
    v("wall_surface", b.wallSurface);
    v("layer_thickness", b.layerThickness);
    v("layer_force", b.layerForce);
    v("line_offset", b.lineOffset);
    v("line_width", b.lineWidth);
    v("line_force", b.lineForce);
    v("lines", b.lines);
}

}  // namespace dem2d
