#include "app/render_job.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "app/version.h"
#include "engine/passes/test_pattern_pass.h"
#include "engine/render/preview_renderer.h"
#include "engine/render/scene_fit.h"
#include "engine/scene/gltf_loader.h"
#include "engine/scene/scene_stats.h"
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

std::optional<glm::vec3> toVec3(const std::optional<std::array<float, 3>>& v) {
    if (!v) return std::nullopt;
    return glm::vec3((*v)[0], (*v)[1], (*v)[2]);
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

// The warm-up's wall clock without the pipelines it created on the way (passes compile some pipelines at
// first use): those are in setup/pipelines, so the two host stages do not count them twice.
double firstUseMs(const Context& ctx, std::chrono::steady_clock::time_point start, double pipelinesBefore) {
    return std::max(0.0, msSince(start) - (ctx.pipelineCreateMs() - pipelinesBefore));
}

RenderResult runTestPattern(const Context& ctx, const CliOptions& options) {
    RenderResult result;
    TestPatternPass pass(ctx);
    if (!options.noWarmup) {
        const double pipelinesBefore = ctx.pipelineCreateMs();
        auto start = std::chrono::steady_clock::now();
        renderTestPattern(ctx, pass, nullptr, nullptr, 8, 8, 1, options.seed);
        result.times.add("setup/first-use", firstUseMs(ctx, start, pipelinesBefore), "host");
    }
    result.times.add("setup/pipelines", ctx.pipelineCreateMs(), "host");
    GpuProfiler profiler(ctx);
    result.image = renderTestPattern(ctx, pass, &profiler, &result.times, options.width, options.height,
                                     options.samplesPerPixel, options.seed);
    return result;
}

BuildOptions buildOptionsFrom(const CliOptions& options) {
    BuildOptions b;
    b.builder = parseBuilderKind(options.bvhBuilder);
    b.mortonBits = parseMortonBits(options.mortonBits);
    b.centroid = parseCentroidKind(options.centroid);
    b.lattice = parseMortonLattice(options.mortonLattice);
    b.maxLeafSize = options.maxLeafSize;
    validate(b);
    return b;
}

}  // namespace

scene::LoadOptions sceneLoadOptions(const CliOptions& options) {
    scene::LoadOptions load;
    load.sceneIndex = options.sceneIndex;
    load.cameraIndex = options.cameraIndex;
    load.lookFrom = toVec3(options.lookFrom);
    load.lookAt = toVec3(options.lookAt);
    load.up = toVec3(options.up);
    load.fovDegrees = options.fovDegrees;
    if (!options.env.empty()) {
        if (auto rgb = parseRgb(options.env)) {
            load.envColor = glm::vec3((*rgb)[0], (*rgb)[1], (*rgb)[2]);
        } else {
            load.envMap = options.env;
        }
    }
    load.aspect = static_cast<float>(options.width) / static_cast<float>(options.height);
    return load;
}

std::string scenePathFor(const CliOptions& options) {
    return options.scenePath.empty() ? std::string(RT_DEFAULT_SCENE) : options.scenePath;
}

RenderResult runRenderJob(const Context& ctx, const CliOptions& options) {
    if (options.testPattern) return runTestPattern(ctx, options);
    RenderResult result;
    auto loadStart = std::chrono::steady_clock::now();
    scene::Scene scene = scene::loadScene(scenePathFor(options), sceneLoadOptions(options));
    result.times.add("scene/load", msSince(loadStart), "host");
    for (const std::string& warning : scene.warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
    if (scene.environment.equirectMap)
        std::fprintf(stderr, "warning: --env %s: the preview renderer uses a constant environment; the map is "
                             "not sampled yet\n", scene.environment.equirectMap->string().c_str());
    if (options.sceneStats && !options.quiet) std::printf("%s\n", scene::formatLoadStats(scene).c_str());

    const uint64_t pixels = static_cast<uint64_t>(options.width) * options.height;
    if (pixels > PreviewRenderer::maxPixels(ctx))
        throw std::runtime_error(
            "--width " + std::to_string(options.width) + " --height " + std::to_string(options.height) +
            " is " + std::to_string(pixels) + " pixels, more than the " +
            std::to_string(PreviewRenderer::maxPixels(ctx)) + " that " + ctx.info().name +
            " can trace in one batch (maxTexelBufferElements " +
            std::to_string(ctx.info().maxTexelBufferElements) + "); render a smaller image");
    uint64_t frameBytes = pixels * 64;  // rays, hits, image
    if (std::string problem = sceneFitProblem(scene, frameBytes, ctx.info()); !problem.empty())
        throw std::runtime_error(problem);

    BuildOptions bvhOptions = buildOptionsFrom(options);
    PreviewRenderer renderer(ctx, bvhOptions);
    PreviewSettings settings{options.width, options.height, options.samplesPerPixel, options.seed};
    if (!options.noWarmup) {
        // lavapipe compiles each shader at its first dispatch; a tiny run keeps that out of the stage times.
        const double pipelinesBefore = ctx.pipelineCreateMs();
        auto start = std::chrono::steady_clock::now();
        renderer.render(scene, PreviewSettings{8, 8, 1, options.seed}, nullptr, nullptr);
        result.times.add("setup/first-use", firstUseMs(ctx, start, pipelinesBefore), "host");
    }
    result.times.add("setup/pipelines", ctx.pipelineCreateMs(), "host");
    GpuProfiler profiler(ctx);
    PreviewStats stats;
    result.image = renderer.render(scene, settings, &profiler, &result.times, &stats);
    result.counters = {
        {"scene/triangles", static_cast<double>(scene.triangles.size())},
        {"bvh/nodes", static_cast<double>(stats.bvhNodes)},
        {"bvh/bytes", static_cast<double>(stats.bvhBytes)},
        {"bvh/build_peak_bytes", static_cast<double>(stats.buildBytes)},
        {"bvh/height", static_cast<double>(stats.bvhHeight)},
        {"trace/stack_entries", static_cast<double>(stats.traversalStack)},
        {"frame/primary_rays", static_cast<double>(options.width) * options.height * options.samplesPerPixel},
    };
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

std::string timingsJson(const Context& ctx, const CliOptions& options, const RenderResult& result, double wallMs) {
    const DeviceInfo& d = ctx.info();
    nlohmann::json opts = nlohmann::json::object();
    for (const auto& [key, value] : options.describe()) opts[key] = value;
    nlohmann::json counters = nlohmann::json::object();
    for (const auto& [key, value] : result.counters) counters[key] = value;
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
        {"stages", stageTimesToJson(result.times)},
        {"counters", counters},
        {"gpu_total_ms", result.times.topLevelTotalMs("gpu")},
        {"wall_ms", wallMs},
    };
    return report.dump(2);
}

}  // namespace rt
