// rendertool-bench prims: prefix-scan throughput, 32- and 64-bit key-value radix sort throughput against
// std::stable_sort and a 2-thread CPU LSD radix sort on the same data in the same run, and the bytes per
// second the sort moves against a plain copy shader on the same device (the practical ceiling).
// GPU figures are the primitive's own timestamp scope ("scan", "sort", "copy"); input copies that restore
// the unsorted keys before each run sit outside it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "app/bench/bench_common.h"
#include "engine/prims/device_copy.h"
#include "engine/prims/prefix_scan.h"
#include "engine/prims/radix_sort.h"
#include "engine/stats/stage_times.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "engine/vk/gpu_profiler.h"

namespace rt::bench {
namespace {

constexpr uint32_t kCpuThreads = 2;

// The CPU baseline: LSD radix sort with 8-bit digits, every pass split over kCpuThreads contiguous ranges
// (per-thread histograms, then per-thread stable scatters), the same passes the GPU sort runs.
template <class Key>
void cpuRadixSort(std::vector<Key>& keys, std::vector<uint32_t>& values, uint32_t keyBits) {
    const size_t n = keys.size();
    std::vector<Key> keysTmp(n);
    std::vector<uint32_t> valuesTmp(n);
    const uint32_t passes = (keyBits + 7) / 8;
    std::array<std::array<size_t, 256>, kCpuThreads> offsets{};
    auto range = [n](uint32_t t) {
        return std::pair<size_t, size_t>{n * t / kCpuThreads, n * (t + 1) / kCpuThreads};
    };
    auto parallel = [](auto&& fn) {
        std::vector<std::thread> threads;
        for (uint32_t t = 1; t < kCpuThreads; ++t) threads.emplace_back(fn, t);
        fn(0u);
        for (auto& th : threads) th.join();
    };
    for (uint32_t pass = 0; pass < passes; ++pass) {
        const uint32_t shift = pass * 8;
        parallel([&](uint32_t t) {
            auto [begin, end] = range(t);
            offsets[t].fill(0);
            for (size_t i = begin; i < end; ++i) ++offsets[t][(keys[i] >> shift) & 0xFF];
        });
        size_t running = 0;
        for (uint32_t d = 0; d < 256; ++d) {
            for (uint32_t t = 0; t < kCpuThreads; ++t) {
                size_t c = offsets[t][d];
                offsets[t][d] = running;
                running += c;
            }
        }
        parallel([&](uint32_t t) {
            auto [begin, end] = range(t);
            auto& off = offsets[t];
            for (size_t i = begin; i < end; ++i) {
                size_t pos = off[(keys[i] >> shift) & 0xFF]++;
                keysTmp[pos] = keys[i];
                valuesTmp[pos] = values[i];
            }
        });
        keys.swap(keysTmp);
        values.swap(valuesTmp);
    }
}

template <class Key>
struct Pair {
    Key key;
    uint32_t value;
};

// Buffers sized once for the largest n; the pristine copies restore the unsorted input before each run.
// The texel-path sorts read keys and keysAlt through views of the same buffers, one set pair per key width.
struct Arrays {
    Buffer pristineKeys, pristineValues, keys, values, keysAlt, valuesAlt, scanOut, scratch;
    std::optional<RadixKeyTexels> texels32, texels64;
};

RadixSortOptions texelSortOptions() {
    RadixSortOptions o;
    o.keysFromTexels = true;
    return o;
}

class PrimsBench {
public:
    PrimsBench(const BenchOptions& options, Context& ctx)
        : options_(options),
          ctx_(ctx),
          profiler_(ctx),
          rec_(ctx, &profiler_),
          reporter_("prims", options, ctx),
          scan_(ctx),
          sort_(ctx),
          texelSort_(ctx, texelSortOptions()),
          copy_(ctx) {}

    int run() {
        std::vector<uint32_t> sizes =
            options_.quick ? std::vector<uint32_t>{1u << 16, 1u << 20, 1u << 22}
                           : std::vector<uint32_t>{1u << 16, 1u << 18, 1u << 20, 1u << 22, 1u << 24};
        reporter_.header(
            "GPU figures: GPU time of the primitive's own timestamp scope, median of " +
            std::to_string(options_.timedRuns()) + " runs after " + std::to_string(options_.warmup) +
            " warm-up; CPU baselines: wall clock, same data, same run (cpu_lsd_radix: " +
            std::to_string(kCpuThreads) +
            " threads).\nsortNN_traffic: each 8-bit pass reads and writes every pair once; its ratio to the "
            "copy "
            "shader (which reads and writes n pairs' bytes once) is the fraction of the practical ceiling.");
        allocate(sizes.back());
        for (uint32_t n : sizes) {
            double copyGBs = benchCopy(n);
            benchScan(n);
            benchSort<uint32_t>(n, 32, copyGBs);
            benchSort<uint64_t>(n, 64, copyGBs);
        }
        if (ctx_.validationMessageCount() > 0) {
            std::fprintf(stderr, "rendertool-bench: the validation layer reported messages\n");
            return 3;
        }
        return failed_ ? 2 : 0;
    }

private:
    void allocate(uint32_t maxN) {
        VkDeviceSize keyBytes = VkDeviceSize(maxN) * 8, valueBytes = VkDeviceSize(maxN) * 4;
        a_.pristineKeys = Buffer(ctx_, keyBytes, MemoryUsage::DeviceLocal, "bench/pristine-keys");
        a_.pristineValues = Buffer(ctx_, valueBytes, MemoryUsage::DeviceLocal, "bench/pristine-values");
        const VkBufferUsageFlags texelUsage = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
        a_.keys = Buffer(ctx_, keyBytes, MemoryUsage::DeviceLocal, "bench/keys", texelUsage);
        a_.values = Buffer(ctx_, valueBytes, MemoryUsage::DeviceLocal, "bench/values");
        a_.keysAlt = Buffer(ctx_, keyBytes, MemoryUsage::DeviceLocal, "bench/keys-alt", texelUsage);
        a_.valuesAlt = Buffer(ctx_, valueBytes, MemoryUsage::DeviceLocal, "bench/values-alt");
        a_.scanOut = Buffer(ctx_, valueBytes, MemoryUsage::DeviceLocal, "bench/scan-out");
        // The 32-bit views see twice as many keys in the same bytes; their scratch is sized for that.
        if (RadixKeyTexels::fits(ctx_, texelSort_, 2 * maxN)) {
            a_.texels32.emplace(ctx_, texelSort_, a_.keys, a_.keysAlt, KeyWidth::Bits32, "bench/texels32");
            a_.texels64.emplace(ctx_, texelSort_, a_.keys, a_.keysAlt, KeyWidth::Bits64, "bench/texels64");
        }
        VkDeviceSize scratch =
            std::max({sort_.scratchBytes(maxN), texelSort_.scratchBytes(maxN), scan_.scratchBytes(maxN)});
        a_.scratch =
            Buffer(ctx_, std::max<VkDeviceSize>(scratch, 16), MemoryUsage::DeviceLocal, "bench/scratch");
    }

    double gpuMedian(const std::function<void()>& record, const char* scope) {
        return medianMs(options_.warmup, options_.timedRuns(), [&] {
            record();
            return submitAndTime(rec_, scope);
        });
    }

    double cpuMedian(const std::function<void()>& prepare, const std::function<void()>& work) {
        return medianMs(options_.warmup, options_.timedRuns(), [&] {
            prepare();
            return wallMs(work);
        });
    }

    // Copies n 8-byte pairs' worth of memory; GB/s counts the bytes read plus the bytes written.
    double benchCopy(uint32_t n) {
        VkDeviceSize bytes = VkDeviceSize(n) * 8;
        double ms = gpuMedian([&] { copy_.record(rec_, a_.pristineKeys, a_.keysAlt, bytes); }, "copy");
        double gbs = 2.0 * double(bytes) / (ms * 1e6);
        reporter_.report({"copy", n, "GB/s", gbs, "", 0, "GPU timestamps of the copy scope"});
        return gbs;
    }

    void benchScan(uint32_t n) {
        std::vector<uint32_t> input(n);
        std::mt19937 rng(n);
        for (auto& x : input) x = rng() & 0xFFFF;
        a_.values.upload(input.data(), VkDeviceSize(n) * 4);
        ElementCount count = ElementCount::fromHost(n);
        double ms = gpuMedian(
            [&] { scan_.record(rec_, a_.values, a_.scanOut, count, ScanMode::Exclusive, a_.scratch); },
            "scan");
        std::vector<uint32_t> expected(n);
        double cpuMs =
            cpuMedian([] {}, [&] { std::exclusive_scan(input.begin(), input.end(), expected.begin(), 0u); });
        verify(a_.scanOut.download<uint32_t>(n) == expected, "scan", n);
        reporter_.report({"scan", n, "Gelem/s", n / (ms * 1e6), "std::exclusive_scan", n / (cpuMs * 1e6),
                          "GPU timestamps of the scan scope (exclusive, uint32); baseline: wall clock"});
    }

    template <class Key>
    void benchSort(uint32_t n, uint32_t keyBits, double copyGBs) {
        const bool wide = sizeof(Key) == 8;
        const std::string name = wide ? "sort64" : "sort32";
        std::mt19937_64 rng(n * 3 + keyBits);
        std::vector<Key> keys(n);
        for (auto& k : keys) k = static_cast<Key>(rng());
        std::vector<uint32_t> values(n);
        std::iota(values.begin(), values.end(), 0u);
        a_.pristineKeys.upload(keys.data(), VkDeviceSize(n) * sizeof(Key));
        a_.pristineValues.upload(values.data(), VkDeviceSize(n) * 4);

        // The sort of the pristine pairs: by address (sort_), or with the keys through texel views and the
        // counters and running offsets in storage texels (texelSort_, what the BVH build uses on CPU
        // devices).
        auto timeSort = [&](bool texels, std::vector<uint32_t>& sortedValues) {
            RadixSortBuffers buffers{a_.keys, a_.values, a_.keysAlt, a_.valuesAlt};
            if (texels) {
                const RadixKeyTexels* views = wide ? &*a_.texels64 : &*a_.texels32;
                buffers.keyTexels = views->keys();
                buffers.keyAltTexels = views->keysAlt();
                buffers.scratchTexels = views->scratchTexels();
            }
            const RadixSort& sort = texels ? texelSort_ : sort_;
            RadixSortResult result;
            double ms = gpuMedian(
                [&] {
                    rec_.copy(a_.pristineKeys, a_.keys, VkDeviceSize(n) * sizeof(Key));
                    rec_.copy(a_.pristineValues, a_.values, VkDeviceSize(n) * 4);
                    rec_.barrier();
                    result = sort.record(rec_, buffers, wide ? KeyWidth::Bits64 : KeyWidth::Bits32, keyBits,
                                         ElementCount::fromHost(n), a_.scratch);
                },
                "sort");
            sortedValues = (result.inAlternate ? a_.valuesAlt : a_.values).download<uint32_t>(n);
            return ms;
        };
        std::vector<uint32_t> gpuValues, texelValues;
        double ms = timeSort(false, gpuValues);
        const bool texels = a_.texels32.has_value();
        double texelMs = texels ? timeSort(true, texelValues) : 0.0;

        std::vector<Pair<Key>> pairs;
        double stableMs = cpuMedian(
            [&] {
                pairs.resize(n);
                for (uint32_t i = 0; i < n; ++i) pairs[i] = {keys[i], i};
            },
            [&] {
                std::stable_sort(pairs.begin(), pairs.end(),
                                 [](const auto& a, const auto& b) { return a.key < b.key; });
            });
        bool same = true;
        for (uint32_t i = 0; i < n && same; ++i) same = pairs[i].value == gpuValues[i];
        verify(same, name.c_str(), n);
        if (texels) verify(texelValues == gpuValues, (name + "-texels").c_str(), n);

        std::vector<Key> cpuKeys;
        std::vector<uint32_t> cpuValues;
        double radixMs = cpuMedian(
            [&] {
                cpuKeys = keys;
                cpuValues = values;
            },
            [&] { cpuRadixSort(cpuKeys, cpuValues, keyBits); });
        verify(cpuValues == gpuValues, (name + " cpu radix").c_str(), n);

        double mpairs = n / (ms * 1e3);
        const std::string note = "GPU timestamps of the sort scope (" + std::to_string(keyBits) +
                                 "-bit keys, uint32 values); baseline: wall clock";
        reporter_.report({name, n, "Mpairs/s", mpairs, "std::stable_sort", n / (stableMs * 1e3), note});
        reporter_.report({name, n, "Mpairs/s", mpairs, "cpu_lsd_radix_2threads", n / (radixMs * 1e3), note});
        if (texels) {
            const std::string texelNote =
                "the same sort with keys through texel views and its counters and "
                "running offsets in storage texels (the BVH build's path on CPU "
                "devices); baseline: the address path, same run";
            reporter_.report(
                {name + "-texels", n, "Mpairs/s", n / (texelMs * 1e3), name + "-address", mpairs, texelNote});
            reporter_.report({name + "-texels", n, "Mpairs/s", n / (texelMs * 1e3), "std::stable_sort",
                              n / (stableMs * 1e3), note});
        }
        double bytesPerPass = 2.0 * double(n) * (sizeof(Key) + 4);
        double sortGBs = sort_.passCount(keyBits) * bytesPerPass / (ms * 1e6);
        reporter_.report({name + "_traffic", n, "GB/s", sortGBs, "copy_shader", copyGBs,
                          "pairs read and written once per pass, over the sort scope's GPU time"});
    }

    void verify(bool ok, const char* what, uint32_t n) {
        if (ok) return;
        std::fprintf(stderr, "rendertool-bench: %s of %u elements gave a wrong result\n", what, n);
        failed_ = true;
    }

    const BenchOptions& options_;
    Context& ctx_;
    GpuProfiler profiler_;
    CommandRecorder rec_;
    Reporter reporter_;
    PrefixScan scan_;
    RadixSort sort_;
    RadixSort texelSort_;
    DeviceCopy copy_;
    Arrays a_;
    bool failed_ = false;
};

}  // namespace

int runPrimsBench(const BenchOptions& options) {
    ContextOptions contextOptions;
    contextOptions.deviceSelector = options.device;
    contextOptions.validation = options.validation;
    Context ctx(contextOptions);
    PrimsBench bench(options, ctx);
    return bench.run();
}

}  // namespace rt::bench
