// Plots through the Python package.
#include "python_plots.hpp"

#include <cstdlib>
#include <filesystem>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

namespace dem2d {

namespace fs = std::filesystem;

std::optional<std::string> pythonPackageDirectory() {
    if (const char* env = std::getenv("DEM2D_PYTHONPATH"); env && fs::exists(fs::path(env) / "dem2d" / "__init__.py"))
        return std::string(env);
    std::error_code error;
    const fs::path exe = fs::read_symlink("/proc/self/exe", error);
    if (error) return std::nullopt;
    // installed: <prefix>/bin/dem2d and <prefix>/share/dem2d/python; built: <build>/drivers/dem2d and <build>/python
    for (const fs::path& candidate : {exe.parent_path().parent_path() / "share" / "dem2d" / "python",
                                      exe.parent_path().parent_path() / "python"})
        if (fs::exists(candidate / "dem2d" / "__init__.py")) return candidate.string();
    return std::nullopt;
}

bool runPythonPlot(const std::string& module, const std::vector<std::string>& args) {
    const std::optional<std::string> package = pythonPackageDirectory();
    if (!package) {
        fmt::print(stderr, "dem2d: warning: no plots: the dem2d Python package was not found (set DEM2D_PYTHONPATH)\n");
        return false;
    }
    std::vector<std::string> argv{"/usr/bin/python3", "-m", "dem2d." + module};
    argv.insert(argv.end(), args.begin(), args.end());
    const pid_t pid = ::fork();
    if (pid < 0) return false;
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) ::dup2(null, 1), ::dup2(null, 2);
        ::setenv("PYTHONPATH", package->c_str(), 1);
        std::vector<char*> raw;
        for (auto& a : argv) raw.push_back(a.data());
        raw.push_back(nullptr);
        ::execv(raw[0], raw.data());
        ::_exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok)
        fmt::print(stderr, "dem2d: warning: plotting failed (/usr/bin/python3 -m dem2d.{} with matplotlib, package {})\n",
                   module, *package);
    return ok;
}

}  // namespace dem2d
