// The run and resume commands.
#include "run_command.hpp"

#include "profile/profile_loader.hpp"
#include "run/run_session.hpp"
#include "profile/tier_profile.hpp"

namespace dem2d {

int runProfile(const RunOptions& options) {
    std::vector<std::string> overrides;
    if (!options.tierPath.empty()) overrides = tierOverrides(options.tierPath);
    overrides.insert(overrides.end(), options.overrides.begin(), options.overrides.end());
    const RunProfile profile = loadProfile(options.profilePath, overrides);
    const std::filesystem::path dir(options.outDirectory.empty() ? profile.output.directory : options.outDirectory);
    RunSession session = RunSession::start(profile, dir, options.quiet);
    return session.run(options.stopAfterStep);
}

int resumeRun(const std::string& directory, bool quiet, std::uint64_t stopAfterStep) {
    RunSession session = RunSession::resume(directory, quiet);
    return session.run(stopAfterStep);
}

}  // namespace dem2d
