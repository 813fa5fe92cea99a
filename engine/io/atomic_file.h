#pragma once
// Every output file (EXR, PNG preview, timings JSON) is written to a temporary sibling and renamed over the
// target only once complete: rename(2) within one directory is atomic, so a failed or interrupted run leaves
// either the old file or the whole new one, never half of one.
#include <filesystem>
#include <functional>

namespace rt {

// A fresh name beside `path` in the same directory (so the rename cannot cross file systems), unique per
// process and call.
std::filesystem::path temporarySibling(const std::filesystem::path& path);

// Calls `write` with a temporary sibling of `path`, then renames it over `path`. If `write` or the rename
// throws, the temporary file is removed and std::runtime_error("cannot write PATH: why") is thrown; `path`
// is untouched then.
void replaceFileAtomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temporary)>& write);

}  // namespace rt
