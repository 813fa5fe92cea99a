#include "engine/render/preview_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <optional>
#include <vector>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/passes/camera_rays_pass.h"
#include "engine/passes/preview_shade_pass.h"
#include "engine/passes/trace_closest_pass.h"
#include "engine/passes/trace_gather_pass.h"
#include "engine/scene/scene.h"
#include "engine/stats/stage_times.h"
#include "engine/trace/ray_buffer.h"
#include "engine/trace/trace_geometry.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

struct PreviewRenderer::Impl {
    const Context& ctx;
    LbvhBuilder builder;
    TraceGatherPass gather;
    CameraRaysPass cameraRays;
    PreviewShadePass shade;
    // Built on first use: its stack size depends on the tree's depth bound.
    std::optional<TraceClosestPass> trace;

    Impl(const Context& c, const BuildOptions& options)
        : ctx(c), builder(c, options), gather(c), cameraRays(c), shade(c) {}
};

PreviewRenderer::PreviewRenderer(const Context& ctx, const BuildOptions& bvhOptions)
    : impl_(std::make_unique<Impl>(ctx, bvhOptions)) {}

PreviewRenderer::~PreviewRenderer() = default;

uint64_t PreviewRenderer::maxPixels(const Context& ctx) {
    return ctx.info().maxTexelBufferElements / gpu::kTraceTexelsPerRay;
}

namespace {
double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

RgbaImage PreviewRenderer::render(const scene::Scene& scene, const PreviewSettings& settings, GpuProfiler* profiler,
                                  StageTimes* times, PreviewStats* stats) {
    const Context& ctx = impl_->ctx;
    auto uploadStart = std::chrono::steady_clock::now();
    GpuSceneGeometry geometry = GpuSceneGeometry::upload(ctx, scene);

    // The shade pass reads these as texels (engine/passes/preview_shade_pass.h): each holds at least one.
    constexpr VkBufferUsageFlags kTexels = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    std::vector<glm::vec4> normals(std::max<size_t>(scene.normals.size(), 1), glm::vec4(0.0f));
    for (size_t i = 0; i < scene.normals.size(); ++i) normals[i] = glm::vec4(scene.normals[i], 0.0f);
    Buffer normalBuffer(ctx, normals.size() * sizeof(glm::vec4), MemoryUsage::DeviceLocal, "scene/normals",
                        kTexels);
    normalBuffer.upload(normals);
    std::vector<uint32_t> triangleMaterials = scene.triangleMaterials;
    if (triangleMaterials.empty()) triangleMaterials.push_back(0);
    Buffer materialIds(ctx, triangleMaterials.size() * 4, MemoryUsage::DeviceLocal,
                       "scene/triangle-materials", kTexels);
    materialIds.upload(triangleMaterials);
    std::vector<gpu::PreviewMaterial> materials;
    for (const scene::Material& m : scene.materials)
        materials.push_back({m.baseColorFactor, glm::vec4(m.emissive, 0.0f)});
    if (materials.empty()) materials.push_back({glm::vec4(0.0f), glm::vec4(0.0f)});
    Buffer materialBuffer(ctx, materials.size() * sizeof(gpu::PreviewMaterial), MemoryUsage::DeviceLocal,
                          "scene/preview-materials", kTexels);
    materialBuffer.upload(materials);
    if (times) times->add("scene/upload", msSince(uploadStart), "host");

    const uint64_t pixels = static_cast<uint64_t>(settings.width) * settings.height;
    RayBuffer rays(ctx, static_cast<uint32_t>(pixels), "frame/rays");
    Buffer hits(ctx, pixels * sizeof(gpu::Hit), MemoryUsage::DeviceLocal, "frame/hits", kTexels);
    Buffer image(ctx, pixels * 16, MemoryUsage::DeviceLocal, "frame/image", kTexels);
    PreviewShadeInputs shadeInputs(ctx, hits, normalBuffer, materialIds, materialBuffer, image);

    CommandRecorder rec(ctx, profiler);
    impl_->builder.record(rec, geometry);
    rec.barrier();
    TraceGpuBvh gpuBvh = traceGpuBvh(impl_->builder.bvh(), geometry);
    TraceGeometry traceGeometry(ctx, rec, impl_->gather, gpuBvh);
    rec.barrier();
    uint32_t stackNeed = traceGeometry.view().stackEntries;
    if (!impl_->trace || impl_->trace->options().stackEntries < stackNeed) {
        TracePassOptions options;
        options.stackEntries = std::max(kDefaultTraceStackEntries, stackNeed);
        impl_->trace.emplace(ctx, options);
    }

    gpu::PreviewShadePush shadePush{};
    shadePush.image = image.address();
    shadePush.environment = glm::vec4(scene.environment.radiance, 0.0f);
    shadePush.pixelCount = static_cast<uint32_t>(pixels);
    shadePush.sampleWeight = 1.0f / static_cast<float>(settings.samplesPerPixel);
    TraceLaunch launch;
    launch.rays = &rays;
    launch.results = &hits;
    launch.rayCount = static_cast<uint32_t>(pixels);
    {
        auto frame = rec.scope("frame");
        rec.fill(image, 0);
        rec.barrier();
        for (uint32_t s = 0; s < settings.samplesPerPixel; ++s) {
            impl_->cameraRays.record(rec, scene.camera, rays.buffer(), settings.width, settings.height, s,
                                     settings.seed);
            rec.barrier();
            impl_->trace->record(rec, traceGeometry.view(), launch);
            rec.barrier();
            impl_->shade.record(rec, shadePush, geometry.texels.set(), rays.set(), shadeInputs);
            rec.barrier();
        }
    }
    rec.submitAndWait(times);

    if (stats) {
        stats->bvhNodes = impl_->builder.bvh().nodeCount;
        stats->bvhBytes = impl_->builder.bvhBytes();
        stats->buildBytes = impl_->builder.deviceBytes();
        stats->traversalStack = stackNeed;
        impl_->builder.header().download(&stats->bvhHeight, 4, offsetof(gpu::BvhBuildHeader, treeHeight));
    }
    RgbaImage out;
    out.width = static_cast<int>(settings.width);
    out.height = static_cast<int>(settings.height);
    out.rgba = image.download<float>(pixels * 4);
    return out;
}

}  // namespace rt
