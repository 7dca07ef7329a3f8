// VTP and extended-XYZ writers.
#include "snapshot_files.hpp"

#include <fmt/format.h>

namespace dem2d {

namespace {

template <class Value>
void appendArray(std::string& out, const char* name, int components, std::size_t n, const Value& value) {
    out += fmt::format(R"(        <DataArray type="Float64" Name="{}" NumberOfComponents="{}" format="ascii">)", name,
                       components);
    out += "\n";
    for (std::size_t k = 0; k < n; ++k) out += value(k) + "\n";
    out += "        </DataArray>\n";
}

}  // namespace

std::string formatVtp(const ParticleStore& s, double time) {
    const std::size_t n = s.size();
    std::string out = "<?xml version=\"1.0\"?>\n"
                      "<!-- dem2d snapshot, reduced units (d, m, P_w, t0); model z is VTK y -->\n"
                      "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n";
    out += "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">" +
           fmt::format("{}", time) + "</DataArray>\n    </FieldData>\n";
    out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\">\n", n, n);
    out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    appendArray(out, "id", 1, n, [&](std::size_t k) { return fmt::format("{}", s.id[k]); });
    appendArray(out, "kind", 1, n, [&](std::size_t k) { return fmt::format("{}", static_cast<int>(s.kind[k])); });
    appendArray(out, "radius", 1, n, [&](std::size_t k) { return fmt::format("{}", s.radius[k]); });
    appendArray(out, "velocity", 3, n, [&](std::size_t k) { return fmt::format("{} {} 0", s.vx[k], s.vz[k]); });
    appendArray(out, "omega", 1, n, [&](std::size_t k) { return fmt::format("{}", s.spinOf(k)); });
    appendArray(out, "force", 3, n, [&](std::size_t k) { return fmt::format("{} {} 0", s.fx[k], s.fz[k]); });
    appendArray(out, "torque", 1, n, [&](std::size_t k) { return fmt::format("{}", s.torqueOf(k)); });
    out += "      </PointData>\n      <Points>\n";
    appendArray(out, "Points", 3, n, [&](std::size_t k) { return fmt::format("{} {} 0", s.x[k], s.z[k]); });
    out += "      </Points>\n      <Verts>\n";
    out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < n; ++k) out += fmt::format("{}\n", k);
    out += "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < n; ++k) out += fmt::format("{}\n", k + 1);
    out += "        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
    return out;
}

namespace {

// The species column: OVITO takes it as the particle type (two types, two colours); ASE as a
// chemical symbol, so it must be one: H for free grains, He for wall grains -- labels, not
// chemistry (the kind column says grain or wall in words).
const char* speciesOf(GrainKind kind) { return kind == GrainKind::Wall ? "He" : "H"; }

}  // namespace

std::string formatExtendedXyz(const ParticleStore& s, const PeriodicBox& box, double time) {
    std::string out = fmt::format("{}\n", s.size());
    const double height = box.periodicZ ? box.lz : box.lz;
    out += fmt::format("Lattice=\"{} 0 0 0 {} 0 0 0 1\" Origin=\"0 0 0\" pbc=\"T {} F\" Time={} "
                       "Properties=id:I:1:species:S:1:kind:S:1:radius:R:1:pos:R:3:velo:R:3:omega:R:1:force:R:3:torque:R:1 "
                       "units=\"reduced d m P_w t0; model z is y\"\n",
                       box.lx, height, box.periodicZ ? "T" : "F", time);
    for (std::size_t k = 0; k < s.size(); ++k)
        out += fmt::format("{} {} {} {} {} {} 0 {} {} 0 {} {} {} 0 {}\n", s.id[k], speciesOf(s.kind[k]),
                           s.kind[k] == GrainKind::Wall ? "wall" : "grain", s.radius[k], s.x[k], s.z[k], s.vx[k],
                           s.vz[k], s.spinOf(k), s.fx[k], s.fz[k], s.torqueOf(k));
    return out;
}

}  // namespace dem2d
