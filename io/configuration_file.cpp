// Reading and writing dem2d configuration files (format "dem2d-configuration 2"; 1 is read too).
#include "configuration_file.hpp"

#include <cmath>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "atomic_file.hpp"
#include "state_bounds.hpp"

namespace dem2d {

std::string formatConfiguration(const ParticleStore& s, const PeriodicBox& box,
                                const std::vector<ContactRecord>& contacts, const SceneState& sceneState) {
    std::string out = "dem2d-configuration 2\n";
    out += "# reduced units: lengths d, masses m, times t0 = sqrt(m / P_w)\n";
    out += "# box LX LZ PERIODIC_Z SHEAR_OFFSET SHEAR_VELOCITY: the image above z + LZ is shifted by SHEAR_OFFSET\n"
           "# along x and moves at SHEAR_VELOCITY (Lees-Edwards; both 0 for a plain box)\n";
    out += fmt::format("box {} {} {} {} {}\n", box.lx, box.lz, box.periodicZ ? 1 : 0, box.shearOffset,
                       box.shearVelocity);
    out += fmt::format("grains {}\n", s.size());
    out += "# id kind x z vx vz omega radius mass\n";
    for (std::uint32_t grainId = 0; grainId < s.size(); ++grainId) {
        const std::size_t k = s.indexOfId(grainId);
        const GrainState g = s.grain(k);
        out += fmt::format("{} {} {} {} {} {} {} {} {}\n", grainId, static_cast<int>(g.kind), g.x, g.z, g.vx, g.vz,
                           g.omega, g.radius, g.mass);
    }
    out += fmt::format("contacts {}\n", contacts.size());
    out += "# id_low id_high xi\n";
    for (const auto& c : contacts) out += fmt::format("{} {} {}\n", c.idLow, c.idHigh, c.xi);
    out += fmt::format("state {}\n", sceneState.size());
    out += "# name value: what the scene carries to a run that starts from this state\n";
    for (const auto& [name, value] : sceneState) out += fmt::format("{} {}\n", name, value);
    return out;
}

void writeConfiguration(const std::string& path, const ParticleStore& store, const PeriodicBox& box,
                        const std::vector<ContactRecord>& contacts, const SceneState& sceneState) {
    writeFileAtomically(path, formatConfiguration(store, box, contacts, sceneState));
}

namespace {

class LineReader {
public:
    LineReader(const std::string& text, std::string source) : in_(text), source_(std::move(source)) {}

    // Next non-comment line as a stream; throws at end of input.
    std::istringstream next(const char* expecting) {
        std::string line;
        while (std::getline(in_, line)) {
            ++lineNumber_;
            if (!line.empty() && line[0] != '#') return std::istringstream(line);
        }
        fail(std::string("unexpected end of file, expecting ") + expecting);
    }

    [[noreturn]] void fail(const std::string& message) const {
        throw std::runtime_error(source_ + ":" + std::to_string(lineNumber_) + ": " + message);
    }

    // Refuses anything after a line's last expected value: an extra column is a file of another layout.
    void requireEnd(std::istringstream& line, const char* expected) const {
        std::string extra;
        if (line >> extra) fail(std::string("unexpected '") + extra + "' after " + expected);
    }

    void require(const std::string& problem) const {
        if (!problem.empty()) fail(problem);
    }

private:
    std::istringstream in_;
    std::string source_;
    int lineNumber_ = 0;
};

}  // namespace

Configuration parseConfiguration(const std::string& text, const std::string& sourceName) {
    LineReader reader(text, sourceName);
    Configuration c;
    std::string word;
    int version = 0;
    auto header = reader.next("the header");
    if (!(header >> word >> version) || word != "dem2d-configuration") reader.fail("not a dem2d configuration file");
    if (version != 1 && version != 2)
        reader.fail("unsupported configuration version " + std::to_string(version) + " (this build reads 1 and 2)");

    auto boxLine = reader.next("the box line");
    int periodicZ = 0;
    if (!(boxLine >> word >> c.box.lx >> c.box.lz >> periodicZ) || word != "box" || !(c.box.lx > 0) || !(c.box.lz > 0) ||
        !std::isfinite(c.box.lx) || !std::isfinite(c.box.lz) || (periodicZ != 0 && periodicZ != 1))
        reader.fail("expected 'box LX LZ PERIODIC_Z' with positive finite lengths and PERIODIC_Z 0 or 1");
    reader.require(state_bounds::periodProblem("box LX", c.box.lx));
    reader.require(state_bounds::periodProblem("box LZ", c.box.lz));
    c.box.periodicZ = periodicZ != 0;
    if (version >= 2) {
        if (!(boxLine >> c.box.shearOffset >> c.box.shearVelocity) || !std::isfinite(c.box.shearOffset) ||
            !std::isfinite(c.box.shearVelocity))
            reader.fail("expected 'box LX LZ PERIODIC_Z SHEAR_OFFSET SHEAR_VELOCITY' with finite numbers");
        if (!c.box.periodicZ && (c.box.shearOffset != 0 || c.box.shearVelocity != 0))
            reader.fail("a box that is not periodic along z has no Lees-Edwards images: offset and velocity must be 0");
        reader.requireEnd(boxLine, "'box LX LZ PERIODIC_Z SHEAR_OFFSET SHEAR_VELOCITY'");
        // any offset is taken modulo LX into [0, LX)
        c.box.shearOffset -= c.box.lx * std::floor(c.box.shearOffset / c.box.lx);
        c.box.shearDisplacement = c.box.shearOffset;
    } else {
        reader.requireEnd(boxLine, "'box LX LZ PERIODIC_Z'");
    }

    std::size_t count = 0;
    auto grainsLine = reader.next("the grains line");
    if (!(grainsLine >> word >> count) || word != "grains") reader.fail("expected 'grains N'");
    reader.requireEnd(grainsLine, "'grains N'");
    for (std::size_t k = 0; k < count; ++k) {
        auto line = reader.next("a grain line");
        std::size_t grainId = 0;
        int kind = 0;
        GrainState g;
        if (!(line >> grainId >> kind >> g.x >> g.z >> g.vx >> g.vz >> g.omega >> g.radius >> g.mass))
            reader.fail("expected 'id kind x z vx vz omega radius mass'");
        if (grainId != k) reader.fail("grain ids must be 0, 1, 2, ... in order");
        if (kind != 0 && kind != 1) reader.fail("grain kind must be 0 (free) or 1 (wall)");
        for (const double v : {g.x, g.z, g.vx, g.vz, g.omega, g.radius, g.mass})
            if (!std::isfinite(v)) reader.fail("grain values must be finite");
        reader.requireEnd(line, "'id kind x z vx vz omega radius mass'");
        reader.require(state_bounds::lengthProblem("x", g.x));
        reader.require(state_bounds::lengthProblem("z", g.z));
        reader.require(state_bounds::radiusProblem(g.radius));
        if (kind == 1 && g.mass != 0) reader.fail("a wall grain (kind 1) must have mass 0 (its wall moves it)");
        if (kind == 0) reader.require(state_bounds::massProblem(g.mass));
        g.kind = static_cast<GrainKind>(kind);
        c.store.add(g);
    }

    auto contactsLine = reader.next("the contacts line");
    if (!(contactsLine >> word >> count) || word != "contacts") reader.fail("expected 'contacts M'");
    reader.requireEnd(contactsLine, "'contacts M'");
    std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::size_t k = 0; k < count; ++k) {
        auto line = reader.next("a contact line");
        ContactRecord r{};
        if (!(line >> r.idLow >> r.idHigh >> r.xi)) reader.fail("expected 'id_low id_high xi'");
        reader.requireEnd(line, "'id_low id_high xi'");
        if (r.idLow >= r.idHigh || r.idHigh >= c.store.size()) reader.fail("contact ids out of range or not ordered");
        if (!std::isfinite(r.xi)) reader.fail("contact spring must be finite");
        if (!pairs.insert({r.idLow, r.idHigh}).second)
            reader.fail("contact " + std::to_string(r.idLow) + " " + std::to_string(r.idHigh) + " appears twice");
        c.contacts.push_back(r);
    }
    if (version >= 2) {
        auto stateLine = reader.next("the state line");
        if (!(stateLine >> word >> count) || word != "state") reader.fail("expected 'state K'");
        reader.requireEnd(stateLine, "'state K'");
        for (std::size_t k = 0; k < count; ++k) {
            auto line = reader.next("a state line");
            std::string name;
            double value = 0;
            if (!(line >> name >> value) || !std::isfinite(value)) reader.fail("expected 'name value' with a finite value");
            reader.requireEnd(line, "'name value'");
            if (!c.sceneState.emplace(name, value).second) reader.fail("state '" + name + "' appears twice");
        }
    }
    return c;
}

Configuration readConfiguration(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the configuration");
    std::stringstream text;
    text << in.rdbuf();
    return parseConfiguration(text.str(), path);
}

}  // namespace dem2d
