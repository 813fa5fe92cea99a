// rendertool-bench bvh (issue 5): for each scene and builder configuration, the GPU build's per-stage
// GPU times (timestamp scopes bvh/bounds ... bvh/layout, median of the timed runs) and total, Mtris/s,
// BVH bytes per triangle and the builder's device memory (its peak: every buffer is allocated up front),
// and the SAH cost (C_t = C_i = 1, normalised by the root's area, one triangle per leaf everywhere)
// against our CPU binned-SAH builder and Embree 3's rtcBuildBVH at quality LOW (its Morton builder) and
// MEDIUM (binned SAH), built in the same run from the same triangle boxes with 2 threads. Ratios follow
// bench_common: ours / baseline, so above 1 is faster for Mtris/s and worse for SAH cost.
// Every GPU tree is validated (engine/bvh/bvh_host.h) before it is measured.
#include "app/bench/bench_bvh.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/bvh/cpu_lbvh.h"
#include "engine/bvh/cpu_sah_builder.h"
#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/scene/gltf_loader.h"
#include "engine/stats/stage_times.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "engine/vk/gpu_profiler.h"

namespace rt::bench {
namespace {

constexpr uint32_t kEmbreeThreads = 2;
const char* const kStages[] = {"bvh/bounds",    "bvh/morton", "bvh/sort",
                               "bvh/hierarchy", "bvh/layout", "bvh/boxes"};

struct BenchScene {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;
};

// A grid of UV spheres with random radii and offsets: rings * segments * 2 triangles each, so the
// triangle sizes vary with latitude and between spheres, unlike a uniform random soup.
BenchScene sphereGrid(const std::string& name, glm::uvec3 grid, uint32_t rings, uint32_t segments,
                      uint32_t seed) {
    BenchScene s;
    s.name = name;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> radius(0.25f, 0.6f), jitter(-0.2f, 0.2f);
    const float pi = 3.14159265f;
    for (uint32_t gz = 0; gz < grid.z; ++gz)
        for (uint32_t gy = 0; gy < grid.y; ++gy)
            for (uint32_t gx = 0; gx < grid.x; ++gx) {
                glm::vec3 centre(gx + jitter(rng), gy + jitter(rng), gz + jitter(rng));
                float r = radius(rng);
                uint32_t base = static_cast<uint32_t>(s.positions.size());
                for (uint32_t i = 0; i <= rings; ++i) {
                    float theta = pi * i / rings;
                    for (uint32_t j = 0; j <= segments; ++j) {
                        float phi = 2.0f * pi * j / segments;
                        s.positions.push_back(centre + r * glm::vec3(std::sin(theta) * std::cos(phi),
                                                                     std::cos(theta),
                                                                     std::sin(theta) * std::sin(phi)));
                    }
                }
                for (uint32_t i = 0; i < rings; ++i)
                    for (uint32_t j = 0; j < segments; ++j) {
                        uint32_t a = base + i * (segments + 1) + j, b = a + segments + 1;
                        s.triangles.push_back({a, b, a + 1});
                        s.triangles.push_back({a + 1, b, b + 1});
                    }
            }
    return s;
}


// ---- Embree 3 through rtcBuildBVH, with node callbacks that keep the tree for its SAH cost ----

struct EmbreeNode {
    bool leaf;
};
struct EmbreeInner : EmbreeNode {
    EmbreeNode* children[2];
    RTCBounds bounds[2];
};
struct EmbreeLeaf : EmbreeNode {
    uint32_t count;
    uint32_t prims[1];  // count entries (allocated with room for all)
};

void* embreeCreateNode(RTCThreadLocalAllocator alloc, unsigned int childCount, void*) {
    if (childCount != 2)
        throw std::logic_error("Embree made a node with " + std::to_string(childCount) + " children");
    auto* node = static_cast<EmbreeInner*>(rtcThreadLocalAlloc(alloc, sizeof(EmbreeInner), 16));
    node->leaf = false;
    return node;
}
void embreeSetChildren(void* node, void** children, unsigned int count, void*) {
    for (unsigned int i = 0; i < count; ++i)
        static_cast<EmbreeInner*>(node)->children[i] = static_cast<EmbreeNode*>(children[i]);
}
void embreeSetBounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
    for (unsigned int i = 0; i < count; ++i) static_cast<EmbreeInner*>(node)->bounds[i] = *bounds[i];
}
void* embreeCreateLeaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
    auto* leaf = static_cast<EmbreeLeaf*>(
        rtcThreadLocalAlloc(alloc, sizeof(EmbreeLeaf) + sizeof(uint32_t) * (count > 0 ? count - 1 : 0), 16));
    leaf->leaf = true;
    leaf->count = static_cast<uint32_t>(count);
    for (size_t i = 0; i < count; ++i) leaf->prims[i] = prims[i].primID;
    return leaf;
}

// Embree's tree in our layout: nodes numbered in depth-first order, root 0, leaves as primIndices ranges.
BvhHost convertEmbree(const EmbreeNode* root, size_t primCount) {
    BvhHost out;
    if (root->leaf) throw std::logic_error("Embree's root is a leaf");
    out.primIndices.reserve(primCount);
    struct Item {
        const EmbreeInner* node;
        uint32_t id;
    };
    out.nodes.emplace_back();
    std::vector<Item> stack = {{static_cast<const EmbreeInner*>(root), 0}};
    while (!stack.empty()) {
        Item item = stack.back();
        stack.pop_back();
        for (int side = 0; side < 2; ++side) {
            const RTCBounds& b = item.node->bounds[side];
            BvhChild child;
            child.box = Aabb{{b.lower_x, b.lower_y, b.lower_z}, {b.upper_x, b.upper_y, b.upper_z}};
            const EmbreeNode* c = item.node->children[side];
            if (c->leaf) {
                const auto* leaf = static_cast<const EmbreeLeaf*>(c);
                child.index = static_cast<uint32_t>(out.primIndices.size());
                child.count = leaf->count;
                out.primIndices.insert(out.primIndices.end(), leaf->prims, leaf->prims + leaf->count);
            } else {
                child.index = static_cast<uint32_t>(out.nodes.size());
                out.nodes.emplace_back();
                stack.push_back({static_cast<const EmbreeInner*>(c), child.index});
            }
            setBvhChild(out.nodes[item.id], side, child);
        }
    }
    return out;
}

struct EmbreeResult {
    double buildMs = 0;
    BvhHost bvh;
};

// rtcBuildBVH builds of one primitive array, one at a time: the same arguments, array and RTCBVH (whose
// memory later builds reuse) every time, for buildEmbree's runs and for the runs interleaved with GPU
// builds.
class EmbreeBuilds {
public:
    EmbreeBuilds(RTCDevice device, const std::vector<Aabb>& boxes, RTCBuildQuality quality)
        : device_(device), boxes_(boxes), prims_(boxes.size()), bvh_(rtcNewBVH(device)) {
        args_ = rtcDefaultBuildArguments();
        args_.buildQuality = quality;
        args_.maxBranchingFactor = 2;
        args_.maxDepth = 1024;
        args_.minLeafSize = 1;
        args_.maxLeafSize = 1;  // one triangle per leaf, as the LBVH builders
        args_.bvh = bvh_;
        args_.primitives = prims_.data();
        args_.primitiveArrayCapacity = prims_.size();
        args_.createNode = embreeCreateNode;
        args_.setNodeChildren = embreeSetChildren;
        args_.setNodeBounds = embreeSetBounds;
        args_.createLeaf = embreeCreateLeaf;
    }
    ~EmbreeBuilds() { rtcReleaseBVH(bvh_); }
    EmbreeBuilds(const EmbreeBuilds&) = delete;
    EmbreeBuilds& operator=(const EmbreeBuilds&) = delete;

    // One build's wall-clock ms. rtcBuildBVH reorders the primitive array, so it is refilled (untimed)
    // first. The tree stays valid until the next build.
    double once() {
        for (size_t i = 0; i < boxes_.size(); ++i)
            prims_[i] =
                RTCBuildPrimitive{boxes_[i].lo.x, boxes_[i].lo.y, boxes_[i].lo.z, 0u,
                                  boxes_[i].hi.x, boxes_[i].hi.y, boxes_[i].hi.z, static_cast<unsigned>(i)};
        args_.primitiveCount = prims_.size();
        double ms = wallMs([&] { root_ = rtcBuildBVH(&args_); });
        if (!root_)
            throw std::runtime_error("rtcBuildBVH failed: Embree error " +
                                     std::to_string(rtcGetDeviceError(device_)));
        return ms;
    }
    const EmbreeNode* root() const { return static_cast<const EmbreeNode*>(root_); }

private:
    RTCDevice device_;
    const std::vector<Aabb>& boxes_;
    std::vector<RTCBuildPrimitive> prims_;
    RTCBVH bvh_;
    RTCBuildArguments args_;
    void* root_ = nullptr;
};

EmbreeResult buildEmbree(RTCDevice device, const std::vector<Aabb>& boxes, RTCBuildQuality quality,
                         const BenchOptions& options) {
    EmbreeBuilds builds(device, boxes, quality);
    EmbreeResult result;
    result.buildMs = medianMs(options.warmup, options.timedRuns(), [&] { return builds.once(); });
    result.bvh = convertEmbree(builds.root(), boxes.size());
    return result;
}

// Embree building its own BVH from the triangles: rtcCommitScene of one triangle mesh at `quality`, a fresh
// scene per run (made untimed). LOW is its Morton builder, MEDIUM (the scenes' default) binned SAH; either
// makes Embree's native wide BVH with multi-triangle leaves, so it is a reference for the renderer's path
// (triangles in, a traversable tree out) rather than the same tree.
double embreeSceneBuildMs(RTCDevice device, const BenchScene& s, RTCBuildQuality quality,
                          const BenchOptions& options) {
    // Embree reads float3 vertices with 16-byte loads: one float of padding past the last.
    std::vector<float> vertices(3 * s.positions.size() + 1, 0.0f);
    std::memcpy(vertices.data(), s.positions.data(), s.positions.size() * sizeof(glm::vec3));
    return medianMs(options.warmup, options.timedRuns(), [&] {
        RTCScene scene = rtcNewScene(device);
        rtcSetSceneBuildQuality(scene, quality);
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryBuildQuality(geom, quality);
        rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices.data(), 0,
                                   sizeof(glm::vec3), s.positions.size());
        rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, s.triangles.data(), 0,
                                   sizeof(glm::uvec3), s.triangles.size());
        rtcCommitGeometry(geom);
        rtcAttachGeometry(scene, geom);
        rtcReleaseGeometry(geom);
        double ms = wallMs([&] { rtcCommitScene(scene); });
        RTCError error = rtcGetDeviceError(device);
        rtcReleaseScene(scene);
        if (error != RTC_ERROR_NONE)
            throw std::runtime_error("rtcCommitScene failed: Embree error " + std::to_string(error));
        return ms;
    });
}

// ---- the GPU builds ----

struct GpuResult {
    std::map<std::string, double> stageMs;  // medians; "bvh" is the total
    // With an interleaved baseline: its median time in those runs, and the median over runs of
    // baseline ms / GPU ms (above 1: the GPU build is faster).
    double interleavedBaselineMs = 0;
    double pairedSpeedRatio = 0;
    uint64_t deviceBytes = 0;
    uint64_t bvhBytes = 0;
    BvhHost bvh;
};

// interleavedBaseline (optional): one baseline build, run after every GPU build so that both see the same
// moments of a machine whose speed drifts (this VM's by 20-40 % over minutes).
GpuResult buildGpu(const Context& ctx, const GpuSceneGeometry& geometry, const BuildOptions& buildOptions,
                   const BenchOptions& options, const std::function<double()>& interleavedBaseline = {}) {
    LbvhBuilder builder(ctx, buildOptions);
    GpuProfiler profiler(ctx);
    CommandRecorder rec(ctx, &profiler);
    std::map<std::string, std::vector<double>> samples;
    std::vector<double> baselineMs, speedRatios;
    for (uint32_t run = 0; run < options.warmup + options.timedRuns(); ++run) {
        builder.record(rec, geometry);
        StageTimes times;
        rec.submitAndWait(&times);
        double baseline = interleavedBaseline ? interleavedBaseline() : 0;
        if (run < options.warmup) continue;
        for (const StageStat& s : times.stages()) samples[s.name].push_back(s.totalMs);
        if (interleavedBaseline) {
            baselineMs.push_back(baseline);
            speedRatios.push_back(baseline / samples["bvh"].back());
        }
    }
    GpuResult r;
    for (auto& [name, values] : samples) r.stageMs[name] = median(values);
    if (interleavedBaseline) {
        r.interleavedBaselineMs = median(baselineMs);
        r.pairedSpeedRatio = median(speedRatios);
    }
    r.deviceBytes = builder.deviceBytes() + geometry.positions.sizeBytes() + geometry.triangles.sizeBytes();
    r.bvhBytes = builder.bvhBytes();
    r.bvh = builder.download();
    return r;
}

std::string configName(const BuildOptions& o) {
    const char* builder = o.builder == BuilderKind::Karras          ? "karras"
                          : o.builder == BuilderKind::KarrasTopDown ? "karras-td"
                          : o.builder == BuilderKind::Ploc          ? "ploc"
                                                                    : "split";
    return builder + std::to_string(o.mortonBits) +
           (o.centroid == CentroidKind::Barycenter ? "-barycenter" : "") +
           (o.lattice == MortonLattice::Box ? "-box" : "");
}

class BvhBench {
public:
    BvhBench(const BenchOptions& options, Context& ctx)
        : options_(options), ctx_(ctx), reporter_("bvh", options, ctx), device_(rtcNewDevice("threads=2")) {
        if (!device_) throw std::runtime_error("rtcNewDevice failed: is Embree 3 installed?");
    }
    ~BvhBench() { rtcReleaseDevice(device_); }

    int run() {
        reporter_.header("GPU: timestamp scopes, median of " + std::to_string(options_.timedRuns()) +
                         " runs after " + std::to_string(options_.warmup) +
                         " warm-up; Embree 3 rtcBuildBVH (" + std::to_string(kEmbreeThreads) +
                         " threads, wall clock) and CPU binned SAH (1 thread) from the same triangle boxes; "
                         "SAH cost C_t = C_i = 1 over the root's area, 1 triangle per leaf");
        std::vector<std::filesystem::path> files = benchSceneFiles();
        for (const auto& file : files) {
            std::string stem = file.stem().string();
            if (options_.quick && !benchScenesChosen() && stem != "teapot" && stem != "chinesedragon") continue;
            scene::Scene loaded = scene::loadScene(file);
            runScene(BenchScene{stem, std::move(loaded.positions), std::move(loaded.triangles)});
        }
        runScene(sphereGrid("spheres-1M", {4, 4, 4}, 64, 128, 1));
        if (!options_.quick) runScene(sphereGrid("spheres-4M", {8, 8, 4}, 64, 128, 2));
        return failed_ ? 1 : 0;
    }

private:
    void runScene(const BenchScene& s) {
        const uint64_t n = s.triangles.size();
        if (n < 2) return;
        std::vector<Aabb> boxes = triangleBoxes(s.positions, s.triangles);
        EmbreeResult low = buildEmbree(device_, boxes, RTC_BUILD_QUALITY_LOW, options_);
        EmbreeResult medium = buildEmbree(device_, boxes, RTC_BUILD_QUALITY_MEDIUM, options_);
        BvhHost cpuSah;
        double cpuSahMs = wallMs([&] { cpuSah = buildBinnedSahCpu(boxes); });
        double lowSah = checkedSah(low.bvh, boxes, "embree-low/" + s.name);
        double mediumSah = checkedSah(medium.bvh, boxes, "embree-medium/" + s.name);
        double cpuSahCost = checkedSah(cpuSah, boxes, "cpu-sah/" + s.name);
        const double lowMtris = n / (low.buildMs * 1e3);
        reporter_.report({"embree-low/" + s.name, n, "Mtris/s", lowMtris, "", 0, "Morton builder"});
        reporter_.report(
            {"embree-medium/" + s.name, n, "Mtris/s", n / (medium.buildMs * 1e3), "", 0, "binned SAH"});
        reporter_.report({"cpu-sah/" + s.name, n, "Mtris/s", n / (cpuSahMs * 1e3), "", 0, "1 thread"});
        const double sceneLowMs = embreeSceneBuildMs(device_, s, RTC_BUILD_QUALITY_LOW, options_);
        const double sceneMediumMs = embreeSceneBuildMs(device_, s, RTC_BUILD_QUALITY_MEDIUM, options_);
        reporter_.report({"embree-scene-low/" + s.name, n, "Mtris/s", n / (sceneLowMs * 1e3), "", 0,
                          "rtcCommitScene from the triangles: its own wide BVH, multi-triangle leaves"});
        reporter_.report({"embree-scene-medium/" + s.name, n, "Mtris/s", n / (sceneMediumMs * 1e3), "", 0,
                          "rtcCommitScene from the triangles, the default quality"});
        reporter_.report({"embree-low/" + s.name + "/sah", n, "SAH", lowSah, "embree-medium", mediumSah, ""});
        reporter_.report(
            {"cpu-sah/" + s.name + "/sah", n, "SAH", cpuSahCost, "embree-medium", mediumSah, ""});

        GpuSceneGeometry geometry = GpuSceneGeometry::upload(ctx_, s.positions, s.triangles);
        std::optional<GpuSceneGeometry> boxGeometry;  // made when a from-boxes configuration runs
        std::optional<EmbreeBuilds> embreeRuns;       // made when a karras configuration runs
        // karras30-box: the seed's box-shaped lattice, to show what cubic cells buy. karras30-from-boxes:
        // built from the same primitive boxes Embree's rtcBuildBVH is given (GpuSceneGeometry::fromBoxes),
        // so the build gathers no vertices, as Embree's does not; the others build from the triangles.
        struct Config {
            BuildOptions options;
            bool fromBoxes = false;
        };
        std::vector<Config> configs = {{{BuilderKind::Karras, 30}},
                                       {{BuilderKind::Karras, 30}, true},
                                       {{BuilderKind::Karras, 63}},
                                       {{BuilderKind::Karras, 30, CentroidKind::Barycenter}},
                                       {{BuilderKind::Karras, 30, CentroidKind::BBox, 1, MortonLattice::Box}},
                                       {{BuilderKind::KarrasTopDown, 30}},
                                       {{BuilderKind::SplitList, 30}},
                                       {{BuilderKind::SplitList, 63}},
                                       {{BuilderKind::Ploc, 30}}};
        // RENDERTOOL_BENCH_BVH_CONFIGS=karras30,split30 limits the GPU builds to those configurations.
        const char* only = std::getenv("RENDERTOOL_BENCH_BVH_CONFIGS");
        std::string wanted = ",";  // appended piecewise: GCC 12 warns (-Wrestrict) on "," + s + ","
        if (only) wanted.append(only).append(",");
        for (const Config& config : configs) {
            const BuildOptions& o = config.options;
            const std::string configLabel = configName(o) + (config.fromBoxes ? "-from-boxes" : "");
            std::string name = configLabel + "/" + s.name;
            std::string needle = ",";
            needle.append(configLabel).append(",");
            if (only && wanted.find(needle) == std::string::npos) continue;
            if (options_.quick && o.builder == BuilderKind::SplitList && o.mortonBits == 63) continue;
            GpuResult g;
            try {
                if (config.fromBoxes && !boxGeometry) boxGeometry = GpuSceneGeometry::fromBoxes(ctx_, boxes);
                // karras builds get Embree LOW interleaved run by run: the comparison.
                std::function<double()> interleaved;
                if (o.builder == BuilderKind::Karras) {
                    if (!embreeRuns) {
                        embreeRuns.emplace(device_, boxes, RTC_BUILD_QUALITY_LOW);
                        embreeRuns->once();  // first-touch of its memory, untimed
                    }
                    interleaved = [&] { return embreeRuns->once(); };
                }
                g = buildGpu(ctx_, config.fromBoxes ? *boxGeometry : geometry, o, options_, interleaved);
            } catch (const std::runtime_error& e) {
                // The split list's marker list can outgrow the device (its bytes grow with 3k n).
                std::fprintf(stderr, "rendertool-bench: %s skipped: %s\n", name.c_str(), e.what());
                reporter_.report({name, n, "skipped", 0, "", 0, e.what()});
                continue;
            }
            double total = g.stageMs["bvh"];
            double mtris = n / (total * 1e3);
            reporter_.report(
                {name, n, "Mtris/s", mtris, "embree-low", lowMtris, "GPU total " + fmt(total) + " ms"});
            for (const char* stage : kStages)
                reporter_.report({name + "/" + stage, n, "ms", g.stageMs[stage], "", 0, ""});
            // The stages' own steps (summed over passes and iterations), e.g. bvh/sort/scatter and the split
            // list's bvh/hierarchy/markers: where a faster build would have to save.
            for (const auto& [stage, ms] : g.stageMs)
                if (std::count(stage.begin(), stage.end(), '/') >= 2)
                    reporter_.report({name + "/" + stage, n, "ms", ms, "", 0, ""});
            reporter_.report(
                {name + "/bvh", n, "ms", total, "embree-low", low.buildMs, "GPU total; ratio < 1 is faster"});
            reporter_.report({name + "/bvh", n, "ms", total, "embree-scene-low", sceneLowMs,
                              "against Embree's own scene build from the triangles; ratio < 1 is faster"});
            if (g.pairedSpeedRatio > 0) {
                reporter_.report({name + "/bvh-interleaved", n, "ms", total, "embree-low-interleaved",
                                  g.interleavedBaselineMs,
                                  "Embree LOW built after each GPU build; ratio < 1 is faster"});
                reporter_.report(
                    {name + "/speed-vs-embree-low-paired", n, "x", g.pairedSpeedRatio, "", 0,
                     "median over the interleaved runs of Embree LOW ms / GPU ms; above 1: faster"});
            }
            double sah = checkedSah(g.bvh, boxes, name);
            reporter_.report({name + "/sah", n, "SAH", sah, "embree-low", lowSah, "ratio <= 1: no worse"});
            reporter_.report({name + "/sah", n, "SAH", sah, "embree-medium", mediumSah, ""});
            reporter_.report({name + "/sah", n, "SAH", sah, "cpu-binned-sah", cpuSahCost, ""});
            reporter_.report(
                {name + "/bytes", n, "B/tri", double(g.bvhBytes) / n, "", 0, "nodes + primIndices"});
            reporter_.report({name + "/memory", n, "MiB", g.deviceBytes / 1048576.0, "", 0,
                              "device memory during the build, scene included"});
        }
    }

    // Validates the tree and reports its height (inner nodes on the longest path: what sizes traversal
    // stacks, and one measure of its shape) next to the SAH cost it returns.
    double checkedSah(const BvhHost& bvh, const std::vector<Aabb>& boxes, const std::string& what) {
        BvhStats stats;
        std::string error = validateBvh(bvh, boxes, &stats);
        if (!error.empty()) {
            std::fprintf(stderr, "rendertool-bench: %s: invalid tree: %s\n", what.c_str(), error.c_str());
            failed_ = true;
        }
        reporter_.report({what + "/height", boxes.size(), "levels", double(stats.maxDepth), "", 0, ""});
        return sahCost(bvh);
    }

    static std::string fmt(double v) {
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%.2f", v);
        return buf;
    }

    const BenchOptions& options_;
    Context& ctx_;
    Reporter reporter_;
    RTCDevice device_;
    bool failed_ = false;
};

}  // namespace

int runBvhBench(const BenchOptions& options) {
    ContextOptions contextOptions;
    contextOptions.deviceSelector = options.device;
    contextOptions.validation = options.validation;
    Context ctx(contextOptions);
    BvhBench bench(options, ctx);
    return bench.run();
}

}  // namespace rt::bench
