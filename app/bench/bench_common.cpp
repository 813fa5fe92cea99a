#include "app/bench/bench_common.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "app/cli_options.h"
#include "engine/stats/stage_times.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt::bench {

std::filesystem::path defaultSharedScenesDir() {
    // RT_DEFAULT_SCENE is <source>/scenes/cornell_box.gltf; the shared scenes sit beside the checkout.
    return std::filesystem::path(RT_DEFAULT_SCENE).parent_path().parent_path().parent_path() / "shared" /
           "scenes";
}

bool benchScenesChosen() {
    return std::getenv("RENDERTOOL_BENCH_SCENES") != nullptr || std::getenv("RENDERTOOL_SCENES_DIR") != nullptr;
}

std::vector<std::filesystem::path> benchSceneFiles() {
    std::vector<std::filesystem::path> roots;
    if (const char* env = std::getenv("RENDERTOOL_BENCH_SCENES")) {
        std::string list = env;
        for (size_t start = 0; start <= list.size();) {
            size_t end = list.find(':', start);
            if (end == std::string::npos) end = list.size();
            if (end > start) roots.emplace_back(list.substr(start, end - start));
            start = end + 1;
        }
    } else if (const char* dir = std::getenv("RENDERTOOL_SCENES_DIR")) {
        roots.emplace_back(dir);
    } else {
        roots.push_back(defaultSharedScenesDir());
    }
    std::vector<std::filesystem::path> files;
    for (const auto& root : roots) {
        if (std::filesystem::is_regular_file(root)) {
            files.push_back(root);
            continue;
        }
        if (!std::filesystem::is_directory(root)) continue;
        for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
            std::string ext = entry.path().extension().string();
            if (entry.is_regular_file() && (ext == ".gltf" || ext == ".glb")) files.push_back(entry.path());
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::string jsonEscape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof(buf), "\\u%04x", c);
            out += buf;
        } else {
            out += c;
        }
    }
    return out;
}

double median(std::vector<double> values) {
    if (values.empty()) throw std::logic_error("median of no values");
    std::sort(values.begin(), values.end());
    size_t mid = values.size() / 2;
    return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

double medianMs(uint32_t warmup, uint32_t runs, const std::function<double()>& once) {
    for (uint32_t i = 0; i < warmup; ++i) once();
    std::vector<double> times;
    for (uint32_t i = 0; i < std::max(runs, 1u); ++i) times.push_back(once());
    return median(times);
}

double wallMs(const std::function<void()>& fn) {
    auto start = std::chrono::steady_clock::now();
    fn();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

Reporter::Reporter(std::string bench, const BenchOptions& options, const Context& ctx)
    : bench_(std::move(bench)),
      json_(options.json),
      device_(ctx.info().name),
      driver_(ctx.info().driverName + " " + ctx.info().driverInfo) {}

void Reporter::header(const std::string& method) const {
    if (json_) return;  // every JSON line carries device and driver itself
    std::printf("rendertool-bench %s (%s)\n", bench_.c_str(), versionString().c_str());
    std::printf("device: %s\ndriver: %s\n%s\n\n", device_.c_str(), driver_.c_str(), method.c_str());
    std::printf("%-22s %10s %12s %-10s %-22s %12s %8s\n", "case", "n", "value", "metric", "baseline",
                "baseline", "ratio");
}

void Reporter::report(const Figure& f) const {
    bool hasBaseline = !f.baseline.empty() && f.baselineValue > 0;
    double ratio = hasBaseline ? f.value / f.baselineValue : 0;
    if (json_) {
        std::printf(
            "{\"bench\":\"%s\",\"case\":\"%s\",\"n\":%llu,\"device\":\"%s\",\"driver\":\"%s\",\"metric\":\"%"
            "s\","
            "\"value\":%.6g",
            jsonEscape(bench_).c_str(), jsonEscape(f.caseName).c_str(), static_cast<unsigned long long>(f.n),
            jsonEscape(device_).c_str(), jsonEscape(driver_).c_str(), jsonEscape(f.metric).c_str(), f.value);
        if (hasBaseline)
            std::printf(",\"baseline\":\"%s\",\"baseline_value\":%.6g,\"ratio\":%.4g",
                        jsonEscape(f.baseline).c_str(), f.baselineValue, ratio);
        if (!f.note.empty()) std::printf(",\"note\":\"%s\"", jsonEscape(f.note).c_str());
        std::printf("}\n");
    } else if (hasBaseline) {
        std::printf("%-22s %10llu %12.4g %-10s %-22s %12.4g %8.3g\n", f.caseName.c_str(),
                    static_cast<unsigned long long>(f.n), f.value, f.metric.c_str(), f.baseline.c_str(),
                    f.baselineValue, ratio);
    } else {
        std::printf("%-22s %10llu %12.4g %-10s\n", f.caseName.c_str(), static_cast<unsigned long long>(f.n),
                    f.value, f.metric.c_str());
    }
    std::fflush(stdout);
}

double submitAndTime(CommandRecorder& rec, const char* scope) {
    StageTimes times;
    rec.submitAndWait(&times);
    const StageStat* stat = times.find(scope);
    if (!stat) throw std::runtime_error(std::string("no GPU timing for scope '") + scope + "'");
    return stat->totalMs;
}

}  // namespace rt::bench
