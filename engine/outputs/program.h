// Running the project's helper programs (the plot script) without a shell: found
// next to the executable (the build tree's share/twin/scripts, or the installed
// PREFIX/share/twin/scripts beside PREFIX/bin/twin) and started with an argument
// vector by posix_spawn, so no path or name is ever parsed by a shell.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace twin::engine {

// the path of scripts/NAME for this executable, or none when it is not installed
std::optional<std::string> FindScript(const std::string& name);

// runs argv[0] (looked up on PATH when it has no '/') with argv and waits; returns its
// exit status, or -1 when it could not be started or did not exit normally
int RunProgram(const std::vector<std::string>& argv);

}  // namespace twin::engine
