#pragma once
// Ray sorting between bounces (Garanzha and Loop, "Fast Ray Sorting and Breadth-First Packet Traversal for
// GPU Ray Tracing", EG 2010; the seed's second half): the RayReorder the wavefront path tracer calls before
// each extension and shadow stage. Per queue, in the renderer's command buffer, every count on the GPU:
//   sort/hash        the coherence key per ray and, in queue order, the heads of runs of equal keys
//   sort/compress    the runs as chunks: ChunkBase (compaction of the head flags), ChunkHash, ChunkSize
//   sort/sort        the chunks by key, a stable radix sort over the key's bits only
//   sort/decompress  sizes in sorted order, their scan, the bases scattered into S, a segmented scan: the
//                    permutation (sorted position -> queue entry)
//   sort/packets     runs of one key cut into packets of at most --packet-size rays, one trace work-group
//                    each (no packets: the trace takes work-group-sized blocks of the sorted order)
//   sort/gather      only when the order is used by gathering (RayOrderUse::Gather)
// `direct` sorts every ray's key instead (no compression; what compression buys), `morton` uses the
// interleaved key of shared/raysort.h with the gl steps, and `auto` decides per bounce and queue from what
// it measures as the render goes (RaySortSettings::mode). The shadow queue's scopes are shadow_sort/....
// The image never depends on any of it: random numbers are keyed by (pixel, sample, dimension), and every
// mode gives the same pixels as `off` (tests/gpu/test_ray_sort_render.cpp).
//
// This implements engine/render/ray_reorder.h, the interface the renderer owns; it includes no other
// render header and knows the renderer only through RayQueueView and the batch times.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/prims/prims_common.h"
#include "engine/render/ray_reorder.h"

namespace rt {

class Buffer;
class Context;

enum class RaySortMode {
    Off,     // never reorder
    Gl,      // the seed's: hash, compress, sort the chunks, decompress, packets
    Direct,  // radix sort of every ray's key, no compression
    Morton,  // gl's steps with one key that interleaves origin and direction bits
    Auto,    // gl where it measured faster, per bounce and queue (below)
};

// The two ways the trace stage can use the sorted order: through the permutation, or with the queue's data
// gathered into sorted order (every ray, slot and contribution moved twice: into a second buffer and back,
// since shade and the next bounce read the queue in place). Permutation is the default, being faster
// overall: on sampleroom's diffuse bounces 1-3 (rendertool-bench sort --quick, direct keys, lavapipe on an
// AMD EPYC Zen 3) gathering made the trace itself faster (0.78-0.81 of unsorted against 0.85-0.87 through
// the permutation) but cost 44-53 ms per bounce where it saved 25-40, so sort plus trace came to
// 1.06-1.09 of unsorted against 1.02-1.04. The sorted rays' loads are scattered either way; gathering
// only moves the scatter into a pass of its own.
enum class RayOrderUse {
    Permutation,  // the trace kernels read the queue entry at each sorted position (RaySortTraceOrder)
    Gather,       // the queue itself is permuted: rays, slots and contributions into sorted order, in place
};

struct RaySortSettings {
    RaySortMode mode = RaySortMode::Off;
    bool extensionQueue = true;  // --sort-queues extension,shadow
    bool shadowQueue = true;
    // Camera rays (bounce 0) leave the generate pass in image order, as coherent as a sort would make them.
    uint32_t fromBounce = 1;
    uint32_t originBits = 4;  // per axis of the origin grid (0..gpu::kRaySortMaxOriginBits)
    uint32_t dirBits = 1;     // per coordinate of a direction-cube face (0..gpu::kRaySortMaxDirBits)
    uint32_t packetSize =
        0;  // rays per packet at most; 0 = no packets (work-group blocks of the sorted order)
    RayOrderUse orderUse = RayOrderUse::Permutation;
};

RaySortMode parseRaySortMode(std::string_view text);  // throws std::invalid_argument naming --sort
const char* raySortModeName(RaySortMode mode);
// Throws std::invalid_argument naming the option (--sort-origin-bits, --sort-dir-bits, --packet-size, ...).
void validate(const RaySortSettings& settings);
// The largest packet the trace stages take (their work-group size, shaders/shared/trace.h).
uint32_t raySortMaxPacketSize();

// One bounce's queue over a render (every batch), as the sorter saw and measured it.
struct RaySortQueueReport {
    uint32_t bounce = 0;
    bool shadow = false;
    bool decision = false;  // the queue is sorted (auto: its decision, once made; else the mode's)
    bool decided = false;   // auto: the decision is made (false: still trying both, or not auto)
    uint64_t batches = 0;   // batches in which the queue was handed over
    uint64_t sortedBatches = 0;
    uint64_t rays = 0;        // in all batches
    uint64_t sortedRays = 0;  // in the sorted ones
    uint64_t chunks = 0;      // after compression, over the sorted batches (direct: the rays)
    uint64_t packets = 0;     // over the sorted batches, with packets on
    // From the batches' GPU times (0 without a profiler): the sort's own scope, and the trace stage in
    // sorted and in unsorted batches, with the rays those batches traced.
    double sortMs = 0;
    double sortedTraceMs = 0;
    double unsortedTraceMs = 0;
    uint64_t timedSortedRays = 0;
    uint64_t timedUnsortedRays = 0;
    double compressionRatio() const { return chunks ? double(sortedRays) / double(chunks) : 0.0; }
};

class RaySorter final : public RayReorder {
public:
    RaySorter(const Context& ctx, const RaySortSettings& settings);
    ~RaySorter() override;
    RaySorter(const RaySorter&) = delete;
    RaySorter& operator=(const RaySorter&) = delete;

    void beginRender(uint32_t maxDepth, uint64_t batches) override;
    TraceOrder record(CommandRecorder& rec, const RayQueueView& queue) override;
    void batchFinished(const StageTimes* batchTimes) override;

    const RaySortSettings& settings() const { return settings_; }
    uint32_t keyBits() const;
    KeyWidth keyWidth() const;
    // Per bounce and queue handed over since beginRender, in bounce order (extension before shadow).
    std::vector<RaySortQueueReport> reports() const;
    // The reports as JSON counters: sort/bounceN/{extension,shadow}/{decision,rays,chunks,compression,...}.
    std::vector<std::pair<std::string, double>> counters() const;
    // One line per sorted or decided queue, for the run's printout.
    std::string summary() const;

    // The last sort's arrays (tests, the bench; null before the first sort): the keys in queue order (gl
    // and morton only), the permutation (sorted position -> queue entry; also when the queue was gathered),
    // the packets (uvec2 first position, rays) and the count words at the start of state()
    // (gpu::kRaySortWord*: chunks, runs, packets).
    const Buffer* lastKeys() const;
    const Buffer* lastPermutation() const;
    const Buffer* lastPackets() const;
    const Buffer& state() const;
    // Device bytes of the sorter's buffers (they grow with the largest queue handed over), and what they
    // take per queue entry for `settings` (the scans' scratch included), for the memory check of a run.
    uint64_t deviceBytes() const;
    static uint64_t bytesPerRay(const RaySortSettings& settings);

private:
    void planAutoTrials();

    struct Impl;
    std::unique_ptr<Impl> impl_;
    RaySortSettings settings_;
};

}  // namespace rt
