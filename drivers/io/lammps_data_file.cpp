// LAMMPS data-file writer and reader (atom_style sphere, 2D in the x-y plane).
#include "lammps_data_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "atomic_file.hpp"

namespace dem2d {

namespace {

// LAMMPS (29 Sep 2021, Debian 12) turns an atom_style sphere density into a mass with the
// sphere's volume, in 2D too: mass = density * 4/3 pi r^3. We write and read that convention,
// so that LAMMPS gets our masses without a `set mass`.
double sphereVolume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

}  // namespace

double reducedTilt(double offset, double lx) {
    double tilt = offset - lx * std::floor(offset / lx);  // [0, lx)
    if (tilt >= 0.5 * lx) tilt -= lx;                     // [-lx/2, lx/2)
    return tilt;
}

std::string formatLammpsData(const ParticleStore& s, const PeriodicBox& box) {
    double zLow = 0, zHigh = box.lz;
    if (!box.periodicZ) {
        for (std::size_t k = 0; k < s.size(); ++k) {
            zLow = std::min(zLow, s.z[k] - s.radius[k]);
            zHigh = std::max(zHigh, s.z[k] + s.radius[k]);
        }
    }
    std::string out = "LAMMPS data file from dem2d (2d, atom_style sphere; reduced units d, m, P_w, t0; model z is y)\n\n";
    out += fmt::format("{} atoms\n2 atom types\n\n", s.size());
    out += fmt::format("0 {} xlo xhi\n{} {} ylo yhi\n-0.5 0.5 zlo zhi\n", box.lx, zLow, zHigh);
    // LAMMPS takes a tilt in [-lx/2, lx/2] only: the same images, as the offset is periodic in lx
    if (box.periodicZ && (box.shearOffset != 0 || box.shearVelocity != 0))
        out += fmt::format("{} 0 0 xy xz yz\n", reducedTilt(box.shearOffset, box.lx));
    out += "\nAtoms # sphere\n\n";
    for (std::uint32_t grainId = 0; grainId < s.size(); ++grainId) {
        const std::size_t k = s.indexOfId(grainId);
        const double r = s.radius[k];
        const double mass = s.invMass[k] > 0 ? 1 / s.invMass[k] : 0;
        const double density = s.invMass[k] > 0 ? mass / sphereVolume(r) : 1.0;
        out += fmt::format("{} {} {} {} {} {} 0\n", grainId + 1, s.kind[k] == GrainKind::Wall ? 2 : 1, 2 * r, density,
                           s.x[k], s.z[k]);
    }
    out += "\nVelocities\n\n";
    for (std::uint32_t grainId = 0; grainId < s.size(); ++grainId) {
        const std::size_t k = s.indexOfId(grainId);
        out += fmt::format("{} {} {} 0 0 0 {}\n", grainId + 1, s.vx[k], s.vz[k], s.spinOf(k));
    }
    return out;
}

void writeLammpsData(const std::string& path, const ParticleStore& store, const PeriodicBox& box) {
    writeFileAtomically(path, formatLammpsData(store, box));
}

Configuration parseLammpsData(const std::string& text, const std::string& sourceName) {
    std::istringstream in(text);
    std::string line;
    int lineNumber = 0;
    auto fail = [&](const std::string& message) {
        throw std::runtime_error(sourceName + ":" + std::to_string(lineNumber) + ": " + message);
    };
    auto strip = [](std::string s) {
        const auto hash = s.find('#');
        if (hash != std::string::npos) s.erase(hash);
        const auto first = s.find_first_not_of(" \t\r");
        if (first == std::string::npos) return std::string();
        return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
    };

    std::getline(in, line);  // title line
    ++lineNumber;
    std::size_t atoms = 0;
    double xlo = 0, xhi = 0, ylo = 0, yhi = 0, xy = 0;
    bool tilted = false;
    struct Atom {
        int type;
        double diameter, density, x, y;
        double vx = 0, vy = 0, wz = 0;
    };
    std::map<long, Atom> byId;
    std::string section;
    while (std::getline(in, line)) {
        ++lineNumber;
        const std::string body = strip(line);
        if (body.empty()) continue;
        std::istringstream words(body);
        if (body == "Atoms" || body == "Velocities") {
            // the style comment, where there is one, must say sphere (the column layout we read)
            const auto hash = line.find('#');
            const std::string style = hash == std::string::npos ? "" : strip(line.substr(hash + 1));
            if (body == "Atoms" && !style.empty() && style != "sphere")
                fail("Atoms section of style '" + style + "': dem2d reads atom_style sphere");
            section = body;
            continue;
        }
        if (std::isalpha(static_cast<unsigned char>(body[0]))) {
            fail("unsupported section '" + body + "' (dem2d reads Atoms # sphere and Velocities)");
        }
        if (section.empty()) {
            double a = 0, b = 0, c = 0;
            std::string w1, w2, w3;
            if (body.find("atoms") != std::string::npos) {
                if (!(words >> atoms)) fail("expected 'N atoms'");
            } else if (body.find("atom types") != std::string::npos) {
            } else if (body.find("xlo xhi") != std::string::npos) {
                if (!(words >> xlo >> xhi)) fail("expected 'xlo xhi'");
            } else if (body.find("ylo yhi") != std::string::npos) {
                if (!(words >> ylo >> yhi)) fail("expected 'ylo yhi'");
            } else if (body.find("zlo zhi") != std::string::npos) {
            } else if (body.find("xy xz yz") != std::string::npos) {
                if (!(words >> a >> b >> c)) fail("expected 'xy xz yz'");
                xy = a;
                tilted = true;
            } else {
                fail("unrecognised header line");
            }
            continue;
        }
        long id = 0;
        if (!(words >> id)) fail("expected an atom id");
        if (section == "Atoms") {
            Atom a{};
            double z = 0;
            if (!(words >> a.type >> a.diameter >> a.density >> a.x >> a.y >> z))
                fail("expected 'id type diameter density x y z' (atom_style sphere)");
            if (!(a.diameter > 0) || !std::isfinite(a.diameter)) fail("diameter must be positive and finite");
            if (!(a.density > 0) || !std::isfinite(a.density) || !std::isfinite(a.x) || !std::isfinite(a.y))
                fail("density must be positive, positions finite");
            if (a.type != 1 && a.type != 2) fail("atom type must be 1 (free grain) or 2 (wall grain)");
            if (!byId.emplace(id, a).second) fail("atom id " + std::to_string(id) + " appears twice");
        } else {
            auto it = byId.find(id);
            if (it == byId.end()) fail("velocity for unknown atom id " + std::to_string(id));
            double vz = 0, wx = 0, wy = 0;
            if (!(words >> it->second.vx >> it->second.vy >> vz >> wx >> wy >> it->second.wz))
                fail("expected 'id vx vy vz wx wy wz'");
            if (!std::isfinite(it->second.vx) || !std::isfinite(it->second.vy) || !std::isfinite(it->second.wz))
                fail("velocities must be finite");
        }
    }
    if (byId.empty()) fail("no atoms");
    if (byId.size() != atoms) fail("header declares " + std::to_string(atoms) + " atoms, found " + std::to_string(byId.size()));
    if (!(xhi > xlo) || !std::isfinite(xhi) || !std::isfinite(xlo)) fail("xhi must exceed xlo (finite)");
    if (!(yhi > ylo) || !std::isfinite(yhi) || !std::isfinite(ylo)) fail("yhi must exceed ylo (finite)");
    if (!std::isfinite(xy)) fail("the tilt xy must be finite");

    // A state without wall grains is doubly periodic (the y extent is the period, a tilt the
    // Lees-Edwards image offset, taken modulo lx); a state with wall grains is bounded by them.
    const bool walls = std::any_of(byId.begin(), byId.end(), [](const auto& a) { return a.second.type == 2; });
    Configuration c;
    c.box.lx = xhi - xlo;
    c.box.lz = yhi - ylo;
    c.box.periodicZ = !walls;
    if (walls && tilted && xy != 0) fail("a state with wall grains (type 2) cannot have a tilted box");
    if (!walls) {
        c.box.shearOffset = xy - c.box.lx * std::floor(xy / c.box.lx);
        c.box.shearDisplacement = c.box.shearOffset;
    }
    for (const auto& [id, a] : byId) {
        GrainState g;
        g.x = a.x - xlo;
        g.z = walls ? a.y : a.y - ylo;
        g.vx = a.vx;
        g.vz = a.vy;
        g.omega = a.wz;
        g.radius = 0.5 * a.diameter;
        g.kind = a.type == 1 ? GrainKind::Free : GrainKind::Wall;
        g.mass = g.kind == GrainKind::Free ? a.density * sphereVolume(g.radius) : 0;
        c.store.add(g);
    }
    return c;
}

Configuration readLammpsData(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the LAMMPS data file");
    std::stringstream text;
    text << in.rdbuf();
    return parseLammpsData(text.str(), path);
}

}  // namespace dem2d
