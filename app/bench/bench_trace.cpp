// rendertool-bench trace: primary rays (one per pixel from the scene's camera), cosine-weighted diffuse
// bounces from their hits and shadow rays from the hits towards sampled light points (engine/trace/
// ray_sets), built once on the host and traced by our kernels (closest hit; any hit for shadow rays) on
// the chosen Vulkan device and by Embree 3 in the same run: rtcIntersect1 / rtcOccluded1 on 1 and 2
// threads, rtcIntersect8/16 / rtcOccluded8/16 on 2 threads. Checks that the hits agree, prints Mrays/s,
// our ratio to Embree's rtcIntersect1 on 2 threads (the goal on lavapipe: >= 0.5) and, from a separate
// statistics run, nodes and triangles per ray and the SIMD utilization of the traversal loops.
// Our trees: the GPU LBVH (engine/bvh/lbvh_builder, Karras, 30-bit codes, one triangle per leaf), the GPU
// PLOC tree (--bvh ploc) and the CPU binned-SAH reference (one triangle per leaf); Embree builds its own (default quality). Without
// --quick, every loop structure is timed as well (on the LBVH).
#include "app/bench/bench_trace.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "engine/bvh/cpu_lbvh.h"
#include "engine/bvh/cpu_sah_builder.h"
#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/passes/trace_any_pass.h"
#include "engine/passes/trace_closest_pass.h"
#include "engine/passes/trace_gather_pass.h"
#include "engine/scene/gltf_loader.h"
#include "engine/stats/stage_times.h"
#include "engine/trace/ray_buffer.h"
#include "engine/trace/ray_sets.h"
#include "engine/trace/trace_geometry.h"
#include "engine/trace/trace_stats.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "engine/vk/gpu_profiler.h"

namespace rt::bench {
namespace {

constexpr uint32_t kSeed = 20240611;
constexpr uint32_t kLightPoints = 256;
constexpr size_t kChunkRays = 2048;  // rays per work item of the 2-thread Embree runs
constexpr float kTRelTolerance = 1e-3f;
constexpr double kAgreementGoal = 0.999;
const char* kLoopNames[] = {"while-while", "if-if", "speculative", "step-leaves", "packet"};


// Runs fn(begin, end) over [0, n) in chunks on `threads` threads (dynamic, so slow chunks balance out).
void parallelChunks(size_t n, uint32_t threads, const std::function<void(size_t, size_t)>& fn) {
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t begin; (begin = next.fetch_add(kChunkRays)) < n;)
            fn(begin, std::min(n, begin + kChunkRays));
    };
    std::vector<std::thread> pool;
    for (uint32_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
}

template <int W>
struct Packet;
template <>
struct Packet<8> {
    using RayHit = RTCRayHit8;
    using Ray = RTCRay8;
    static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
        rtcIntersect8(v, s, c, r);
    }
    static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) {
        rtcOccluded8(v, s, c, r);
    }
};
template <>
struct Packet<16> {
    using RayHit = RTCRayHit16;
    using Ray = RTCRay16;
    static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
        rtcIntersect16(v, s, c, r);
    }
    static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) {
        rtcOccluded16(v, s, c, r);
    }
};

// Our ray as Embree's single ray: same origin, direction, tMin and tMax; time 0, all masks on.
RTCRay embreeRay(const gpu::Ray& r) {
    return RTCRay{r.originTMin.x,    r.originTMin.y,    r.originTMin.z,
                  r.originTMin.w,    r.directionTMax.x, r.directionTMax.y,
                  r.directionTMax.z, 0.0f,              r.directionTMax.w,
                  0xFFFFFFFFu,       0,                 0};
}

template <class R>
void setRay(R& r, int k, const gpu::Ray& ray) {
    r.org_x[k] = ray.originTMin.x, r.org_y[k] = ray.originTMin.y, r.org_z[k] = ray.originTMin.z;
    r.tnear[k] = ray.originTMin.w;
    r.dir_x[k] = ray.directionTMax.x, r.dir_y[k] = ray.directionTMax.y, r.dir_z[k] = ray.directionTMax.z;
    r.time[k] = 0.0f;
    r.tfar[k] = ray.directionTMax.w;
    r.mask[k] = 0xFFFFFFFFu, r.id[k] = 0, r.flags[k] = 0;
}

class EmbreeScene {
public:
    EmbreeScene(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles) {
        device_ = rtcNewDevice("threads=2");
        if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed");
        scene_ = rtcNewScene(device_);
        RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                              RTC_FORMAT_FLOAT3, 12, positions.size()));
        auto* idx = static_cast<uint32_t*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, triangles.size()));
        std::memcpy(v, positions.data(), positions.size_bytes());
        std::memcpy(idx, triangles.data(), triangles.size_bytes());
        rtcCommitGeometry(geom);
        rtcAttachGeometry(scene_, geom);
        rtcReleaseGeometry(geom);
        rtcCommitScene(scene_);
    }
    ~EmbreeScene() {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    void intersect1(std::span<const gpu::Ray> rays, std::span<gpu::Hit> hits, size_t begin,
                    size_t end) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (size_t i = begin; i < end; ++i) {
            RTCRayHit rh;
            const gpu::Ray& r = rays[i];
            rh.ray = embreeRay(r);
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene_, &ctx, &rh);
            bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
            hits[i] = {hit ? rh.ray.tfar : r.directionTMax.w, hit ? rh.hit.primID : gpu::kHitMiss,
                       hit ? glm::vec2(rh.hit.u, rh.hit.v) : glm::vec2(0.0f)};
        }
    }
    void occluded1(std::span<const gpu::Ray> rays, std::span<uint32_t> occluded, size_t begin,
                   size_t end) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (size_t i = begin; i < end; ++i) {
            const gpu::Ray& r = rays[i];
            RTCRay ray = embreeRay(r);
            rtcOccluded1(scene_, &ctx, &ray);
            occluded[i] = ray.tfar < 0.0f ? 1u : 0u;  // Embree sets tfar = -inf for an occluded ray
        }
    }
    template <int W>
    void intersectN(std::span<const gpu::Ray> rays, std::span<gpu::Hit> hits, size_t begin,
                    size_t end) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        alignas(64) typename Packet<W>::RayHit rh;
        alignas(64) int valid[W];
        for (size_t base = begin; base < end; base += W) {
            for (int k = 0; k < W; ++k) {
                valid[k] = base + k < end ? -1 : 0;
                setRay(rh.ray, k, rays[std::min(base + k, end - 1)]);
                rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            }
            Packet<W>::intersect(valid, scene_, &ctx, &rh);
            for (int k = 0; k < W && base + k < end; ++k) {
                bool hit = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
                hits[base + k] = {rh.ray.tfar[k], hit ? rh.hit.primID[k] : gpu::kHitMiss,
                                  glm::vec2(rh.hit.u[k], rh.hit.v[k])};
            }
        }
    }
    template <int W>
    void occludedN(std::span<const gpu::Ray> rays, std::span<uint32_t> occluded, size_t begin,
                   size_t end) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        alignas(64) typename Packet<W>::Ray ray;
        alignas(64) int valid[W];
        for (size_t base = begin; base < end; base += W) {
            for (int k = 0; k < W; ++k) {
                valid[k] = base + k < end ? -1 : 0;
                setRay(ray, k, rays[std::min(base + k, end - 1)]);
            }
            Packet<W>::occluded(valid, scene_, &ctx, &ray);
            for (int k = 0; k < W && base + k < end; ++k) occluded[base + k] = ray.tfar[k] < 0.0f ? 1u : 0u;
        }
    }

private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

struct RaySet {
    std::string name;  // "primary", "diffuse", "shadow"
    std::vector<gpu::Ray> rays;
    bool shadow = false;
};

class TraceBench {
public:
    TraceBench(const BenchOptions& options, Context& ctx)
        : options_(options),
          ctx_(ctx),
          profiler_(ctx),
          rec_(ctx, &profiler_),
          reporter_("trace", options, ctx),
          gather_(ctx) {}

    int run() {
        if (const char* loop = std::getenv("RENDERTOOL_BENCH_TRACE_LOOP")) {
            auto it = std::find_if(std::begin(kLoopNames), std::end(kLoopNames),
                                   [&](const char* name) { return std::strcmp(name, loop) == 0; });
            if (it == std::end(kLoopNames))
                throw std::runtime_error(std::string("RENDERTOOL_BENCH_TRACE_LOOP: unknown loop structure '") +
                                         loop + "' (while-while, if-if, speculative, step-leaves or packet)");
            loop_ = static_cast<uint32_t>(it - std::begin(kLoopNames));
        }
        width_ = options_.quick ? 256 : 640;
        height_ = options_.quick ? 192 : 480;
        reporter_.header(
            "Rays: " + std::to_string(width_) + "x" + std::to_string(height_) +
            " primary, one diffuse bounce and one shadow ray per primary hit (seed " + std::to_string(kSeed) +
            "). Ours: GPU timestamps of the trace scope, median of " + std::to_string(options_.timedRuns()) +
            " runs after " + std::to_string(options_.warmup) +
            " warm-up, on the GPU LBVH and on the CPU binned-SAH tree; Embree 3: wall clock, same "
            "rays, same run, its own BVH. Ratio = ours / baseline (goal on lavapipe: >= 0.5 against "
            "rtcIntersect1 on 2 threads); '... speed-vs-...-paired' is that ratio from runs of ours and "
            "Embree's alternating one by one (median of Embree ms / ours), the figure to trust on a machine "
            "whose speed drifts.");
        std::vector<std::string> names = options_.quick && !benchScenesChosen()
                                             ? std::vector<std::string>{"chinesedragon", "sampleroom"}
                                             : std::vector<std::string>{};
        // A scene is named by its folder (shared/scenes/<name>/<file>.gltf) or, loose, by its file stem.
        std::vector<std::filesystem::path> files;
        for (const auto& file : benchSceneFiles()) {
            std::string folder = file.parent_path().filename().string(), stem = file.stem().string();
            if (names.empty() || std::find(names.begin(), names.end(), folder) != names.end() ||
                std::find(names.begin(), names.end(), stem) != names.end())
                files.push_back(file);
        }
        if (files.empty())
            throw std::runtime_error("no scenes found (searched $RENDERTOOL_BENCH_SCENES or " +
                                     defaultSharedScenesDir().string() + ")");
        std::sort(files.begin(), files.end());
        for (const auto& file : files) benchScene(file);
        if (ctx_.validationMessageCount() > 0) {
            std::fprintf(stderr, "rendertool-bench: the validation layer reported messages\n");
            return 3;
        }
        return failed_ ? 2 : 0;
    }

private:
    void benchScene(const std::filesystem::path& file) {
        scene::LoadOptions load;
        load.aspect = static_cast<float>(width_) / static_cast<float>(height_);
        scene::Scene scene = scene::loadScene(file, load);
        std::string name = file.parent_path().filename().string();
        trace::TriangleMesh mesh{scene.positions, scene.triangles};

        // Our trees: the GPU LBVH the renderer builds, the GPU PLOC tree (--bvh ploc), and the CPU
        // binned-SAH reference builder's (one triangle per leaf) to show what tree quality is worth.
        GpuSceneGeometry gpuScene = GpuSceneGeometry::upload(ctx_, scene);
        LbvhBuilder builder(ctx_, BuildOptions{});
        builder.record(rec_, gpuScene);
        rec_.barrier();
        TraceGeometry lbvh(ctx_, rec_, gather_, traceGpuBvh(builder.bvh(), gpuScene));
        LbvhBuilder plocBuilder(ctx_, BuildOptions{BuilderKind::Ploc});
        plocBuilder.record(rec_, gpuScene);
        rec_.barrier();
        TraceGeometry ploc(ctx_, rec_, gather_, traceGpuBvh(plocBuilder.bvh(), gpuScene));
        rec_.submitAndWait();
        BvhHost sahTree = buildBinnedSahCpu(triangleBoxes(scene.positions, scene.triangles));
        TraceGeometry sah(ctx_, scene.positions, scene.triangles,
                          TraceHostBvh{sahTree.nodes, sahTree.primIndices});
        EmbreeScene embree(scene.positions, scene.triangles);

        RaySet primary{"primary", trace::makePrimaryRays(scene.camera, width_, height_)};
        std::vector<gpu::Hit> primaryHits(primary.rays.size());
        parallelChunks(primary.rays.size(), 2,
                       [&](size_t b, size_t e) { embree.intersect1(primary.rays, primaryHits, b, e); });
        RaySet diffuse{"diffuse", trace::makeDiffuseRays(mesh, primary.rays, primaryHits, kSeed)};
        std::vector<glm::vec3> lights = trace::sampleLightPoints(scene, kLightPoints, kSeed);
        RaySet shadow{"shadow", trace::makeShadowRays(mesh, primary.rays, primaryHits, lights, kSeed), true};

        auto optionsFor = [this](const TraceGeometry& g) {
            TracePassOptions o;
            o.loop = loop_;
            o.stackEntries = std::max(kDefaultTraceStackEntries, (g.stackEntries() + 15) / 16 * 16);
            return o;
        };
        std::string tris = " (" + std::to_string(scene.triangles.size()) + " tris)";
        for (const RaySet* set : {&primary, &diffuse, &shadow}) {
            if (set->rays.empty()) continue;
            EmbreeResults e = timeEmbree(*set, embree);
            benchSet(name + "/" + set->name + " lbvh" + tris, *set, lbvh, embree, e, optionsFor(lbvh),
                     !options_.quick);
            benchSet(name + "/" + set->name + " ploc" + tris, *set, ploc, embree, e, optionsFor(ploc), false);
            benchSet(name + "/" + set->name + " sah" + tris, *set, sah, embree, e, optionsFor(sah), false);
        }
    }

    double embreeMedian(size_t n, uint32_t threads, const std::function<void(size_t, size_t)>& fn) {
        return medianMs(options_.warmup, options_.timedRuns(),
                        [&] { return wallMs([&] { parallelChunks(n, threads, fn); }); });
    }

    // One kernel configuration, built once: each call traces the set once and returns the dispatch's GPU
    // ms, leaving the results in `results`.
    std::function<double()> ourRun(const RaySet& set, const TraceGeometry& geometry,
                                   const TracePassOptions& passOptions, const RayBuffer& rays,
                                   Buffer& results) {
        TraceLaunch launch{&rays, &results, static_cast<uint32_t>(set.rays.size())};
        TraceGeometryView view = geometry.view();
        if (set.shadow) {
            auto pass = std::make_shared<TraceAnyPass>(ctx_, passOptions);
            return [this, pass, view, launch] {
                pass->record(rec_, view, launch);
                return submitAndTime(rec_, "trace/any");
            };
        }
        auto pass = std::make_shared<TraceClosestPass>(ctx_, passOptions);
        return [this, pass, view, launch] {
            pass->record(rec_, view, launch);
            return submitAndTime(rec_, "trace/closest");
        };
    }

    // Times one kernel configuration; returns ms and leaves the results in `results`.
    double timeOurs(const RaySet& set, const TraceGeometry& geometry, const TracePassOptions& passOptions,
                    const RayBuffer& rays, Buffer& results) {
        return medianMs(options_.warmup, options_.timedRuns(),
                        ourRun(set, geometry, passOptions, rays, results));
    }

    // Our rate over Embree's rtcIntersect1 / rtcOccluded1 on 2 threads from runs that alternate one by one:
    // the median of Embree ms / our ms over the pairs. This VM's speed drifts by 20-40 % within minutes, so
    // two medians taken seconds apart (the Mrays/s figures) can be that far off the ratio of the two.
    double pairedSpeedRatio(const RaySet& set, const TraceGeometry& geometry,
                            const TracePassOptions& passOptions, const RayBuffer& rays, Buffer& results,
                            const EmbreeScene& embree) {
        const size_t n = set.rays.size();
        std::vector<gpu::Hit> hits(set.shadow ? 0 : n);
        std::vector<uint32_t> occluded(set.shadow ? n : 0);
        auto embreeOnce = [&] {
            return wallMs([&] {
                parallelChunks(n, 2, [&](size_t b, size_t e) {
                    if (set.shadow)
                        embree.occluded1(set.rays, occluded, b, e);
                    else
                        embree.intersect1(set.rays, hits, b, e);
                });
            });
        };
        std::function<double()> oursOnce = ourRun(set, geometry, passOptions, rays, results);
        for (uint32_t i = 0; i < options_.warmup; ++i) oursOnce(), embreeOnce();
        std::vector<double> ratios;
        for (uint32_t i = 0; i < std::max(options_.timedRuns(), 1u); ++i) {
            double ours = oursOnce();
            ratios.push_back(embreeOnce() / ours);
        }
        return median(ratios);
    }

    trace::TraceStatsSummary statistics(const RaySet& set, const TraceGeometry& geometry,
                                        TracePassOptions passOptions, const RayBuffer& rays, Buffer& results,
                                        uint32_t& truncated) {
        uint32_t n = static_cast<uint32_t>(set.rays.size());
        passOptions.statistics = true;
        Buffer rayStats(ctx_, uint64_t{n} * sizeof(gpu::TraceRayStats), MemoryUsage::DeviceLocal,
                        "bench/ray-stats");
        uint32_t groups = traceGroupStatsCount(ctx_, n);
        Buffer groupStats(ctx_, uint64_t{groups} * sizeof(gpu::TraceGroupStats), MemoryUsage::DeviceLocal,
                          "bench/group-stats");
        Buffer truncatedCount(ctx_, 4, MemoryUsage::DeviceLocal, "bench/truncated");
        TraceLaunch launch{&rays, &results, n};
        launch.rayStats = &rayStats;
        launch.groupStats = &groupStats;
        launch.truncated = &truncatedCount;
        rec_.fill(groupStats, 0);
        rec_.fill(truncatedCount, 0);
        rec_.barrier();
        if (set.shadow) {
            TraceAnyPass pass(ctx_, passOptions);
            pass.record(rec_, geometry.view(), launch);
            rec_.submitAndWait();
        } else {
            TraceClosestPass pass(ctx_, passOptions);
            pass.record(rec_, geometry.view(), launch);
            rec_.submitAndWait();
        }
        truncated = truncatedCount.download<uint32_t>(1)[0];
        return trace::summarizeTraceStats(rayStats.download<gpu::TraceRayStats>(n),
                                          groupStats.download<gpu::TraceGroupStats>(groups),
                                          ctx_.subgroupSize());
    }

    struct EmbreeResults {
        std::vector<const char*> names;
        std::vector<double> mrays;  // per variant; [1] is rtcIntersect1 / rtcOccluded1 on 2 threads
        std::vector<gpu::Hit> hits;
        std::vector<uint32_t> occluded;
    };

    EmbreeResults timeEmbree(const RaySet& set, const EmbreeScene& embree) {
        const size_t n = set.rays.size();
        EmbreeResults e;
        e.hits.resize(n);
        e.occluded.resize(n);
        std::span<const gpu::Ray> r = set.rays;
        struct Variant {
            const char* name;
            uint32_t threads;
            std::function<void(size_t, size_t)> fn;
        };
        std::vector<Variant> variants;
        if (set.shadow) {
            auto o1 = [&](size_t b, size_t x) { embree.occluded1(r, e.occluded, b, x); };
            variants = {{"embree_rtcOccluded1_1t", 1, o1},
                        {"embree_rtcOccluded1_2t", 2, o1},
                        {"embree_rtcOccluded8_2t", 2,
                         [&](size_t b, size_t x) { embree.occludedN<8>(r, e.occluded, b, x); }},
                        {"embree_rtcOccluded16_2t", 2,
                         [&](size_t b, size_t x) { embree.occludedN<16>(r, e.occluded, b, x); }}};
        } else {
            auto i1 = [&](size_t b, size_t x) { embree.intersect1(r, e.hits, b, x); };
            variants = {{"embree_rtcIntersect1_1t", 1, i1},
                        {"embree_rtcIntersect1_2t", 2, i1},
                        {"embree_rtcIntersect8_2t", 2,
                         [&](size_t b, size_t x) { embree.intersectN<8>(r, e.hits, b, x); }},
                        {"embree_rtcIntersect16_2t", 2,
                         [&](size_t b, size_t x) { embree.intersectN<16>(r, e.hits, b, x); }}};
        }
        for (const Variant& v : variants) {
            e.names.push_back(v.name);
            e.mrays.push_back(double(n) / (embreeMedian(n, v.threads, v.fn) * 1e3));
        }
        // The packet runs wrote last; rerun the single-ray kernel for the reference answers.
        parallelChunks(n, 2, variants[1].fn);
        return e;
    }

    // Our figures for one ray set on one tree: Mrays/s against every Embree variant, agreement, and the
    // statistics run. `full`: also the loop-structure sweep (without --quick).
    void benchSet(const std::string& caseName, const RaySet& set, const TraceGeometry& geometry,
                  const EmbreeScene& embree, const EmbreeResults& e, const TracePassOptions& passOptions,
                  bool full) {
        const size_t n = set.rays.size();
        RayBuffer rays(ctx_, static_cast<uint32_t>(n), "bench/rays");
        rays.upload(set.rays);
        Buffer results(ctx_, n * sizeof(gpu::Hit), MemoryUsage::DeviceLocal, "bench/results");
        double ours = double(n) / (timeOurs(set, geometry, passOptions, rays, results) * 1e3);
        bool goal = ours >= 0.5 * e.mrays[1];
        for (size_t v = 0; v < e.names.size(); ++v)
            reporter_.report({caseName, n, "Mrays/s", ours, e.names[v], e.mrays[v],
                              v == 1 ? (goal ? "goal >= 0.5x met" : "goal >= 0.5x missed") : ""});
        checkAgreement(caseName, set, results, e.hits, e.occluded);
        double paired = pairedSpeedRatio(set, geometry, passOptions, rays, results, embree);
        reporter_.report({caseName + " speed-vs-" + std::string(e.names[1]) + "-paired", n, "x", paired, "",
                          0,
                          std::string("median over alternating runs of Embree ms / ours; ") +
                              (paired >= 0.5 ? "goal >= 0.5 met" : "goal >= 0.5 missed")});

        uint32_t truncated = 0;
        trace::TraceStatsSummary s = statistics(set, geometry, passOptions, rays, results, truncated);
        reporter_.report({caseName + " nodes/ray", n, "nodes", s.nodesPerRay});
        reporter_.report({caseName + " tris/ray", n, "triangles", s.trianglesPerRay});
        reporter_.report({caseName + " simd node loop", n, "%active", 100.0 * s.nodeLoopUtilization});
        reporter_.report({caseName + " simd leaf loop", n, "%active", 100.0 * s.leafLoopUtilization});
        reporter_.report({caseName + " simd both loops", n, "%active", 100.0 * s.utilization});
        reporter_.report({caseName + " max iterations", n, "per subgroup", double(s.maxSubgroupIterations)});
        if (truncated) {
            std::fprintf(stderr, "%s: %u rays did not finish (loop limiter or stack)\n", caseName.c_str(),
                         truncated);
            failed_ = true;
        }
        if (!full) return;
        for (uint32_t loop = 0; loop <= gpu::kTraceLoopPacket; ++loop) {
            TracePassOptions o = passOptions;
            o.loop = loop;
            double ms = timeOurs(set, geometry, o, rays, results);
            reporter_.report({caseName + " loop=" + kLoopNames[loop], n, "Mrays/s", double(n) / (ms * 1e3),
                              e.names[1], e.mrays[1]});
        }
    }

    void checkAgreement(const std::string& caseName, const RaySet& set, const Buffer& results,
                        const std::vector<gpu::Hit>& eHits, const std::vector<uint32_t>& eOccluded) {
        const size_t n = set.rays.size();
        size_t agree = 0, listed = 0;
        auto list = [&](size_t i, const std::string& what) {
            if (listed++ < 10) std::fprintf(stderr, "%s: ray %zu: %s\n", caseName.c_str(), i, what.c_str());
        };
        if (set.shadow) {
            std::vector<uint32_t> ours = results.download<uint32_t>(n);
            for (size_t i = 0; i < n; ++i) {
                bool o = ours[i] != gpu::kHitMiss;
                if (o == (eOccluded[i] != 0))
                    ++agree;
                else
                    list(i, std::string("ours ") + (o ? "occluded" : "unoccluded") + ", Embree the opposite");
            }
        } else {
            std::vector<gpu::Hit> ours = results.download<gpu::Hit>(n);
            for (size_t i = 0; i < n; ++i) {
                const gpu::Hit &a = ours[i], &b = eHits[i];
                bool sameT = a.triangle == gpu::kHitMiss ||
                             std::fabs(a.t - b.t) <= kTRelTolerance * std::max(1.0f, b.t);
                if (a.triangle == b.triangle && sameT) {
                    ++agree;
                    continue;
                }
                auto id = [](uint32_t t) {
                    return t == gpu::kHitMiss ? std::string("miss") : std::to_string(t);
                };
                list(i, "ours " + id(a.triangle) + " t " + std::to_string(a.t) + ", Embree " +
                            id(b.triangle) + " t " + std::to_string(b.t));
            }
        }
        if (listed > 10) std::fprintf(stderr, "%s: ... %zu disagreements in all\n", caseName.c_str(), listed);
        double share = double(agree) / double(n);
        reporter_.report({caseName + " agreement", n, set.shadow ? "%same_occlusion" : "%same_triangle",
                          100.0 * share, "", 0, share >= kAgreementGoal ? "" : "below 99.9%"});
        if (share < kAgreementGoal) failed_ = true;
    }

    const BenchOptions& options_;
    Context& ctx_;
    GpuProfiler profiler_;
    CommandRecorder rec_;
    Reporter reporter_;
    TraceGatherPass gather_;
    uint32_t width_ = 0, height_ = 0;
    uint32_t loop_ = kDefaultTraceLoop;  // the main figures' loop structure ($RENDERTOOL_BENCH_TRACE_LOOP)
    bool failed_ = false;
};

}  // namespace

int runTraceBench(const BenchOptions& options) {
    ContextOptions contextOptions;
    contextOptions.deviceSelector = options.device;
    contextOptions.validation = options.validation;
    Context ctx(contextOptions);
    TraceBench bench(options, ctx);
    return bench.run();
}

}  // namespace rt::bench
