#include "app/render_job.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <cstdio>

#include "app/version.h"
#include "engine/passes/test_pattern_pass.h"
#include "app/progress_bar.h"
#include "engine/raysort/ray_sorter.h"
#include "engine/render/preview_renderer.h"
#include "engine/render/wavefront_renderer.h"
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
    if (options.env == "none") {
        load.envNone = true;
    } else if (!options.env.empty()) {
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

namespace {

void checkFrameFits(const Context& ctx, const scene::Scene& scene, uint64_t frameBytes) {
    if (std::string problem = sceneFitProblem(scene, frameBytes, ctx.info()); !problem.empty())
        throw std::runtime_error(problem);
}

RenderResult runPreview(const Context& ctx, const CliOptions& options, scene::Scene& scene, RenderResult result) {
    if (scene.environment.equirectMap)
        std::fprintf(stderr, "warning: --env %s: the preview renderer uses a constant environment; the map is "
                             "not sampled\n", scene.environment.equirectMap->string().c_str());
    const uint64_t pixels = static_cast<uint64_t>(options.width) * options.height;
    if (pixels > PreviewRenderer::maxPixels(ctx))
        throw std::runtime_error(
            "--width " + std::to_string(options.width) + " --height " + std::to_string(options.height) +
            " is " + std::to_string(pixels) + " pixels, more than the " +
            std::to_string(PreviewRenderer::maxPixels(ctx)) + " that " + ctx.info().name +
            " can trace in one batch (maxTexelBufferElements " +
            std::to_string(ctx.info().maxTexelBufferElements) + "); render a smaller image");
    checkFrameFits(ctx, scene, pixels * 64);  // rays, hits, image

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


RenderResult runPathTracer(const Context& ctx, const CliOptions& options, scene::Scene& scene, RenderResult result) {
    RgbaImage environmentMap;
    if (scene.environment.equirectMap) {
        auto start = std::chrono::steady_clock::now();
        environmentMap = readExr(*scene.environment.equirectMap);
        result.times.add("scene/environment", msSince(start), "host");
    }
    PathTracerSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    settings.samplesPerPixel = options.samplesPerPixel;
    settings.seed = options.seed;
    settings.maxDepth = options.maxDepth;
    settings.nextEventEstimation = !options.noNee;
    settings.aovs = !options.aovs.empty();
    settings.batchPaths = options.batchPaths;
    const uint64_t batch = WavefrontRenderer::batchPathsFor(ctx, settings);
    const uint64_t pixels = uint64_t{options.width} * options.height;
    const RaySortSettings sortSettings = raySortSettings(options);
    const uint64_t sortBytes =
        sortSettings.mode == RaySortMode::Off ? 0 : batch * RaySorter::bytesPerRay(sortSettings);
    checkFrameFits(ctx, scene, batch * WavefrontRenderer::bytesPerPath() + pixels * 16 * 6 + sortBytes);

    WavefrontRenderer renderer(ctx, buildOptionsFrom(options));
    std::optional<RaySorter> sorter;
    if (sortSettings.mode != RaySortMode::Off) {
        sorter.emplace(ctx, sortSettings);
        renderer.setRayReorder(&*sorter);
    }
    if (!options.noWarmup) {
        const double pipelinesBefore = ctx.pipelineCreateMs();
        auto start = std::chrono::steady_clock::now();
        PathTracerSettings warmup = settings;
        warmup.width = warmup.height = 8;
        warmup.samplesPerPixel = 1;
        warmup.batchPaths = 0;
        renderer.render(scene, environmentMap, warmup, nullptr, nullptr);
        result.times.add("setup/first-use", firstUseMs(ctx, start, pipelinesBefore), "host");
    }
    result.times.add("setup/pipelines", ctx.pipelineCreateMs(), "host");

    GpuProfiler profiler(ctx);
    PathTracerStats stats;
    const uint64_t totalPaths = pixels * options.samplesPerPixel;
    ProgressBar bar(totalPaths, ProgressBar::wanted(options.quiet), "samples");
    const auto renderStart = std::chrono::steady_clock::now();
    PathTracerOutput out = renderer.render(
        scene, environmentMap, settings, &profiler, &result.times, &stats,
        [&](uint64_t done, uint64_t, uint64_t rays) { bar.update(done, rays, msSince(renderStart) / 1000.0); });
    bar.finish();
    if (!options.quiet)
        std::printf("path tracer: %u batch%s of up to %llu paths in flight (%.1f MiB of batch and film buffers), "
                    "%.3g M rays, %.3g Mrays/s over %.0f ms\n",
                    stats.batches, stats.batches == 1 ? "" : "es", static_cast<unsigned long long>(stats.batchPaths),
                    static_cast<double>(stats.frameBytes) / (1 << 20), static_cast<double>(stats.raysTraced()) / 1e6,
                    stats.renderMs > 0 ? static_cast<double>(stats.raysTraced()) / (stats.renderMs * 1e3) : 0.0,
                    stats.renderMs);

    for (uint32_t b = 0; b < stats.extensionRays.size(); ++b) {
        const std::string bounce = "pt/bounce" + std::to_string(b);
        result.times.addRays(bounce + "/extend", stats.extensionRays[b]);
        result.times.addRays(bounce + "/shadow", stats.shadowRays[b]);
    }
    result.times.addTotalsOver("pt/bounce", "pt/total");
    if (stats.nonFiniteSamples > 0)
        std::fprintf(stderr, "warning: %llu samples had a NaN or infinite radiance and were left out of the image\n",
                     static_cast<unsigned long long>(stats.nonFiniteSamples));
    if (stats.truncatedRays > 0)
        std::fprintf(stderr, "warning: %llu rays ended their traversal unfinished (the device's loop limit); "
                             "their hits may be missing\n", static_cast<unsigned long long>(stats.truncatedRays));

    result.image = std::move(out.beauty);
    for (const std::string& aov : options.aovs) {
        if (aov == "albedo") result.layers.push_back({"albedo", {"R", "G", "B"}, out.albedo});
        if (aov == "normal") result.layers.push_back({"normal", {"X", "Y", "Z"}, out.normal});
        if (aov == "depth") result.layers.push_back({"depth", {"Z"}, out.depth});
    }
    const uint64_t rays = stats.raysTraced();
    result.extraMetadata = {
        {"renderer", "wavefront path tracer"},
        {"spp", std::to_string(options.samplesPerPixel)},
        {"max_depth", std::to_string(options.maxDepth)},
        {"seed", std::to_string(options.seed)},
        {"nee", options.noNee ? "off" : "on"},
        {"batch_paths", std::to_string(stats.batchPaths)},
        {"render_ms", std::to_string(stats.renderMs)},
        {"rays_traced", std::to_string(rays)},
        {"non_finite_samples", std::to_string(stats.nonFiniteSamples)},
        {"environment", scene.environment.decision},
    };
    result.counters = {
        {"scene/triangles", static_cast<double>(scene.triangles.size())},
        {"scene/lights", static_cast<double>(stats.lightCount)},
        {"bvh/nodes", static_cast<double>(stats.bvhNodes)},
        {"bvh/bytes", static_cast<double>(stats.bvhBytes)},
        {"bvh/build_peak_bytes", static_cast<double>(stats.buildBytes)},
        {"bvh/height", static_cast<double>(stats.bvhHeight)},
        {"trace/stack_entries", static_cast<double>(stats.traversalStack)},
        {"pt/batch_paths", static_cast<double>(stats.batchPaths)},
        {"pt/batches", static_cast<double>(stats.batches)},
        {"pt/frame_bytes", static_cast<double>(stats.frameBytes)},
        {"pt/rays", static_cast<double>(rays)},
        {"pt/render_ms", stats.renderMs},
        {"pt/mrays_per_s", stats.renderMs > 0 ? static_cast<double>(rays) / (stats.renderMs * 1e3) : 0.0},
        {"pt/samples_per_s", stats.renderMs > 0 ? static_cast<double>(totalPaths) / (stats.renderMs / 1e3) : 0.0},
        {"pt/non_finite_samples", static_cast<double>(stats.nonFiniteSamples)},
        {"pt/truncated_rays", static_cast<double>(stats.truncatedRays)},
    };
    for (uint32_t b = 0; b < stats.extensionRays.size(); ++b) {
        result.counters.emplace_back("pt/bounce" + std::to_string(b) + "/extension_rays",
                                     static_cast<double>(stats.extensionRays[b]));
        result.counters.emplace_back("pt/bounce" + std::to_string(b) + "/shadow_rays",
                                     static_cast<double>(stats.shadowRays[b]));
    }
    if (sorter) {
        // Every queue's decision (auto: what it measured and chose), as counters and, unless quiet, a list.
        for (auto& counter : sorter->counters()) result.counters.push_back(std::move(counter));
        result.counters.emplace_back("sort/device_bytes", static_cast<double>(sorter->deviceBytes()));
        const std::string summary = sorter->summary();
        if (!options.quiet && !summary.empty())
            std::printf("ray sorting (--sort %s):\n%s", raySortModeName(sortSettings.mode), summary.c_str());
    }
    return result;
}

}  // namespace

RenderResult runRenderJob(const Context& ctx, const CliOptions& options) {
    if (options.testPattern) return runTestPattern(ctx, options);
    RenderResult result;
    auto loadStart = std::chrono::steady_clock::now();
    scene::Scene scene = scene::loadScene(scenePathFor(options), sceneLoadOptions(options));
    result.times.add("scene/load", msSince(loadStart), "host");
    for (const std::string& warning : scene.warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
    if (options.sceneStats && !options.quiet) std::printf("%s\n", scene::formatLoadStats(scene).c_str());
    if (!options.quiet && !scene.environment.decision.empty())
        std::printf("environment: %s\n", scene.environment.decision.c_str());
    if (options.renderer == "preview") return runPreview(ctx, options, scene, std::move(result));
    return runPathTracer(ctx, options, scene, std::move(result));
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
