#include "app/render_job.h"

#include <chrono>
#include <cstdio>

#include "app/version.h"
#include "engine/passes/test_pattern_pass.h"
#include "engine/stats/report_json.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "engine/vk/gpu_profiler.h"

namespace rt {
namespace {

double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

RgbaImage renderTestPattern(const Context& ctx, const TestPatternPass& pass, GpuProfiler* profiler, StageTimes* times,
                            uint32_t width, uint32_t height, uint32_t spp, uint32_t seed) {
    uint64_t pixels = static_cast<uint64_t>(width) * height;
    Buffer image(ctx, pixels * 16, MemoryUsage::DeviceLocal, "frame/image");
    CommandRecorder rec(ctx, profiler);
    {
        auto frame = rec.scope("frame");
        pass.record(rec, image, width, height, spp, seed);
    }
    rec.submitAndWait(times);
    RgbaImage out;
    out.width = static_cast<int>(width);
    out.height = static_cast<int>(height);
    out.rgba = image.download<float>(pixels * 4);
    return out;
}

}  // namespace

RenderResult runRenderJob(const Context& ctx, const CliOptions& options) {
    RenderResult result;
    auto start = std::chrono::steady_clock::now();
    TestPatternPass pass(ctx);
    result.times.add("setup/pipelines", ctx.pipelineCreateMs(), "host");
    if (!options.noWarmup) {
        start = std::chrono::steady_clock::now();
        renderTestPattern(ctx, pass, nullptr, nullptr, 8, 8, 1, options.seed);
        result.times.add("setup/first-use", msSince(start), "host");
    }
    GpuProfiler profiler(ctx);
    result.image = renderTestPattern(ctx, pass, &profiler, &result.times, options.width, options.height,
                                     options.samplesPerPixel, options.seed);
    return result;
}

void printDeviceList() {
    auto devices = enumerateDevices();
    for (const DeviceInfo& d : devices) {
        std::printf("%u: %s (%s)\n", d.index, d.name.c_str(), d.type.c_str());
        std::printf("   driver            %s %s (%s)\n", d.driverName.c_str(), d.driverVersionString().c_str(),
                    d.driverInfo.c_str());
        std::printf("   Vulkan API        %s\n", d.apiVersionString().c_str());
        std::printf("   subgroup size     %u (min %u, max %u)\n", d.subgroupSize, d.minSubgroupSize, d.maxSubgroupSize);
        for (size_t h = 0; h < d.heaps.size(); ++h)
            std::printf("   memory heap %zu     %.1f MiB%s\n", h, static_cast<double>(d.heaps[h].sizeBytes) / (1 << 20),
                        d.heaps[h].deviceLocal ? " (device local)" : "");
        std::printf("   maxStorageBufferRange %llu bytes\n", static_cast<unsigned long long>(d.maxStorageBufferRange));
        std::printf("   timestampPeriod   %g ns, timestampValidBits %u\n", d.timestampPeriodNs, d.timestampValidBits);
        std::printf("   usable            %s\n", d.missingFeature.empty() ? "yes" : ("no: " + d.missingFeature).c_str());
    }
}

std::string timingsJson(const Context& ctx, const CliOptions& options, const StageTimes& times, double wallMs) {
    const DeviceInfo& d = ctx.info();
    nlohmann::json opts = nlohmann::json::object();
    for (const auto& [key, value] : options.describe()) opts[key] = value;
    nlohmann::json report = {
        {"tool", "rendertool"},
        {"version", RT_VERSION},
        {"commit", RT_GIT_COMMIT},
        {"device",
         {{"name", d.name},
          {"type", d.type},
          {"driver", d.driverName},
          {"driver_info", d.driverInfo},
          {"driver_version", d.driverVersionString()},
          {"api_version", d.apiVersionString()},
          {"subgroup_size", d.subgroupSize}}},
        {"options", opts},
        {"stages", stageTimesToJson(times)},
        {"gpu_total_ms", times.topLevelTotalMs("gpu")},
        {"wall_ms", wallMs},
    };
    return report.dump(2);
}

}  // namespace rt
