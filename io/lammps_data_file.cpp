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
#include "state_bounds.hpp"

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

namespace {

std::string stripComment(std::string s) {
    const auto hash = s.find('#');
    if (hash != std::string::npos) s.erase(hash);
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string::npos) return std::string();
    return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// The data file line by line: its header (atom count, box, tilt), then the Atoms (sphere) and
// Velocities sections; every refusal names the file and the line.
class LammpsDataParser {
public:
    explicit LammpsDataParser(std::string source) : source_(std::move(source)) {}

    void line(const std::string& raw) {
        ++lineNumber_;
        const std::string body = stripComment(raw);
        if (body.empty()) return;
        std::istringstream words(body);
        if (body == "Atoms" || body == "Velocities") {
            // the style comment, where there is one, must say sphere (the column layout we read)
            const auto hash = raw.find('#');
            const std::string style = hash == std::string::npos ? "" : stripComment(raw.substr(hash + 1));
            if (body == "Atoms" && !style.empty() && style != "sphere")
                fail("Atoms section of style '" + style + "': dem2d reads atom_style sphere");
            section_ = body;
            return;
        }
        if (std::isalpha(static_cast<unsigned char>(body[0])))
            fail("unsupported section '" + body + "' (dem2d reads Atoms # sphere and Velocities)");
        if (section_.empty()) return header(body, words);
        long id = 0;
        if (!(words >> id)) fail("expected an atom id");
        if (section_ == "Atoms") atom(id, words);
        else velocity(id, words);
    }

    void skipTitle() { ++lineNumber_; }
    Configuration configuration() const;

private:
    struct Atom {
        int type;
        double diameter, density, x, y;
        double vx = 0, vy = 0, wz = 0;
    };

    [[noreturn]] void fail(const std::string& message) const {
        throw std::runtime_error(source_ + ":" + std::to_string(lineNumber_) + ": " + message);
    }

    void header(const std::string& body, std::istringstream& words) {
        double a = 0, b = 0, c = 0;
        if (body.find("atoms") != std::string::npos) {
            if (!(words >> atoms_)) fail("expected 'N atoms'");
        } else if (body.find("atom types") != std::string::npos || body.find("zlo zhi") != std::string::npos) {
        } else if (body.find("xlo xhi") != std::string::npos) {
            if (!(words >> xlo_ >> xhi_)) fail("expected 'xlo xhi'");
        } else if (body.find("ylo yhi") != std::string::npos) {
            if (!(words >> ylo_ >> yhi_)) fail("expected 'ylo yhi'");
        } else if (body.find("xy xz yz") != std::string::npos) {
            if (!(words >> a >> b >> c)) fail("expected 'xy xz yz'");
            xy_ = a;
            tilted_ = true;
        } else {
            fail("unrecognised header line");
        }
    }

    void atom(long id, std::istringstream& words) {
        Atom a{};
        double z = 0;
        if (!(words >> a.type >> a.diameter >> a.density >> a.x >> a.y >> z))
            fail("expected 'id type diameter density x y z' (atom_style sphere)");
        if (!(a.diameter > 0) || !std::isfinite(a.diameter)) fail("diameter must be positive and finite");
        if (!(a.density > 0) || !std::isfinite(a.density) || !std::isfinite(a.x) || !std::isfinite(a.y))
            fail("density must be positive, positions finite");
        if (a.type != 1 && a.type != 2) fail("atom type must be 1 (free grain) or 2 (wall grain)");
        // what may follow: nothing, or the three image flags write_data adds (integers, ignored: the
        // positions are wrapped into the box anyway)
        std::vector<std::string> rest;
        for (std::string w; words >> w;) rest.push_back(w);
        const bool imageFlags = rest.size() == 3 && std::all_of(rest.begin(), rest.end(), [](const std::string& w) {
            return !w.empty() && w.find_first_not_of("+-0123456789") == std::string::npos;
        });
        if (!rest.empty() && !imageFlags)
            fail("unexpected '" + rest.front() + "' after 'id type diameter density x y z' (only three integer image "
                 "flags may follow)");
        // a 2D state lies in the plane z = 0 (LAMMPS' dimension 2): a z elsewhere is a 3D file
        if (!(std::abs(z) <= 1e-9)) fail("z = " + std::to_string(z) + ": a 2D state has every atom at z = 0");
        for (const std::string& problem : {state_bounds::lengthProblem("x", a.x), state_bounds::lengthProblem("y", a.y),
                                           state_bounds::radiusProblem(0.5 * a.diameter)})
            if (!problem.empty()) fail(problem);
        if (!byId_.emplace(id, a).second) fail("atom id " + std::to_string(id) + " appears twice");
    }

    void velocity(long id, std::istringstream& words) {
        auto it = byId_.find(id);
        if (it == byId_.end()) fail("velocity for unknown atom id " + std::to_string(id));
        double vz = 0, wx = 0, wy = 0;
        if (!(words >> it->second.vx >> it->second.vy >> vz >> wx >> wy >> it->second.wz))
            fail("expected 'id vx vy vz wx wy wz'");
        if (std::string extra; words >> extra) fail("unexpected '" + extra + "' after 'id vx vy vz wx wy wz'");
        if (!std::isfinite(it->second.vx) || !std::isfinite(it->second.vy) || !std::isfinite(it->second.wz))
            fail("velocities must be finite");
    }

    std::string source_;
    int lineNumber_ = 0;
    std::string section_;
    std::size_t atoms_ = 0;
    double xlo_ = 0, xhi_ = 0, ylo_ = 0, yhi_ = 0, xy_ = 0;
    bool tilted_ = false;
    std::map<long, Atom> byId_;
};

Configuration LammpsDataParser::configuration() const {
    if (byId_.empty()) fail("no atoms");
    if (byId_.size() != atoms_) fail("header declares " + std::to_string(atoms_) + " atoms, found " + std::to_string(byId_.size()));
    if (!(xhi_ > xlo_) || !std::isfinite(xhi_) || !std::isfinite(xlo_)) fail("xhi must exceed xlo (finite)");
    if (!(yhi_ > ylo_) || !std::isfinite(yhi_) || !std::isfinite(ylo_)) fail("yhi must exceed ylo (finite)");
    for (const std::string& problem : {state_bounds::periodProblem("xhi - xlo", xhi_ - xlo_),
                                       state_bounds::periodProblem("yhi - ylo", yhi_ - ylo_)})
        if (!problem.empty()) fail(problem);
    if (!std::isfinite(xy_)) fail("the tilt xy must be finite");
    // A state without wall grains is doubly periodic (the y extent is the period, a tilt the
    // Lees-Edwards image offset, taken modulo lx); a state with wall grains is bounded by them.
    const bool walls = std::any_of(byId_.begin(), byId_.end(), [](const auto& a) { return a.second.type == 2; });
    Configuration c;
    c.box.lx = xhi_ - xlo_;
    c.box.lz = yhi_ - ylo_;
    c.box.periodicZ = !walls;
    if (walls && tilted_ && xy_ != 0) fail("a state with wall grains (type 2) cannot have a tilted box");
    if (!walls) {
        c.box.shearOffset = xy_ - c.box.lx * std::floor(xy_ / c.box.lx);
        c.box.shearDisplacement = c.box.shearOffset;
    }
    for (const auto& [id, a] : byId_) {
        GrainState g;
        g.x = a.x - xlo_;
        g.z = walls ? a.y : a.y - ylo_;
        g.vx = a.vx;
        g.vz = a.vy;
        g.omega = a.wz;
        g.radius = 0.5 * a.diameter;
        g.kind = a.type == 1 ? GrainKind::Free : GrainKind::Wall;
        g.mass = g.kind == GrainKind::Free ? a.density * sphereVolume(g.radius) : 0;
        if (g.kind == GrainKind::Free) {
            if (const std::string problem = state_bounds::massProblem(g.mass); !problem.empty())
                fail("atom " + std::to_string(id) + ": density " + std::to_string(a.density) + " makes " + problem);
        }
        c.store.add(g);
    }
    return c;
}

}  // namespace

Configuration parseLammpsData(const std::string& text, const std::string& sourceName) {
    std::istringstream in(text);
    std::string line;
    LammpsDataParser parser(sourceName);
    std::getline(in, line);  // the title line
    parser.skipTitle();
    while (std::getline(in, line)) parser.line(line);
    return parser.configuration();
}

Configuration readLammpsData(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the LAMMPS data file");
    std::stringstream text;
    text << in.rdbuf();
    return parseLammpsData(text.str(), path);
}

}  // namespace dem2d
