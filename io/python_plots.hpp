// The plots are the Python package's job (python/dem2d): `python3 -m dem2d.<module> ARGS` with the
// package found where dem2d was installed (<prefix>/share/dem2d/python), in the build tree
// (<build>/python, a link to the source's python/), or where $DEM2D_PYTHONPATH says.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dem2d {

// The directory that holds the dem2d package, or none.
std::optional<std::string> pythonPackageDirectory();

// Runs /usr/bin/python3 -m dem2d.<module> args (no shell; its output discarded). A missing
// package, interpreter or matplotlib is a warning on stderr, never an error: the data are written.
// Returns whether it succeeded.
bool runPythonPlot(const std::string& module, const std::vector<std::string>& args);

}  // namespace dem2d
