#pragma once
// Runs the rendertool binary as a user would, for the command-line and end-to-end tests.
#include <string>

namespace rt::test {

struct RunResult {
    int exitCode;        // -1 if it did not exit normally
    std::string output;  // stdout and stderr together
};

// `environment` is prefixed to the shell command line (e.g. "XDG_CACHE_HOME=/tmp/x").
RunResult runRendertool(const std::string& args, const std::string& environment = "");

}  // namespace rt::test
