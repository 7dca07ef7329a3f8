// Reading a point's state from its directory.
#include "point_state.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/io_error.hpp"
#include "io/toml_output.hpp"
#include "version.hpp"

namespace dem2d {

const char* statusName(PointStatus status) {
    switch (status) {
        case PointStatus::Pending: return "pending";
        case PointStatus::Done: return "done";
        case PointStatus::Failed: return "failed";
        case PointStatus::Checkpointed: return "checkpointed";
        case PointStatus::Damaged: return "damaged";
    }
    return "?";
}

PointState inspectPoint(const std::filesystem::path& dir) {
    namespace fs = std::filesystem;
    PointState state;
    if (!fs::exists(dir)) return state;
    const fs::path summary = dir / "summary.toml";
    const bool checkpoint = fs::exists(dir / "checkpoint.dem2d");
    if (fs::exists(summary)) {
        try {
            state.summary = toml::parse_file(summary.string());
        } catch (const toml::parse_error& e) {
            state.status = checkpoint ? PointStatus::Checkpointed : PointStatus::Damaged;
            state.detail = "unreadable summary.toml: " + std::string(e.description());
            return state;
        }
        const std::string version = state.summary["version"].value_or(std::string());
        if (version != c_version)
            throw std::runtime_error(dir.string() + " was written by dem2d " + version + ", this is " + c_version +
                                     ": not continued, not overwritten (use another --out, or move it away)");
        state.detail = state.summary["status"].value_or(std::string());
        if (state.detail == "completed") {
            state.status = PointStatus::Done;
            return state;
        }
        if (state.detail.starts_with("stopped")) {
            state.status = PointStatus::Failed;
            return state;
        }
    }
    state.status = checkpoint ? PointStatus::Checkpointed : PointStatus::Damaged;
    if (state.detail.empty()) state.detail = checkpoint ? "checkpoint only" : "no summary and no checkpoint";
    return state;
}

namespace {

constexpr const char* c_markName = ".dem2d-point.toml";

std::string fileText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

void writePointMark(const std::filesystem::path& dir, const std::string& fingerprint, const std::string& point) {
    toml::table t;
    t.insert("plan", fingerprint);
    t.insert("point", point);
    writeFileAtomically((dir / c_markName).string(),
                        formatToml(t, "written by dem2d sweep: this directory is this campaign's point, which a sweep "
                                      "may redo (it moves it aside first, never deletes it)"));
}

bool markedAsPoint(const std::filesystem::path& dir, const std::string& fingerprint, const std::string& point,
                   const std::string& resolvedProfile) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_regular_file(dir / c_markName, ec)) {
        try {
            const toml::table t = toml::parse_file((dir / c_markName).string());
            return t["plan"].value_or(std::string()) == fingerprint && t["point"].value_or(std::string()) == point;
        } catch (const toml::parse_error&) {
            return false;
        }
    }
    return fs::is_regular_file(dir / "point.toml", ec) && fileText(dir / "point.toml") == resolvedProfile;
}

std::filesystem::path supersedePoint(const std::filesystem::path& campaign, const std::string& point) {
    namespace fs = std::filesystem;
    const fs::path from = campaign / point;
    const fs::path aside = campaign / ".dem2d-superseded";
    std::error_code ec;
    fs::create_directories((aside / point).parent_path(), ec);
    if (ec) throw IoError::of((aside / point).parent_path().string(), "create the directory", ec.value());
    for (int k = 1;; ++k) {
        const fs::path to = aside / fmt::format("{}.{}", point, k);
        if (fs::exists(to, ec)) continue;
        fs::rename(from, to, ec);
        if (ec) throw IoError::of(from.string(), "move it aside to " + to.string(), ec.value());
        return to;
    }
}

}  // namespace dem2d
