#include "engine/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <stdexcept>
#include <string>

namespace rt {

std::filesystem::path temporarySibling(const std::filesystem::path& path) {
    static std::atomic<int> counter{0};
    auto tmp = path;
    tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    return tmp;
}

void replaceFileAtomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temporary)>& write) {
    auto tmp = temporarySibling(path);
    try {
        write(tmp);
        std::filesystem::rename(tmp, path);
    } catch (const std::exception& e) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error("cannot write " + path.string() + ": " + e.what());
    }
}

}  // namespace rt
