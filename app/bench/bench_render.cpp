// rendertool-bench render: the wavefront path tracer on the built-in Cornell box and two shared scenes.
// Per scene: GPU time of the frame (the pt/* stages, BVH build excluded and reported apart), samples/s,
// Mrays/s of all rays and of extension and shadow rays, and each stage's share. When Mitsuba 3's
// environment exists (tools/mitsuba_setup.sh: build/mitsuba-venv), Mitsuba renders the same scene (the
// converter of tools/mitsuba/, with the camera and environment rendertool used) at the same resolution,
// spp and depth on every core, and the figures carry it as the baseline; the images are compared with a
// high-spp Mitsuba reference (cached in build/mitsuba-refs/), each by its relative MSE, and with each other
// by the z of their mean difference. Both render the scenes' diffuse and emissive subset, which the
// converter can express exactly: every material is reduced to its Lambertian base (KHR_materials_specular
// 0, not metallic, opaque, untextured), as tools/mitsuba/gltf_to_mitsuba.py converts it.
#include "app/bench/bench_render.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "engine/bvh/build_options.h"
#include "engine/io/exr_image.h"
#include "engine/io/image_compare.h"
#include "engine/render/wavefront_renderer.h"
#include "engine/scene/gltf_loader.h"
#include "engine/stats/stage_times.h"
#include "engine/vk/context.h"
#include "engine/vk/gpu_profiler.h"

namespace rt::bench {
namespace {

struct RenderCase {
    std::string name;
    std::filesystem::path scene;
    uint32_t width, height, spp, maxDepth;
};

std::filesystem::path sourceDir() {
    return std::filesystem::path(RT_DEFAULT_SCENE).parent_path().parent_path();
}

std::vector<RenderCase> cases(bool quick) {
    const std::filesystem::path shared = defaultSharedScenesDir();
    const uint32_t spp = quick ? 16 : 64;
    std::vector<RenderCase> list = {
        {"cornell_box", sourceDir() / "scenes" / "cornell_box.gltf", 256, 256, spp, 5},
        {"chinesedragon", shared / "chinesedragon" / "chinesedragon.gltf", 256, 192, spp, 5},
        {"sampleroom", shared / "sampleroom" / "sampleroom.gltf", 256, 192, spp, 5},
    };
    if (quick)
        for (RenderCase& c : list) c.width /= 2, c.height /= 2;
    // RENDERTOOL_BENCH_SCENES (a device machine's copy of the scenes) wins where it has a file of that name.
    if (benchScenesChosen()) {
        for (const std::filesystem::path& file : benchSceneFiles())
            for (RenderCase& c : list)
                if (file.filename() == c.scene.filename()) c.scene = file;
    }
    return list;
}

std::string shellQuote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// Runs a command and returns its stdout (the child's stderr goes to ours), or nullopt when it fails.
std::optional<std::string> capture(const std::string& command) {
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return std::nullopt;
    std::string out;
    char buffer[4096];
    while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
    if (::pclose(pipe) != 0) return std::nullopt;
    return out;
}

struct MitsubaRun {
    double renderMs = 0;
    RgbaImage image;
    std::string variant;
};

class Mitsuba {
public:
    Mitsuba() : root_(sourceDir()), python_(root_ / "build" / "mitsuba-venv" / "bin" / "python") {}
    bool available() const { return std::filesystem::exists(python_); }

    // Converts the case with rendertool's camera and environment; returns the XML's path.
    std::optional<std::filesystem::path> convert(const RenderCase& c, const scene::Scene& s) const {
        const auto dir = root_ / "build" / "mitsuba-scenes";
        std::filesystem::create_directories(dir);
        const auto camera = dir / (c.name + "-camera.json");
        std::ofstream(camera) << nlohmann::json{
            {"position", {s.camera.position.x, s.camera.position.y, s.camera.position.z}},
            {"target", {s.camera.target.x, s.camera.target.y, s.camera.target.z}},
            {"up", {s.camera.up.x, s.camera.up.y, s.camera.up.z}},
            {"fov_y_degrees", glm::degrees(s.camera.fovYRadians)}}
                                        .dump();
        const glm::vec3 env = s.environment.radiance;
        char envText[96];
        std::snprintf(envText, sizeof envText, "%.9g,%.9g,%.9g", env.r, env.g, env.b);
        const bool black = env == glm::vec3(0.0f) && !s.environment.equirectMap;
        const auto xml = dir / (c.name + ".xml");
        const std::string command = shellQuote(python_.string()) + " " +
                                    shellQuote((root_ / "tools" / "mitsuba" / "gltf_to_mitsuba.py").string()) + " " +
                                    shellQuote(c.scene.string()) + " " + shellQuote(xml.string()) + " --width " +
                                    std::to_string(c.width) + " --height " + std::to_string(c.height) + " --spp " +
                                    std::to_string(c.spp) + " --max-depth " + std::to_string(c.maxDepth) +
                                    " --camera-json " + shellQuote(camera.string()) + " --env " +
                                    (black ? std::string("none") : std::string(envText)) + " >&2";
        if (!capture(command)) return std::nullopt;
        return xml;
    }

    std::optional<MitsubaRun> render(const std::filesystem::path& xml, uint32_t spp, const std::filesystem::path& out,
                                     bool warmup) const {
        const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
        const std::string command =
            shellQuote(python_.string()) + " " + shellQuote((root_ / "tools" / "mitsuba" / "render_mitsuba.py").string()) +
            " " + shellQuote(xml.string()) + " --variant llvm_ad_rgb --threads " + std::to_string(threads) +
            " --spp " + std::to_string(spp) + " --out " + shellQuote(out.string()) + (warmup ? "" : " --no-warmup") +
            " --json";
        std::optional<std::string> text = capture(command);
        if (!text) return std::nullopt;
        const size_t brace = text->rfind('{');
        if (brace == std::string::npos) return std::nullopt;
        nlohmann::json j = nlohmann::json::parse(text->substr(brace), nullptr, false);
        if (j.is_discarded() || !j.contains("render_ms")) return std::nullopt;
        MitsubaRun run;
        run.renderMs = j["render_ms"].get<double>();
        run.variant = j.value("variant", "llvm_ad_rgb");
        run.image = readExr(out);
        return run;
    }

    // A high-spp Mitsuba image of the case, rendered once and kept.
    std::optional<RgbaImage> reference(const RenderCase& c, const std::filesystem::path& xml, uint32_t spp) const {
        const auto dir = root_ / "build" / "mitsuba-refs";
        std::filesystem::create_directories(dir);
        const auto path = dir / (c.name + "-" + std::to_string(c.width) + "x" + std::to_string(c.height) + "-d" +
                                 std::to_string(c.maxDepth) + "-" + std::to_string(spp) + "spp.exr");
        if (!std::filesystem::exists(path)) {
            std::fprintf(stderr, "rendertool-bench render: rendering the %u-spp Mitsuba reference %s once\n", spp,
                         path.string().c_str());
            if (!render(xml, spp, path, /*warmup=*/false)) return std::nullopt;
        }
        return readExr(path);
    }

private:
    std::filesystem::path root_;
    std::filesystem::path python_;
};

// GPU milliseconds of the frame's path-tracing stages (every pt/* top-level scope) and of the BVH build.
struct FrameTimes {
    double ptMs = 0;
    double buildMs = 0;
    StageTimes stages;
};

FrameTimes renderOnce(const Context& ctx, WavefrontRenderer& renderer, const scene::Scene& s,
                      const PathTracerSettings& settings, PathTracerStats& stats, RgbaImage* image) {
    FrameTimes t;
    GpuProfiler profiler(ctx);
    PathTracerOutput out = renderer.render(s, RgbaImage{}, settings, &profiler, &t.stages, &stats);
    for (const StageStat& stage : t.stages.stages()) {
        if (stage.depth != 0 || stage.source != "gpu") continue;
        if (stage.name == "pt") t.ptMs += stage.totalMs;
        if (stage.name == "bvh" || stage.name == "trace") t.buildMs += stage.totalMs;
    }
    if (image) *image = std::move(out.beauty);
    return t;
}

}  // namespace

int runRenderBench(const BenchOptions& options) {
    ContextOptions contextOptions;
    contextOptions.deviceSelector = options.device;
    contextOptions.validation = options.validation;
    Context ctx(contextOptions);
    Reporter reporter("render", options, ctx);
    Mitsuba mitsuba;
    const bool withMitsuba = mitsuba.available() && std::getenv("RENDERTOOL_BENCH_NO_MITSUBA") == nullptr;
    reporter.header(
        "GPU timestamps of the pt/* stages per frame (BVH build apart), median of the timed runs after a warm-up;"
        "\nbaseline: " +
        std::string(withMitsuba ? "Mitsuba 3 llvm_ad_rgb (path integrator) on every core, render only, kernels "
                                  "compiled"
                                : "none (no build/mitsuba-venv: tools/mitsuba_setup.sh)"));

    for (const RenderCase& c : cases(options.quick)) {
        if (!std::filesystem::exists(c.scene)) {
            std::fprintf(stderr, "rendertool-bench render: %s is missing; skipped\n", c.scene.string().c_str());
            continue;
        }
        scene::LoadOptions load;
        load.aspect = static_cast<float>(c.width) / static_cast<float>(c.height);
        scene::Scene s = scene::loadScene(c.scene, load);
        for (scene::Material& m : s.materials) {
            m.metallic = 0.0f;
            m.specularFactor = 0.0f;
            m.transmission = 0.0f;
            m.alphaMode = scene::AlphaMode::Opaque;
            m.baseColorTexture = m.metallicRoughnessTexture = m.emissiveTexture = m.normalTexture = scene::kNoTexture;
            m.specularTexture = m.specularColorTexture = m.transmissionTexture = scene::kNoTexture;
        }
        PathTracerSettings settings;
        settings.width = c.width;
        settings.height = c.height;
        settings.samplesPerPixel = c.spp;
        settings.maxDepth = c.maxDepth;
        WavefrontRenderer renderer(ctx, BuildOptions{});
        PathTracerStats stats;
        RgbaImage ours;
        for (uint32_t i = 0; i < options.warmup; ++i) renderOnce(ctx, renderer, s, settings, stats, nullptr);
        std::vector<double> ptMs, buildMs;
        std::vector<FrameTimes> runs;
        for (uint32_t i = 0; i < options.timedRuns(); ++i) {
            runs.push_back(renderOnce(ctx, renderer, s, settings, stats, i == 0 ? &ours : nullptr));
            ptMs.push_back(runs.back().ptMs);
            buildMs.push_back(runs.back().buildMs);
        }
        const double gpuMs = median(ptMs);
        const uint64_t samples = uint64_t{c.width} * c.height * c.spp;
        uint64_t extension = 0, shadow = 0;
        for (uint64_t r : stats.extensionRays) extension += r;
        for (uint64_t r : stats.shadowRays) shadow += r;

        std::optional<MitsubaRun> peer;
        std::optional<RgbaImage> reference;
        if (withMitsuba) {
            if (auto xml = mitsuba.convert(c, s)) {
                const auto out = std::filesystem::path(RT_DEFAULT_SCENE).parent_path().parent_path() / "build" /
                                 "mitsuba-scenes" / (c.name + "-bench.exr");
                std::vector<double> times;
                for (uint32_t i = 0; i < options.timedRuns(); ++i) {
                    std::optional<MitsubaRun> run = mitsuba.render(*xml, c.spp, out, /*warmup=*/true);
                    if (!run) break;
                    times.push_back(run->renderMs);
                    if (!peer) peer = std::move(run);
                }
                if (peer) peer->renderMs = median(times);
                reference = mitsuba.reference(c, *xml, options.quick ? 256 : 1024);
            }
            if (!peer) std::fprintf(stderr, "rendertool-bench render: Mitsuba failed on %s\n", c.name.c_str());
        }
        const std::string baseline = peer ? "mitsuba3_" + peer->variant : "";
        auto withPeer = [&](Figure f, double peerValue) {
            if (peer) {
                f.baseline = baseline;
                f.baselineValue = peerValue;
            }
            return f;
        };
        const std::string note = std::to_string(c.width) + "x" + std::to_string(c.height) + ", " +
                                 std::to_string(c.spp) + " spp, depth " + std::to_string(c.maxDepth);
        // Time as a throughput, so that ratio > 1 means faster, as for every bench figure.
        reporter.report(withPeer({c.name, samples, "gpu_ms", gpuMs, "", 0, note}, peer ? peer->renderMs : 0));
        reporter.report(withPeer({c.name, samples, "samples/s", samples / (gpuMs / 1e3), "", 0, note},
                                 peer ? samples / (peer->renderMs / 1e3) : 0));
        reporter.report({c.name, samples, "bvh_build_ms", median(buildMs), "", 0, "GPU build, once per frame"});
        reporter.report({c.name, extension + shadow, "Mrays/s", (extension + shadow) / (gpuMs * 1e3), "", 0,
                         "extension + shadow rays over the frame's GPU time"});
        reporter.report({c.name, extension, "extension_rays_per_sample", double(extension) / samples, "", 0, ""});
        reporter.report({c.name, shadow, "shadow_rays_per_sample", double(shadow) / samples, "", 0, ""});
        // Each stage kind's share of the frame, summed over bounces, and its trace throughput.
        StageTimes stages = runs.front().stages;
        for (uint32_t b = 0; b < stats.extensionRays.size(); ++b) {
            stages.addRays("pt/bounce" + std::to_string(b) + "/extend", stats.extensionRays[b]);
            stages.addRays("pt/bounce" + std::to_string(b) + "/shadow", stats.shadowRays[b]);
        }
        stages.addTotalsOver("pt/bounce", "pt/total");
        const double frameMs = runs.front().ptMs;
        for (const char* stage : {"pt/generate", "pt/total/queue", "pt/total/extend", "pt/total/shade",
                                  "pt/total/shadow_queue", "pt/total/shadow", "pt/accumulate", "pt/resolve"}) {
            const StageStat* st = stages.find(stage);
            if (!st) continue;
            reporter.report({c.name + ":" + std::string(stage).substr(3), samples, "share", st->totalMs / frameMs,
                             "", 0, "of the first timed frame"});
            if (st->rays > 0)
                reporter.report({c.name + ":" + std::string(stage).substr(3), st->rays, "Mrays/s", st->mraysPerSecond(),
                                 "", 0, ""});
        }
        if (peer && reference && reference->width == ours.width && reference->height == ours.height &&
            peer->image.width == ours.width) {
            const double oursRel = compareImages(ours, *reference).relativeMse;
            const double peerRel = compareImages(peer->image, *reference).relativeMse;
            reporter.report({c.name, samples, "relmse_vs_mitsuba_reference", oursRel, "mitsuba3_same_spp", peerRel,
                             "relative MSE against a high-spp Mitsuba image; ratio < 1: less error"});
            reporter.report({c.name, samples, "mean_difference_z", meanDifferenceZ(ours, peer->image), "", 0,
                             "z of mean(ours - Mitsuba) over pixels: below 4 agrees within the noise"});
        }
    }
    return 0;
}

}  // namespace rt::bench
