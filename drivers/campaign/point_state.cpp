// Reading a point's state from its directory.
#include "point_state.hpp"

#include <stdexcept>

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

}  // namespace dem2d
