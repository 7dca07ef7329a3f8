// Reading and writing dem2d configuration files (format "dem2d-configuration 1").
#include "configuration_file.hpp"

#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "atomic_file.hpp"

namespace dem2d {

std::string formatConfiguration(const ParticleStore& s, const PeriodicBox& box,
                                const std::vector<ContactRecord>& contacts) {
    std::string out = "dem2d-configuration 1\n";
    out += "# reduced units: lengths d, masses m, times t0 = sqrt(m / P_w)\n";
    out += fmt::format("box {} {} {}\n", box.lx, box.lz, box.periodicZ ? 1 : 0);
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
    return out;
}

void writeConfiguration(const std::string& path, const ParticleStore& store, const PeriodicBox& box,
                        const std::vector<ContactRecord>& contacts) {
    writeFileAtomically(path, formatConfiguration(store, box, contacts));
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
    if (version != 1) reader.fail("unsupported configuration version " + std::to_string(version) + " (this build reads 1)");

    auto boxLine = reader.next("the box line");
    int periodicZ = 0;
    if (!(boxLine >> word >> c.box.lx >> c.box.lz >> periodicZ) || word != "box" || !(c.box.lx > 0) || !(c.box.lz > 0))
        reader.fail("expected 'box LX LZ PERIODIC_Z' with positive lengths");
    c.box.periodicZ = periodicZ != 0;

    std::size_t count = 0;
    auto grainsLine = reader.next("the grains line");
    if (!(grainsLine >> word >> count) || word != "grains") reader.fail("expected 'grains N'");
    for (std::size_t k = 0; k < count; ++k) {
        auto line = reader.next("a grain line");
        std::size_t grainId = 0;
        int kind = 0;
        GrainState g;
        if (!(line >> grainId >> kind >> g.x >> g.z >> g.vx >> g.vz >> g.omega >> g.radius >> g.mass))
            reader.fail("expected 'id kind x z vx vz omega radius mass'");
        if (grainId != k) reader.fail("grain ids must be 0, 1, 2, ... in order");
        if (kind != 0 && kind != 1) reader.fail("grain kind must be 0 (free) or 1 (wall)");
        if (!(g.radius > 0) || g.mass < 0) reader.fail("grain radius must be positive and mass non-negative");
        g.kind = static_cast<GrainKind>(kind);
        c.store.add(g);
    }

    auto contactsLine = reader.next("the contacts line");
    if (!(contactsLine >> word >> count) || word != "contacts") reader.fail("expected 'contacts M'");
    for (std::size_t k = 0; k < count; ++k) {
        auto line = reader.next("a contact line");
        ContactRecord r{};
        if (!(line >> r.idLow >> r.idHigh >> r.xi)) reader.fail("expected 'id_low id_high xi'");
        if (r.idLow >= r.idHigh || r.idHigh >= c.store.size()) reader.fail("contact ids out of range or not ordered");
        c.contacts.push_back(r);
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
