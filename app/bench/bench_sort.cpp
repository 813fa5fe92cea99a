// rendertool-bench sort: what ray sorting (engine/raysort/ray_sorter.h, Garanzha and Loop 2010) costs and
// buys, on this device.
//
// 1. The seed's cases, on each scene, at the seed's 1024 x 768 (also with --quick): primary rays (one per
//    pixel) and soft-shadow rays (16 per primary hit towards points on an area light, the scene's emitters or the
//    stand-in of engine/trace/ray_sets.h). Each set is traced unsorted and, after the sorter's gl steps, in
//    sorted order (gathered on the host, so the plain trace kernels run on both); runs alternate one by one,
//    and the figure to trust is the median of the per-run ratios.
// 2. The path tracer's own queues, bounces 1-4 (the diffuse bounces) and their shadow queues: whole renders
//    with each sorter configuration and without one, alternating round by round (the same paths every
//    time: only the order of work differs, the pixels are identical), per bounce and queue the sort's
//    steps and the trace stage against the unsorted trace of the same round.
// 3. Statistics of those queues, captured from one render: nodes per ray and SIMD utilization of the
//    traversal loops (the trace kernels' statistics mode), unsorted and sorted, and how scrambled each
//    queue is (neighbours with equal keys, mean key distance between neighbours, as a share of the key
//    range), with the compression ratio.
// Times are GPU timestamps; a `ratio` of two times below 1 means faster than the baseline.
#include "app/bench/bench_sort.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/bench/bench_queue_capture.h"
#include "app/bench/bench_sort_configs.h"
#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/passes/trace_any_pass.h"
#include "engine/passes/trace_closest_pass.h"
#include "engine/passes/trace_gather_pass.h"
#include "engine/raysort/auto_sort_policy.h"
#include "engine/raysort/ray_sort_key.h"
#include "engine/raysort/ray_sorter.h"
#include "engine/render/wavefront_renderer.h"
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
#include "shaders/shared/raysort.h"

namespace rt::bench {
namespace {

constexpr uint32_t kSeed = 20240611;
constexpr uint32_t kLightPoints = 256;
constexpr uint32_t kShadowSamples = 16;
constexpr uint32_t kFirstBounce = 1, kLastBounce = 4;  // the diffuse bounces
const char* kSteps[] = {"hash", "compress", "sort", "decompress", "packets", "gather"};

// How scrambled a queue is, from its keys in queue order.
struct Scramble {
    double equalNeighbours = 0;  // share of neighbours with the same key
    double keyDistance = 0;      // mean |key[i] - key[i - 1]| over the key range
};

Scramble scrambleOf(const std::vector<uint64_t>& keys, uint32_t keyBits) {
    Scramble s;
    if (keys.size() < 2) return s;
    double equal = 0, distance = 0;
    for (size_t i = 1; i < keys.size(); ++i) {
        equal += keys[i] == keys[i - 1] ? 1 : 0;
        distance += keys[i] > keys[i - 1] ? double(keys[i] - keys[i - 1]) : double(keys[i - 1] - keys[i]);
    }
    const double pairs = double(keys.size() - 1);
    s.equalNeighbours = equal / pairs;
    s.keyDistance = distance / pairs / std::ldexp(1.0, int(keyBits));
    return s;
}

// One render's per-bounce figures.
struct BounceTimes {
    double traceMs[2] = {0, 0};  // extension, shadow
    double sortMs[2] = {0, 0};
    double stepMs[2][std::size(kSteps)] = {};
};

struct RenderRun {
    std::vector<BounceTimes> bounces;
    std::vector<uint64_t> rays[2];
    double frameMs = 0;  // every pt/* stage
    std::vector<RaySortQueueReport> reports;
};

class SortBench {
public:
    SortBench(const BenchOptions& options, Context& ctx)
        : options_(options), ctx_(ctx), profiler_(ctx), rec_(ctx, &profiler_), reporter_("sort", options, ctx),
          gather_(ctx) {}

    int run() {
        reporter_.header(
            "Ray sorting (Garanzha and Loop 2010). Seed cases: primary and 16-sample soft-shadow rays, traced "
            "unsorted and in the gl order (gathered on the host), runs alternating, median of the per-run "
            "ratios. Path tracer: whole renders per sorter configuration and without one, rounds alternating, "
            "per bounce and queue the sort's steps and trace stage against the unsorted trace of the same "
            "round (GPU timestamps, median of " +
            std::to_string(options_.timedRuns()) +
            " rounds). Ratios of times below 1 are faster. Goal on the diffuse bounces: (sort + sorted "
            "trace) / unsorted trace <= 0.8.");
        std::vector<std::filesystem::path> files;
        const std::vector<std::string> quickNames = {"chinesedragon", "sampleroom"};
        for (const auto& file : benchSceneFiles()) {
            const std::string folder = file.parent_path().filename().string();
            if (!benchScenesChosen() && file.string().find("/khronos/") != std::string::npos) continue;
            if (options_.quick && !benchScenesChosen() &&
                std::find(quickNames.begin(), quickNames.end(), folder) == quickNames.end())
                continue;
            files.push_back(file);
        }
        if (files.empty())
            throw std::runtime_error("no scenes found (searched $RENDERTOOL_BENCH_SCENES or " +
                                     defaultSharedScenesDir().string() + ")");
        for (const auto& file : files) {
            seedCases(file);
            pathTracerCases(file);
        }
        if (ctx_.validationMessageCount() > 0) {
            std::fprintf(stderr, "rendertool-bench: the validation layer reported messages\n");
            return 3;
        }
        return 0;
    }

private:
    static std::string sceneName(const std::filesystem::path& file) { return file.parent_path().filename().string(); }

    // The seed cases and the captured queues are sorted with the first sorting configuration that is not
    // auto (gl with its defaults unless $RENDERTOOL_BENCH_SORT_CONFIGS says otherwise), through its
    // permutation (gathered on the host).
    RaySortSettings statisticsSettings() const {
        for (const SortConfig& c : sortBenchConfigs(options_.quick))
            if (c.settings && c.settings->mode != RaySortMode::Auto) {
                RaySortSettings s = *c.settings;
                s.orderUse = RayOrderUse::Permutation;
                return s;
            }
        RaySortSettings gl;
        gl.mode = RaySortMode::Gl;
        return gl;
    }

    // ---- 1. the seed's cases -------------------------------------------------------------------------------

    // The scene on the GPU, its LBVH (default options) and the trace geometry viewing it, built and gathered
    // in one submit; kept together since the trace geometry borrows the tree's nodes.
    struct BuiltGeometry {
        GpuSceneGeometry scene;
        LbvhBuilder builder;
        std::unique_ptr<TraceGeometry> trace;
        BuiltGeometry(Context& ctx, const scene::Scene& s)
            : scene(GpuSceneGeometry::upload(ctx, s)), builder(ctx, BuildOptions{}) {}
    };
    std::unique_ptr<BuiltGeometry> buildGeometry(const scene::Scene& scene) {
        auto built = std::make_unique<BuiltGeometry>(ctx_, scene);
        built->builder.record(rec_, built->scene);
        rec_.barrier();
        built->trace = std::make_unique<TraceGeometry>(ctx_, rec_, gather_, traceGpuBvh(built->builder.bvh(), built->scene));
        rec_.submitAndWait();
        return built;
    }

    void seedCases(const std::filesystem::path& file) {
        const uint32_t width = 1024, height = 768;  // the seed's size: how scrambled and how large the sets are
        scene::LoadOptions load;
        load.aspect = float(width) / float(height);
        const scene::Scene scene = scene::loadScene(file, load);
        const std::string name = sceneName(file);
        const auto built = buildGeometry(scene);
        const TraceGeometry& geometry = *built->trace;

        const std::vector<gpu::Ray> primary = trace::makePrimaryRays(scene.camera, width, height);
        const std::vector<gpu::Hit> hits = traceClosest(primary, geometry);
        // 16 shadow rays per primary hit, consecutive, each towards its own light sample.
        std::vector<gpu::Ray> repeated;
        std::vector<gpu::Hit> repeatedHits;
        for (size_t i = 0; i < primary.size(); ++i) {
            if (hits[i].triangle == gpu::kHitMiss) continue;
            for (uint32_t s = 0; s < kShadowSamples; ++s) repeated.push_back(primary[i]), repeatedHits.push_back(hits[i]);
        }
        const trace::TriangleMesh mesh{scene.positions, scene.triangles};
        const std::vector<glm::vec3> lights = trace::sampleLightPoints(scene, kLightPoints, kSeed);
        const std::vector<gpu::Ray> shadow = trace::makeShadowRays(mesh, repeated, repeatedHits, lights, kSeed);
        const RaySortSettings gl = statisticsSettings();
        benchRaySet(name + "/primary", primary, false, geometry, scene, gl);
        benchRaySet(name + "/soft-shadow x16", shadow, true, geometry, scene, gl);
    }

    std::vector<gpu::Hit> traceClosest(const std::vector<gpu::Ray>& rays, const TraceGeometry& geometry) {
        RayBuffer buffer(ctx_, static_cast<uint32_t>(rays.size()), "bench/rays");
        buffer.upload(rays);
        Buffer results(ctx_, rays.size() * sizeof(gpu::Hit), MemoryUsage::DeviceLocal, "bench/hits");
        TraceClosestPass pass(ctx_, passOptions(geometry, false));
        pass.record(rec_, geometry.view(), TraceLaunch{&buffer, &results, static_cast<uint32_t>(rays.size())});
        rec_.submitAndWait();
        return results.download<gpu::Hit>(rays.size());
    }

    static TracePassOptions passOptions(const TraceGeometry& g, bool statistics) {
        TracePassOptions o;
        o.stackEntries = std::max(kDefaultTraceStackEntries, (g.stackEntries() + 15) / 16 * 16);
        o.statistics = statistics;
        return o;
    }

    // Traces `rays` once with the plain kernel of the set's kind; returns the dispatch's GPU ms.
    double traceMs(const RayBuffer& rays, uint32_t n, bool shadow, const TraceGeometry& geometry, Buffer& results) {
        TraceLaunch launch{&rays, &results, n};
        if (shadow) {
            anyPass(geometry).record(rec_, geometry.view(), launch);
            return submitAndTime(rec_, "trace/any");
        }
        closestPass(geometry).record(rec_, geometry.view(), launch);
        return submitAndTime(rec_, "trace/closest");
    }

    const TraceAnyPass& anyPass(const TraceGeometry& g) {
        if (!any_ || any_->options().stackEntries != passOptions(g, false).stackEntries)
            any_ = std::make_unique<TraceAnyPass>(ctx_, passOptions(g, false));
        return *any_;
    }
    const TraceClosestPass& closestPass(const TraceGeometry& g) {
        if (!closest_ || closest_->options().stackEntries != passOptions(g, false).stackEntries)
            closest_ = std::make_unique<TraceClosestPass>(ctx_, passOptions(g, false));
        return *closest_;
    }

    trace::TraceStatsSummary statistics(const RayBuffer& rays, uint32_t n, bool shadow, const TraceGeometry& geometry,
                                        Buffer& results) {
        Buffer rayStats(ctx_, uint64_t{n} * sizeof(gpu::TraceRayStats), MemoryUsage::DeviceLocal, "bench/ray-stats");
        const uint32_t groups = traceGroupStatsCount(ctx_, n);
        Buffer groupStats(ctx_, uint64_t{groups} * sizeof(gpu::TraceGroupStats), MemoryUsage::DeviceLocal,
                          "bench/group-stats");
        TraceLaunch launch{&rays, &results, n};
        launch.rayStats = &rayStats;
        launch.groupStats = &groupStats;
        rec_.fill(groupStats, 0);
        rec_.barrier();
        if (shadow) {
            TraceAnyPass pass(ctx_, passOptions(geometry, true));
            pass.record(rec_, geometry.view(), launch);
            rec_.submitAndWait();
        } else {
            TraceClosestPass pass(ctx_, passOptions(geometry, true));
            pass.record(rec_, geometry.view(), launch);
            rec_.submitAndWait();
        }
        return trace::summarizeTraceStats(rayStats.download<gpu::TraceRayStats>(n),
                                          groupStats.download<gpu::TraceGroupStats>(groups), ctx_.subgroupSize());
    }

    // A host ray set as a queue for the sorter: its rays, slots, contributions and length on the GPU.
    struct HostQueue {
        RayBuffer rays;
        Buffer slots, payload, counters;
        uint32_t n = 0;
        HostQueue(const Context& ctx, const std::vector<gpu::Ray>& set)
            : rays(ctx, std::max<uint32_t>(static_cast<uint32_t>(set.size()), 1), "bench/queue-rays"),
              slots(ctx, std::max<uint64_t>(set.size(), 1) * 4, MemoryUsage::DeviceLocal, "bench/queue-slots"),
              payload(ctx, std::max<uint64_t>(set.size(), 1) * 16, MemoryUsage::DeviceLocal, "bench/queue-payload"),
              counters(ctx, 16, MemoryUsage::DeviceLocal, "bench/queue-count"),
              n(static_cast<uint32_t>(set.size())) {
            if (n > 0) rays.upload(set);
            const uint32_t words[4] = {n, 0, 0, 0};
            counters.upload(words, sizeof words);
        }
        RayQueueView view(const scene::Scene& scene, bool shadow) {
            RayQueueView v{&rays, &slots, shadow ? &payload : nullptr, &counters, 0, std::max(n, 1u), 1, shadow,
                           scene.boundsMin, scene.boundsMax};
            v.traceWorkgroupSize = gpu::kTraceWorkgroupSize;
            v.stagePrefix = "bench";
            v.traceStage = "bench/trace";
            return v;
        }
    };

    // Sorts the queue once; returns the sort's GPU times (scope "sort" or "shadow_sort" and its steps).
    StageTimes sortOnce(RaySorter& sorter, HostQueue& queue, const scene::Scene& scene, bool shadow) {
        sorter.beginRender(kLastBounce, 1);
        sorter.record(rec_, queue.view(scene, shadow));
        StageTimes times;
        rec_.submitAndWait(&times);
        sorter.batchFinished(&times);
        return times;
    }

    void benchRaySet(const std::string& caseName, const std::vector<gpu::Ray>& set, bool shadow,
                     const TraceGeometry& geometry, const scene::Scene& scene, const RaySortSettings& settings) {
        const auto n = static_cast<uint32_t>(set.size());
        if (n == 0) return;
        RaySorter sorter(ctx_, settings);
        HostQueue queue(ctx_, set);
        const std::string scope = shadow ? "shadow_sort" : "sort";
        sortOnce(sorter, queue, scene, shadow);  // warm-up: first-use compilation
        const std::vector<uint32_t> permutation = sorter.lastPermutation()->download<uint32_t>(n);
        const std::vector<uint32_t> counts = sorter.state().download<uint32_t>(gpu::kRaySortCountWords);
        std::vector<gpu::Ray> sortedSet(n);
        for (uint32_t i = 0; i < n; ++i) sortedSet[i] = set[permutation[i]];
        RayBuffer unsorted(ctx_, n, "bench/unsorted"), sorted(ctx_, n, "bench/sorted");
        unsorted.upload(set);
        sorted.upload(sortedSet);
        Buffer results(ctx_, uint64_t{n} * sizeof(gpu::Hit), MemoryUsage::DeviceLocal, "bench/results");

        traceMs(unsorted, n, shadow, geometry, results);  // warm-up
        traceMs(sorted, n, shadow, geometry, results);
        std::vector<double> ratios, traceRatios, sortMs, unsortedMs, sortedMs;
        std::vector<std::vector<double>> stepMs(std::size(kSteps));
        for (uint32_t r = 0; r < options_.timedRuns(); ++r) {
            const double u = traceMs(unsorted, n, shadow, geometry, results);
            const StageTimes times = sortOnce(sorter, queue, scene, shadow);
            const double s = traceMs(sorted, n, shadow, geometry, results);
            const double sortTotal = times.find(scope)->totalMs;
            for (size_t k = 0; k < std::size(kSteps); ++k) {
                const StageStat* step = times.find(scope + "/" + kSteps[k]);
                stepMs[k].push_back(step ? step->totalMs : 0.0);
            }
            unsortedMs.push_back(u);
            sortedMs.push_back(s);
            sortMs.push_back(sortTotal);
            ratios.push_back((sortTotal + s) / u);
            traceRatios.push_back(s / u);
        }
        reporter_.report({caseName + " rays", n, "rays", double(n)});
        const uint32_t chunks = counts[gpu::kRaySortWordChunks];
        reporter_.report({caseName + " chunks", n, "chunks", double(chunks)});
        reporter_.report({caseName + " compression", n, "rays/chunk", chunks ? double(n) / chunks : 0.0});
        for (size_t k = 0; k < std::size(kSteps); ++k)
            if (median(stepMs[k]) > 0) reporter_.report({caseName + " sort/" + kSteps[k], n, "ms", median(stepMs[k])});
        reporter_.report({caseName + " sort", n, "ms", median(sortMs)});
        reporter_.report({caseName + " trace sorted", n, "ms", median(sortedMs), "unsorted", median(unsortedMs)});
        reporter_.report({caseName + " trace sorted/unsorted paired", n, "x", median(traceRatios), "", 0,
                          "median of per-run ratios"});
        reporter_.report({caseName + " sort+sorted/unsorted paired", n, "x", median(ratios), "", 0,
                          median(ratios) <= 0.8 ? "goal <= 0.8 met" : "goal <= 0.8 missed"});
        reportStatistics(caseName, set, sortedSet, shadow, geometry, scene, settings, results);
    }

    // Nodes per ray, SIMD utilization and the keys' scramble, unsorted and sorted.
    void reportStatistics(const std::string& caseName, const std::vector<gpu::Ray>& set,
                          const std::vector<gpu::Ray>& sortedSet, bool shadow, const TraceGeometry& geometry,
                          const scene::Scene& scene, const RaySortSettings& settings, Buffer& results) {
        const auto n = static_cast<uint32_t>(set.size());
        RayBuffer unsorted(ctx_, n, "bench/unsorted"), sorted(ctx_, n, "bench/sorted");
        unsorted.upload(set);
        sorted.upload(sortedSet);
        const trace::TraceStatsSummary a = statistics(unsorted, n, shadow, geometry, results);
        const trace::TraceStatsSummary b = statistics(sorted, n, shadow, geometry, results);
        reporter_.report({caseName + " nodes/ray sorted", n, "nodes", b.nodesPerRay, "unsorted", a.nodesPerRay});
        reporter_.report(
            {caseName + " simd node loop sorted", n, "%active", 100 * b.nodeLoopUtilization, "unsorted",
             100 * a.nodeLoopUtilization});
        reporter_.report(
            {caseName + " simd leaf loop sorted", n, "%active", 100 * b.leafLoopUtilization, "unsorted",
             100 * a.leafLoopUtilization});
        reporter_.report({caseName + " simd both loops sorted", n, "%active", 100 * b.utilization, "unsorted",
                          100 * a.utilization});
        RaySortKeyParams p;
        p.sceneMin = scene.boundsMin;
        p.sceneExtent = glm::max(scene.boundsMax - scene.boundsMin, glm::vec3(0.0f));
        p.originBits = settings.originBits;
        p.dirBits = settings.dirBits;
        p.keyKind = settings.mode == RaySortMode::Morton ? gpu::kRaySortKeyMorton : gpu::kRaySortKeyGl;
        std::vector<uint64_t> keys(n), sortedKeys(n);
        for (uint32_t i = 0; i < n; ++i) keys[i] = raySortKey(set[i], p), sortedKeys[i] = raySortKey(sortedSet[i], p);
        const uint32_t bits = raySortKeyBits(settings.originBits, settings.dirBits);
        const Scramble before = scrambleOf(keys, bits), after = scrambleOf(sortedKeys, bits);
        reporter_.report({caseName + " equal-key neighbours", n, "%", 100 * before.equalNeighbours, "", 0,
                          "queue order; sorted: " + std::to_string(100 * after.equalNeighbours)});
        reporter_.report({caseName + " mean key distance", n, "of range", before.keyDistance, "", 0,
                          "queue order; sorted: " + std::to_string(after.keyDistance)});
    }

    // ---- 2. and 3. the path tracer's queues ---------------------------------------------------------------

    RenderRun renderOnce(WavefrontRenderer& renderer, const scene::Scene& scene, const PathTracerSettings& settings,
                         RaySorter* sorter) {
        renderer.setRayReorder(sorter);
        GpuProfiler profiler(ctx_);
        StageTimes times;
        PathTracerStats stats;
        renderer.render(scene, {}, settings, &profiler, &times, &stats);
        renderer.setRayReorder(nullptr);
        RenderRun run;
        run.bounces.resize(settings.maxDepth + 1);
        run.rays[0] = stats.extensionRays;
        run.rays[1] = stats.shadowRays;
        for (uint32_t b = 0; b <= settings.maxDepth; ++b) {
            const std::string prefix = "pt/bounce" + std::to_string(b) + "/";
            for (int q = 0; q < 2; ++q) {
                const StageStat* trace = times.find(prefix + (q ? "shadow" : "extend"));
                run.bounces[b].traceMs[q] = trace ? trace->totalMs : 0;
                const std::string sortScope = prefix + (q ? "shadow_sort" : "sort");
                const StageStat* sort = times.find(sortScope);
                run.bounces[b].sortMs[q] = sort ? sort->totalMs : 0;
                for (size_t k = 0; k < std::size(kSteps); ++k) {
                    const StageStat* step = times.find(sortScope + "/" + kSteps[k]);
                    run.bounces[b].stepMs[q][k] = step ? step->totalMs : 0;
                }
            }
        }
        for (const StageStat& s : times.stages())
            if (s.depth == 0 && s.name == "pt") run.frameMs = s.totalMs;
        if (sorter) run.reports = sorter->reports();
        return run;
    }

    void pathTracerCases(const std::filesystem::path& file) {
        PathTracerSettings settings;
        settings.width = options_.quick ? 256 : 512;
        settings.height = options_.quick ? 192 : 384;
        settings.maxDepth = kLastBounce;
        // The renderer's own batch size, and samples enough for three batches; auto's pairs render
        // kAutoSortMinBatches, the shortest render in which it makes sorted trials (auto_sort_policy.h).
        settings.samplesPerPixel = 1024;  // any frame larger than one batch
        const uint64_t batch = WavefrontRenderer::batchPathsFor(ctx_, settings);
        const uint64_t pixels = uint64_t{settings.width} * settings.height;
        auto samplesFor = [&](uint64_t batches) {
            return static_cast<uint32_t>(std::max<uint64_t>(1, (batches * batch + pixels - 1) / pixels));
        };
        settings.samplesPerPixel = samplesFor(3);
        PathTracerSettings autoSettings = settings;
        autoSettings.samplesPerPixel = samplesFor(kAutoSortMinBatches);
        scene::LoadOptions load;
        load.aspect = float(settings.width) / float(settings.height);
        const scene::Scene scene = scene::loadScene(file, load);
        const std::string name = sceneName(file);
        WavefrontRenderer renderer(ctx_, BuildOptions{});
        const std::vector<SortConfig> configs = sortBenchConfigs(options_.quick);
        std::vector<std::unique_ptr<RaySorter>> sorters;
        for (const SortConfig& c : configs)
            sorters.push_back(c.settings ? std::make_unique<RaySorter>(ctx_, *c.settings) : nullptr);
        // Warm-up: every pipeline compiled before the timed rounds.
        PathTracerSettings small = settings;
        small.width = small.height = 32;
        small.batchPaths = 0;
        for (size_t c = 0; c < configs.size(); ++c) renderOnce(renderer, scene, small, sorters[c].get());
        // Each configuration's render right after one without sorting: the pair sees the same machine (this
        // VM's speed drifts by tens of percent within minutes), and the ratio of the pair is the figure.
        std::vector<std::vector<RenderRun>> runs(configs.size()), offRuns(configs.size());
        for (uint32_t round = 0; round < options_.timedRuns(); ++round)
            for (size_t c = 1; c < configs.size(); ++c) {
                const PathTracerSettings& s = configs[c].settings->mode == RaySortMode::Auto ? autoSettings : settings;
                offRuns[c].push_back(renderOnce(renderer, scene, s, nullptr));
                runs[c].push_back(renderOnce(renderer, scene, s, sorters[c].get()));
            }

        const uint32_t rounds = options_.timedRuns();
        for (size_t c = 1; c < configs.size(); ++c) {
            const std::vector<RenderRun>& off = offRuns[c];
            const std::string config = configs[c].name;
            double diffuseSorted[32] = {}, diffuseUnsorted[32] = {};
            for (uint32_t b = kFirstBounce; b <= kLastBounce; ++b) {
                for (int q = 0; q < 2; ++q) {
                    const uint64_t rays = off[0].rays[q][b];
                    if (rays == 0) continue;
                    const std::string caseName =
                        name + "/bounce" + std::to_string(b) + (q ? "/shadow " : "/extension ") + config;
                    std::vector<double> ratio, traceRatio, sortMs, traceMs, offMs;
                    std::vector<std::vector<double>> steps(std::size(kSteps));
                    for (uint32_t r = 0; r < rounds; ++r) {
                        const BounceTimes& t = runs[c][r].bounces[b];
                        const double unsorted = off[r].bounces[b].traceMs[q];
                        ratio.push_back((t.sortMs[q] + t.traceMs[q]) / unsorted);
                        traceRatio.push_back(t.traceMs[q] / unsorted);
                        sortMs.push_back(t.sortMs[q]);
                        traceMs.push_back(t.traceMs[q]);
                        offMs.push_back(unsorted);
                        for (size_t k = 0; k < std::size(kSteps); ++k) steps[k].push_back(t.stepMs[q][k]);
                        if (q == 0 && r < 32) {
                            diffuseSorted[r] += t.sortMs[q] + t.traceMs[q];
                            diffuseUnsorted[r] += unsorted;
                        }
                    }
                    reporter_.report({caseName + " rays", rays, "rays", double(rays)});
                    for (const RaySortQueueReport& rep : runs[c].back().reports) {
                        if (rep.bounce != b || rep.shadow != (q == 1)) continue;
                        if (rep.sortedBatches > 0)
                            reporter_.report({caseName + " compression", rays, "rays/chunk", rep.compressionRatio()});
                        if (configs[c].settings->mode == RaySortMode::Auto)
                            reporter_.report({caseName + " decision", rays, "sort=1", rep.decision ? 1.0 : 0.0, "", 0,
                                              rep.decided ? "decided" : "undecided"});
                    }
                    for (size_t k = 0; k < std::size(kSteps); ++k)
                        if (median(steps[k]) > 0)
                            reporter_.report({caseName + " sort/" + kSteps[k], rays, "ms", median(steps[k])});
                    reporter_.report({caseName + " sort", rays, "ms", median(sortMs)});
                    reporter_.report({caseName + " trace", rays, "ms", median(traceMs), "off", median(offMs)});
                    reporter_.report({caseName + " trace/unsorted paired", rays, "x", median(traceRatio), "", 0,
                                      "median of per-round ratios"});
                    reporter_.report({caseName + " sort+trace/unsorted paired", rays, "x", median(ratio), "", 0,
                                      median(ratio) <= 0.8 ? "goal <= 0.8 met" : "goal <= 0.8 missed"});
                }
            }
            std::vector<double> diffuse, frame;
            for (uint32_t r = 0; r < rounds && r < 32; ++r) {
                if (diffuseUnsorted[r] > 0) diffuse.push_back(diffuseSorted[r] / diffuseUnsorted[r]);
                frame.push_back(runs[c][r].frameMs / off[r].frameMs);
            }
            uint64_t diffuseRays = 0;
            for (uint32_t b = kFirstBounce; b <= kLastBounce; ++b) diffuseRays += off[0].rays[0][b];
            if (!diffuse.empty())
                reporter_.report({name + "/bounces1-4/extension " + config + " sort+trace/unsorted paired", diffuseRays,
                                  "x", median(diffuse), "", 0,
                                  median(diffuse) <= 0.8 ? "goal <= 0.8 met" : "goal <= 0.8 missed"});
            reporter_.report({name + "/frame " + config + " pt/unsorted paired", off[0].rays[0][0], "x", median(frame),
                              "", 0, "whole frame's GPU time against --sort off"});
        }
        captureStatistics(renderer, scene, settings, name);
    }

    void captureStatistics(WavefrontRenderer& renderer, const scene::Scene& scene, PathTracerSettings settings,
                           const std::string& name) {
        QueueCapture capture(ctx_, kFirstBounce, kLastBounce);  // the first batch's queues, as large as the timed renders'
        renderer.setRayReorder(&capture);
        renderer.render(scene, {}, settings, nullptr, nullptr);
        renderer.setRayReorder(nullptr);
        const auto built = buildGeometry(scene);
        const TraceGeometry& geometry = *built->trace;
        const RaySortSettings gl = statisticsSettings();
        RaySorter sorter(ctx_, gl);
        for (const QueueCapture::Queue& q : capture.queues()) {
            const std::vector<gpu::Ray> set = capture.rays(q);
            const auto n = static_cast<uint32_t>(set.size());
            if (n == 0) continue;
            HostQueue queue(ctx_, set);
            sortOnce(sorter, queue, scene, q.shadow);
            const std::vector<uint32_t> permutation = sorter.lastPermutation()->download<uint32_t>(n);
            std::vector<gpu::Ray> sortedSet(n);
            for (uint32_t i = 0; i < n; ++i) sortedSet[i] = set[permutation[i]];
            Buffer results(ctx_, uint64_t{n} * sizeof(gpu::Hit), MemoryUsage::DeviceLocal, "bench/results");
            const std::string caseName =
                name + "/bounce" + std::to_string(q.bounce) + (q.shadow ? "/shadow" : "/extension") + " queue";
            const uint32_t chunks = sorter.state().download<uint32_t>(1)[0];
            reporter_.report({caseName + " compression", n, "rays/chunk", chunks ? double(n) / chunks : 0.0});
            reportStatistics(caseName, set, sortedSet, q.shadow, geometry, scene, gl, results);
        }
    }

    const BenchOptions& options_;
    Context& ctx_;
    GpuProfiler profiler_;
    CommandRecorder rec_;
    Reporter reporter_;
    TraceGatherPass gather_;
    std::unique_ptr<TraceAnyPass> any_;
    std::unique_ptr<TraceClosestPass> closest_;
};

}  // namespace

int runSortBench(const BenchOptions& options) {
    ContextOptions contextOptions;
    contextOptions.deviceSelector = options.device;
    contextOptions.validation = options.validation;
    Context ctx(contextOptions);
    SortBench bench(options, ctx);
    return bench.run();
}

}  // namespace rt::bench
