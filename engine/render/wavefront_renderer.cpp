#include "engine/render/wavefront_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/passes/pt_accumulate_pass.h"
#include "engine/passes/pt_generate_pass.h"
#include "engine/passes/pt_kernel.h"
#include "engine/passes/pt_queue_args_pass.h"
#include "engine/passes/pt_resolve_pass.h"
#include "engine/passes/pt_shade_pass.h"
#include "engine/passes/pt_trace_passes.h"
#include "engine/passes/ray_ordered_trace_pass.h"
#include "engine/passes/trace_gather_pass.h"
#include "engine/render/interrupted.h"
#include "engine/render/ray_reorder.h"
#include "engine/scene/scene.h"
#include "engine/shading/pt_scene_data.h"
#include "engine/stats/stage_times.h"
#include "engine/trace/ray_buffer.h"
#include "engine/trace/trace_geometry.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/bvh_build.h"
#include "shaders/shared/pt.h"

namespace rt {
namespace {

double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Paths in flight per batch unless the device or the frame asks for fewer: large enough that lavapipe's
// worker threads and a GPU's cores stay busy through the late bounces, when most paths have ended.
// On lavapipe a batch of 2^18 paths of the Cornell box takes a few seconds, which bounds how long a Ctrl-C
// waits; larger batches gained nothing measurable there.
constexpr uint64_t kDefaultBatchPathsCpu = uint64_t{1} << 18;
constexpr uint64_t kDefaultBatchPathsGpu = uint64_t{1} << 21;
// pt_accumulate loops over a pixel's paths in the batch; this bound keeps every 8-lane group far below
// lavapipe's 65535 loop iterations.
constexpr uint64_t kMaxBatchSamplesPerPixel = 1024;

// The alpha hook of lib/traverse.glsl runs only on triangles flagged alpha-masked (MASK and BLEND).
std::vector<uint32_t> alphaFlags(const scene::Scene& scene) {
    std::vector<bool> masked(scene.materials.size());
    bool any = false;
    for (size_t m = 0; m < scene.materials.size(); ++m) {
        masked[m] = scene.materials[m].alphaMode != scene::AlphaMode::Opaque;
        any = any || masked[m];
    }
    if (!any) return {};
    std::vector<uint32_t> flags(scene.triangles.size(), 0);
    for (size_t t = 0; t < scene.triangles.size(); ++t)
        if (masked[scene.triangleMaterials[t]]) flags[t] = gpu::kTraceTriangleAlphaMasked;
    return flags;
}

gpu::PtFrame cameraFrame(const scene::Camera& camera, uint32_t width, uint32_t height) {
    glm::vec3 forward = camera.target - camera.position;
    if (!(glm::length(forward) > 0.0f)) throw std::invalid_argument("the camera looks at its own position");
    forward = glm::normalize(forward);
    glm::vec3 right = glm::cross(forward, camera.up);
    if (!(glm::length(right) > 1e-6f))
        throw std::invalid_argument("the camera's up direction is parallel to its view direction");
    right = glm::normalize(right);
    const glm::vec3 up = glm::cross(right, forward);
    const float tanHalf = std::tan(0.5f * camera.fovYRadians);
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    gpu::PtFrame f{};
    f.cameraOrigin = glm::vec4(camera.position, 1.0f);
    f.cameraForward = glm::vec4(forward, 0.0f);
    f.cameraRight = glm::vec4(right * tanHalf * aspect, 0.0f);
    f.cameraUp = glm::vec4(up * tanHalf, 0.0f);
    return f;
}

// The batch's and the film's buffers.
struct FrameBuffers {
    RayBuffer queueRays[2];
    Buffer queueSlots[2];
    RayBuffer shadowRays;
    Buffer shadowSlots, shadowContribution, hits;
    Buffer throughput, radiance, aovAlbedo, aovNormalDepth;
    Buffer counters, args, truncated;
    Buffer film, filmAlbedo, filmNormalDepth;
    Buffer frameConstants;
    BindingSet frameSet;

    std::vector<TexelBufferView> views;

    FrameBuffers(const Context& ctx, const PtLayouts&, uint32_t capacity, uint32_t pixels, bool aovs) {
        constexpr VkBufferUsageFlags kTexels = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
        auto device = [&](uint64_t bytes, const char* name, VkBufferUsageFlags usage = 0) {
            return Buffer(ctx, std::max<uint64_t>(bytes, 16), MemoryUsage::DeviceLocal, name, usage);
        };
        queueRays[0] = RayBuffer(ctx, capacity, "pt/queue0-rays");
        queueRays[1] = RayBuffer(ctx, capacity, "pt/queue1-rays");
        queueSlots[0] = device(uint64_t{capacity} * 4, "pt/queue0-slots", kTexels);
        queueSlots[1] = device(uint64_t{capacity} * 4, "pt/queue1-slots", kTexels);
        shadowRays = RayBuffer(ctx, capacity, "pt/shadow-rays");
        shadowSlots = device(uint64_t{capacity} * 4, "pt/shadow-slots", kTexels);
        shadowContribution = device(uint64_t{capacity} * 16, "pt/shadow-contribution", kTexels);
        hits = device(uint64_t{capacity} * sizeof(gpu::Hit), "pt/hits", kTexels);
        throughput = device(uint64_t{capacity} * 16, "pt/throughput", kTexels);
        radiance = device(uint64_t{capacity} * 16, "pt/radiance", kTexels);
        aovAlbedo = device(aovs ? uint64_t{capacity} * 16 : 16, "pt/aov-albedo", kTexels);
        aovNormalDepth = device(aovs ? uint64_t{capacity} * 16 : 16, "pt/aov-normal-depth", kTexels);
        counters = device(gpu::kPtCounterWords * 4, "pt/counters", VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
        args = device(gpu::kPtArgsWords * 4, "pt/args");
        truncated = device(4, "pt/truncated");
        film = device(uint64_t{pixels} * 16, "pt/film");
        filmAlbedo = device(aovs ? uint64_t{pixels} * 16 : 16, "pt/film-albedo");
        filmNormalDepth = device(aovs ? uint64_t{pixels} * 16 : 16, "pt/film-normal-depth");
        frameConstants = Buffer(ctx, sizeof(gpu::PtFrame), MemoryUsage::DeviceLocal, "pt/frame",
                                VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
        frameSet = BindingSet(ctx, ptFrameBindings(), "pt/frame-set");
        frameSet.writeUniformBuffer(gpu::kPtFrameBindingConstants, frameConstants, 0, sizeof(gpu::PtFrame));
        frameSet.writeUniformBuffer(gpu::kPtFrameBindingCounters, counters, 0, gpu::kPtCounterWords * 4);
        const struct {
            uint32_t binding;
            const Buffer* buffer;
            VkFormat format;
            VkDeviceSize texelBytes;
        } texelViews[] = {
            {gpu::kPtFrameBindingQueueSlots0, &queueSlots[0], VK_FORMAT_R32_UINT, 4},
            {gpu::kPtFrameBindingQueueSlots1, &queueSlots[1], VK_FORMAT_R32_UINT, 4},
            {gpu::kPtFrameBindingHits, &hits, VK_FORMAT_R32G32B32A32_UINT, 16},
            {gpu::kPtFrameBindingThroughput, &throughput, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
            {gpu::kPtFrameBindingRadiance, &radiance, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
            {gpu::kPtFrameBindingShadowSlots, &shadowSlots, VK_FORMAT_R32_UINT, 4},
            {gpu::kPtFrameBindingShadowContribution, &shadowContribution, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
            {gpu::kPtFrameBindingAovAlbedo, &aovAlbedo, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
            {gpu::kPtFrameBindingAovNormalDepth, &aovNormalDepth, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
        };
        views.reserve(std::size(texelViews));
        for (const auto& v : texelViews) {
            views.emplace_back(ctx, *v.buffer, v.format, v.texelBytes, v.buffer->name() + "-view");
            frameSet.writeTexelBuffer(v.binding, views.back());
        }
    }

    uint64_t bytes() const {
        uint64_t sum = 0;
        for (const Buffer* b : {&queueSlots[0], &queueSlots[1], &shadowSlots, &shadowContribution, &hits, &throughput,
                                &radiance, &aovAlbedo, &aovNormalDepth, &counters, &args, &film, &filmAlbedo,
                                &filmNormalDepth})
            sum += b->sizeBytes();
        return sum + queueRays[0].buffer().sizeBytes() * 2 + shadowRays.buffer().sizeBytes();
    }

    void fillAddresses(gpu::PtFrame& f) const {
        f.throughput = throughput.address();
        f.radiance = radiance.address();
        f.aovAlbedo = aovAlbedo.address();
        f.aovNormalDepth = aovNormalDepth.address();
        f.queueRays0 = queueRays[0].buffer().address();
        f.queueRays1 = queueRays[1].buffer().address();
        f.queueSlots0 = queueSlots[0].address();
        f.queueSlots1 = queueSlots[1].address();
        f.hits = hits.address();
        f.shadowRays = shadowRays.buffer().address();
        f.shadowSlots = shadowSlots.address();
        f.shadowContribution = shadowContribution.address();
        f.counters = counters.address();
        f.film = film.address();
        f.filmAlbedo = filmAlbedo.address();
        f.filmNormalDepth = filmNormalDepth.address();
    }
};

}  // namespace

uint64_t PathTracerStats::raysTraced() const {
    uint64_t sum = 0;
    for (uint64_t r : extensionRays) sum += r;
    for (uint64_t r : shadowRays) sum += r;
    return sum;
}

// The pipelines of one feature mask (shared/pt.h: each scene gets the code of what it uses).
struct PtPipelines {
    PtGeneratePass generate;
    PtShadePass shade;
    PtAccumulatePass accumulate;
    PtResolvePass resolve;
    PtExtendPass extend;
    PtShadowPass shadow;
    // The trace stages in a RayReorder's order (its TraceOrder), built the first time one hands them one.
    std::unique_ptr<RayOrderedTracePass> ordered[2];  // extend, shadow

    PtPipelines(const Context& ctx, const PtLayouts& layouts, uint32_t features, const TracePassOptions& trace)
        : generate(ctx, layouts, features),
          shade(ctx, layouts, features),
          accumulate(ctx, layouts, features),
          resolve(ctx, layouts, features),
          extend(ctx, layouts, trace),
          shadow(ctx, layouts, trace) {}

    const RayOrderedTracePass& orderedTrace(const Context& ctx, const PtLayouts& layouts, bool shadowStage) {
        std::unique_ptr<RayOrderedTracePass>& p = ordered[shadowStage ? 1 : 0];
        if (!p)
            p = std::make_unique<RayOrderedTracePass>(
                ctx, layouts, shadowStage ? RayOrderedTracePass::Stage::Shadow : RayOrderedTracePass::Stage::Extend,
                extend.options());
        return *p;
    }
};

struct WavefrontRenderer::Impl {
    const Context& ctx;
    LbvhBuilder builder;
    TraceGatherPass gather;
    PtLayouts layouts;
    PtQueueArgsPass queueArgs;
    // Built on first use per feature mask; the trace kernels' stack size depends on the tree's depth bound.
    std::map<uint32_t, std::unique_ptr<PtPipelines>> pipelines;

    Impl(const Context& c, const BuildOptions& options)
        : ctx(c), builder(c, options), gather(c), layouts(c), queueArgs(c) {}

    PtPipelines& pipelinesFor(uint32_t features, uint32_t stackNeed) {
        std::unique_ptr<PtPipelines>& p = pipelines[features];
        if (!p || p->extend.options().stackEntries < stackNeed) {
            TracePassOptions trace;
            trace.stackEntries = std::max(kDefaultTraceStackEntries, stackNeed);
            trace.kernelSpecConstants = {features};
            p = std::make_unique<PtPipelines>(ctx, layouts, features, trace);
        }
        return *p;
    }
};

WavefrontRenderer::WavefrontRenderer(const Context& ctx, const BuildOptions& bvhOptions)
    : impl_(std::make_unique<Impl>(ctx, bvhOptions)) {}

WavefrontRenderer::~WavefrontRenderer() = default;

uint64_t WavefrontRenderer::bytesPerPath() {
    // Two extension queues (ray + slot), the shadow queue (ray + slot + contribution), hits, throughput,
    // radiance and the two AOV entries.
    return 2 * (sizeof(gpu::Ray) + 4) + (sizeof(gpu::Ray) + 4 + 16) + sizeof(gpu::Hit) + 16 + 16 + 32;
}

uint64_t WavefrontRenderer::batchPathsFor(const Context& ctx, const PathTracerSettings& settings) {
    const uint64_t pixels = uint64_t{settings.width} * settings.height;
    const uint64_t total = pixels * settings.samplesPerPixel;
    uint64_t batch = settings.batchPaths > 0 ? settings.batchPaths
                                             : (ctx.info().isCpu() ? kDefaultBatchPathsCpu : kDefaultBatchPathsGpu);
    batch = std::min(batch, total);
    batch = std::min<uint64_t>(batch, ctx.info().maxTexelBufferElements / gpu::kTraceTexelsPerRay);
    batch = std::min(batch, pixels * kMaxBatchSamplesPerPixel);
    // A quarter of the memory the device can give at most (the scene and its BVH need the rest), and never
    // a buffer past one allocation.
    const uint64_t deviceBytes = deviceMemoryBudget(ctx.info()).bytes;
    if (deviceBytes > 0) batch = std::min(batch, std::max<uint64_t>(deviceBytes / 4 / bytesPerPath(), 1));
    if (ctx.info().maxMemoryAllocationSize > 0)
        batch = std::min<uint64_t>(batch, ctx.info().maxMemoryAllocationSize / sizeof(gpu::Ray));
    batch = std::min<uint64_t>(batch, UINT32_MAX / 2);
    return std::max<uint64_t>(batch, 1);
}

PathTracerOutput WavefrontRenderer::render(const scene::Scene& scene, const RgbaImage& environmentMap,
                                           const PathTracerSettings& settings, GpuProfiler* profiler,
                                           StageTimes* times, PathTracerStats* stats,
                                           const BatchProgress& progress) {
    if (settings.width == 0 || settings.height == 0 || settings.samplesPerPixel == 0)
        throw std::invalid_argument("the path tracer needs a non-empty image and at least one sample");
    if (settings.maxDepth > gpu::kPtMaxDepth)
        throw std::invalid_argument("--max-depth " + std::to_string(settings.maxDepth) + " exceeds the limit of " +
                                    std::to_string(gpu::kPtMaxDepth));
    Impl& im = *impl_;
    const Context& ctx = im.ctx;

    auto uploadStart = std::chrono::steady_clock::now();
    GpuSceneGeometry geometry = GpuSceneGeometry::upload(ctx, scene);
    PtSceneData sceneData(ctx, scene, geometry, environmentMap);
    for (const std::string& warning : sceneData.warnings()) std::fprintf(stderr, "warning: %s\n", warning.c_str());
    std::vector<uint32_t> flags = alphaFlags(scene);
    Buffer flagBuffer;
    if (!flags.empty()) {
        flagBuffer = Buffer(ctx, flags.size() * 4, MemoryUsage::DeviceLocal, "pt/triangle-flags");
        flagBuffer.upload(flags);
    }
    if (times) times->add("scene/upload", msSince(uploadStart), "host");

    // The BVH: one submit.
    CommandRecorder rec(ctx, profiler);
    im.builder.record(rec, geometry);
    rec.barrier();
    TraceGpuBvh gpuBvh = traceGpuBvh(im.builder.bvh(), geometry);
    if (flagBuffer.valid()) gpuBvh.triangleFlags = flagBuffer.address();
    TraceGeometry traceGeometry(ctx, rec, im.gather, gpuBvh);
    rec.submitAndWait(times);
    const uint32_t stackNeed = traceGeometry.view().stackEntries;
    const uint32_t features = sceneData.features() | (settings.nextEventEstimation ? gpu::kPtFeatureNee : 0u) |
                              (settings.aovs ? gpu::kPtFeatureAovs : 0u);
    PtPipelines& pp = im.pipelinesFor(features, stackNeed);

    const auto pixels = static_cast<uint32_t>(uint64_t{settings.width} * settings.height);
    const uint64_t totalPaths = uint64_t{pixels} * settings.samplesPerPixel;
    const uint64_t batch = batchPathsFor(ctx, settings);
    FrameBuffers fb(ctx, im.layouts, static_cast<uint32_t>(batch), pixels, settings.aovs);

    gpu::PtFrame frame = cameraFrame(scene.camera, settings.width, settings.height);
    fb.fillAddresses(frame);
    frame.width = settings.width;
    frame.height = settings.height;
    frame.pixelCount = pixels;
    frame.samplesPerPixel = settings.samplesPerPixel;
    frame.seed = settings.seed;
    frame.maxDepth = settings.maxDepth;
    frame.features = features;
    frame.batchCapacity = static_cast<uint32_t>(batch);
    frame.rouletteFromBounce = settings.rouletteFromBounce;
    sceneData.fillFrame(frame);
    fb.frameConstants.upload(&frame, sizeof(frame));

    PtSets sets;
    sets.scene = sceneData.set();
    sets.frame = fb.frameSet.set();
    const VkDeviceAddress argsAddress = fb.args.address();

    auto queueArgs = [&](uint32_t countWord, uint32_t statWord, uint32_t traceArgs, uint32_t traceOrder,
                         uint32_t traceWorkgroup, uint32_t otherArgs, uint32_t otherWorkgroup) {
        gpu::PtQueueArgsPush push{};
        push.countWord = countWord;
        push.statWord = statWord;
        push.traceArgsWord = traceArgs;
        push.traceOrderWord = traceOrder;
        push.traceWorkgroup = traceWorkgroup;
        push.otherArgsWord = otherArgs;
        push.otherWorkgroup = otherWorkgroup;
        push.maxGroupsX = im.queueArgs.maxGroupsX();
        push.counters = fb.counters.address();
        push.args = fb.args.address();
        im.queueArgs.record(rec, push);
    };

    PathTracerStats local;
    PathTracerStats& st = stats ? *stats : local;
    st = PathTracerStats{};
    st.extensionRays.assign(settings.maxDepth + 1, 0);
    st.shadowRays.assign(settings.maxDepth + 1, 0);
    st.batchPaths = batch;
    st.frameBytes = fb.bytes();
    st.lightCount = sceneData.summary().lightCount;

    rec.fill(fb.film, 0);
    if (settings.aovs) {
        rec.fill(fb.filmAlbedo, 0);
        rec.fill(fb.filmNormalDepth, 0);  // depth 0 = nothing hit yet (pt_accumulate)
    }
    rec.fill(fb.truncated, 0);
    if (reorder_) reorder_->beginRender(settings.maxDepth, (totalPaths + batch - 1) / batch);
    const auto renderStart = std::chrono::steady_clock::now();
    std::vector<uint32_t> counterWords(gpu::kPtCounterWords);
    // The reorder's turn before a trace stage: the queue as it hands it over, then the barrier its order needs.
    auto reorderQueue = [&](RayBuffer* rays, Buffer* slots, Buffer* payload, uint32_t countWord, uint32_t bounce,
                            bool shadow, uint32_t traceWorkgroup, const std::string& bounceName) {
        RayQueueView view{rays, slots, payload, &fb.counters, countWord, static_cast<uint32_t>(batch), bounce, shadow,
                          scene.boundsMin, scene.boundsMax};
        view.traceWorkgroupSize = traceWorkgroup;
        view.stagePrefix = "pt/" + bounceName;
        view.traceStage = view.stagePrefix + (shadow ? "/shadow" : "/extend");
        TraceOrder order = reorder_->record(rec, view);
        rec.barrier();
        return order;
    };
    for (uint64_t first = 0; first < totalPaths; first += batch) {
        throwIfInterrupted();
        const auto count = static_cast<uint32_t>(std::min(batch, totalPaths - first));
        gpu::PtPush push{};
        push.firstPathLo = static_cast<uint32_t>(first);
        push.firstPathHi = static_cast<uint32_t>(first >> 32);
        push.pathCount = count;
        {
            auto pt = rec.scope("pt");
            rec.fill(fb.counters, 0);
            rec.barrier();
            pp.generate.record(rec, sets, push);
            rec.barrier();
            for (uint32_t bounce = 0; bounce <= settings.maxDepth; ++bounce) {
                const uint32_t current = bounce & 1u, next = current ^ 1u;
                const uint32_t currentWord = current == 0 ? gpu::kPtCounterQueue0 : gpu::kPtCounterQueue1;
                const uint32_t nextWord = next == 0 ? gpu::kPtCounterQueue0 : gpu::kPtCounterQueue1;
                const std::string bounceName = "bounce" + std::to_string(bounce);
                auto bounceScope = rec.scope(bounceName);
                push.bounce = bounce;
                rec.fill(fb.counters, 0, nextWord * 4, 4);
                rec.fill(fb.counters, 0, gpu::kPtCounterShadow * 4, 4);
                queueArgs(currentWord, gpu::kPtCounterBounceStats + 2 * bounce, gpu::kPtArgsExtend,
                          gpu::kPtArgsExtendOrder, pp.extend.workgroupSize(), gpu::kPtArgsShade,
                          pp.shade.workgroupSize());
                rec.barrier();
                TraceOrder extendOrder;
                if (reorder_)
                    extendOrder = reorderQueue(&fb.queueRays[current], &fb.queueSlots[current], nullptr, currentWord,
                                               bounce, false, pp.extend.workgroupSize(), bounceName);
                TraceLaunch extendLaunch;
                extendLaunch.rays = &fb.queueRays[current];
                extendLaunch.results = &fb.hits;
                extendLaunch.rayCount = static_cast<uint32_t>(batch);
                extendLaunch.deviceRayCount = &fb.counters;
                extendLaunch.deviceRayCountOffset = currentWord * 4;
                extendLaunch.truncated = &fb.truncated;
                if (extendOrder.reordered())
                    pp.orderedTrace(ctx, im.layouts, false)
                        .record(rec, traceGeometry.view(), extendLaunch, *extendOrder.args, extendOrder.argsOffset,
                                extendOrder.order, sets);
                else
                    pp.extend.record(rec, traceGeometry.view(), extendLaunch, fb.args, argsAddress, sets);
                rec.barrier();
                PtSets shadeSets = sets;
                shadeSets.rays = fb.queueRays[current].set();
                pp.shade.record(rec, shadeSets, push, fb.args);
                rec.barrier();
                if (bounce == settings.maxDepth) break;  // the last bounce queues no shadow rays
                if (!settings.nextEventEstimation) continue;
                {
                    auto shadowQueue = rec.scope("shadow_queue");
                    queueArgs(gpu::kPtCounterShadow, gpu::kPtCounterBounceStats + 2 * bounce + 1, gpu::kPtArgsShadow,
                              gpu::kPtArgsShadowOrder, pp.shadow.workgroupSize(), gpu::kPtNoTexture, 1);
                }
                rec.barrier();
                TraceOrder shadowOrder;
                if (reorder_)
                    shadowOrder = reorderQueue(&fb.shadowRays, &fb.shadowSlots, &fb.shadowContribution,
                                               gpu::kPtCounterShadow, bounce, true, pp.shadow.workgroupSize(),
                                               bounceName);
                TraceLaunch shadowLaunch;
                shadowLaunch.rays = &fb.shadowRays;
                shadowLaunch.results = &fb.counters;
                shadowLaunch.rayCount = static_cast<uint32_t>(batch);
                shadowLaunch.deviceRayCount = &fb.counters;
                shadowLaunch.deviceRayCountOffset = gpu::kPtCounterShadow * 4;
                shadowLaunch.truncated = &fb.truncated;
                if (shadowOrder.reordered())
                    pp.orderedTrace(ctx, im.layouts, true)
                        .record(rec, traceGeometry.view(), shadowLaunch, *shadowOrder.args, shadowOrder.argsOffset,
                                shadowOrder.order, sets);
                else
                    pp.shadow.record(rec, traceGeometry.view(), shadowLaunch, fb.args, argsAddress, sets);
                rec.barrier();
            }
            pp.accumulate.record(rec, sets, push, pixels);
            rec.barrier();
        }
        StageTimes batchTimes;  // this batch's GPU times: for the reorder's measurements, then the run's
        rec.submitAndWait(&batchTimes);
        if (times) times->merge(batchTimes);
        if (reorder_) reorder_->batchFinished(profiler ? &batchTimes : nullptr);
        fb.counters.download(counterWords.data(), counterWords.size() * 4);
        for (uint32_t b = 0; b <= settings.maxDepth; ++b) {
            st.extensionRays[b] += counterWords[gpu::kPtCounterBounceStats + 2 * b];
            st.shadowRays[b] += counterWords[gpu::kPtCounterBounceStats + 2 * b + 1];
        }
        st.nonFiniteSamples += counterWords[gpu::kPtCounterNonFinite];
        ++st.batches;
        if (progress) progress(first + count, totalPaths, st.raysTraced());
    }

    // Resolve: film to images.
    Buffer resolved(ctx, uint64_t{pixels} * 16, MemoryUsage::DeviceLocal, "pt/resolved");
    Buffer resolvedAlbedo(ctx, settings.aovs ? uint64_t{pixels} * 16 : 16, MemoryUsage::DeviceLocal,
                          "pt/resolved-albedo");
    Buffer resolvedNormalDepth(ctx, settings.aovs ? uint64_t{pixels} * 16 : 16, MemoryUsage::DeviceLocal,
                               "pt/resolved-normal-depth");
    {
        auto pt = rec.scope("pt");
        gpu::PtResolvePush push{};
        push.resolved = resolved.address();
        push.resolvedAlbedo = resolvedAlbedo.address();
        push.resolvedNormalDepth = resolvedNormalDepth.address();
        pp.resolve.record(rec, sets, push, pixels);
    }
    rec.submitAndWait(times);
    st.renderMs = msSince(renderStart);
    fb.truncated.download(&counterWords[0], 4);
    st.truncatedRays = counterWords[0];

    st.bvhNodes = im.builder.bvh().nodeCount;
    st.bvhBytes = im.builder.bvhBytes();
    st.buildBytes = im.builder.deviceBytes();
    st.traversalStack = stackNeed;
    im.builder.header().download(&st.bvhHeight, 4, offsetof(gpu::BvhBuildHeader, treeHeight));

    PathTracerOutput out;
    out.beauty.width = static_cast<int>(settings.width);
    out.beauty.height = static_cast<int>(settings.height);
    out.beauty.rgba = resolved.download<float>(uint64_t{pixels} * 4);
    if (settings.aovs) {
        std::vector<float> albedo = resolvedAlbedo.download<float>(uint64_t{pixels} * 4);
        std::vector<float> normalDepth = resolvedNormalDepth.download<float>(uint64_t{pixels} * 4);
        out.albedo.resize(uint64_t{pixels} * 3);
        out.normal.resize(uint64_t{pixels} * 3);
        out.depth.resize(pixels);
        for (uint32_t p = 0; p < pixels; ++p) {
            for (int c = 0; c < 3; ++c) {
                out.albedo[p * 3 + c] = albedo[p * 4 + c];
                out.normal[p * 3 + c] = normalDepth[p * 4 + c];
            }
            out.depth[p] = normalDepth[p * 4 + 3];
        }
    }
    return out;
}

}  // namespace rt
