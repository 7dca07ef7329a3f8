// Where a campaign point stands, read from its run directory alone (whichever engine ran it):
// finished, stopped by a guard, checkpointed, damaged or not started.
#pragma once

#include <filesystem>
#include <string>

#include <toml++/toml.h>

namespace dem2d {

enum class PointStatus {
    Pending,       // no run directory yet
    Done,          // summary.toml says completed
    Failed,        // stopped by an instability guard: it would stop again, so it is not rerun
    Checkpointed,  // interrupted or paused with a checkpoint: continued by `dem2d resume`
    Damaged,       // a run directory with neither a finished summary nor a usable checkpoint: redone
};

struct PointState {
    PointStatus status = PointStatus::Pending;
    std::string detail;   // the summary's status line, or what is wrong
    toml::table summary;  // when there is one
};

// Throws std::runtime_error when the point was written by another dem2d version (it is then
// neither continued nor overwritten).
PointState inspectPoint(const std::filesystem::path& directory);

const char* statusName(PointStatus status);

// The mark a sweep leaves in every point directory it creates (.dem2d-point.toml: the campaign's
// plan fingerprint and the point's path): a directory is redone or moved only when it carries the
// mark of this campaign's point. A directory written before marks existed counts as marked when its
// point.toml is the point's resolved profile, byte for byte.
void writePointMark(const std::filesystem::path& directory, const std::string& fingerprint, const std::string& point);
bool markedAsPoint(const std::filesystem::path& directory, const std::string& fingerprint, const std::string& point,
                   const std::string& resolvedProfile);

// Moves a point directory aside, whole, into <campaign>/.dem2d-superseded/<point>.<k> (k the first
// free number) and returns where it went: what a sweep redoes is never deleted.
std::filesystem::path supersedePoint(const std::filesystem::path& campaignDirectory, const std::string& point);

}  // namespace dem2d
