#include "engine/raysort/ray_sorter.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "engine/passes/ray_chunk_order_pass.h"
#include "engine/passes/ray_chunks_pass.h"
#include "engine/passes/ray_decompress_pass.h"
#include "engine/passes/ray_gather_pass.h"
#include "engine/passes/ray_hash_pass.h"
#include "engine/passes/ray_packets_pass.h"
#include "engine/passes/ray_sort_args_pass.h"
#include "engine/prims/prefix_scan.h"
#include "engine/prims/radix_sort.h"
#include "engine/prims/segmented_scan.h"
#include "engine/prims/stream_compaction.h"
#include "engine/raysort/auto_sort_policy.h"
#include "engine/raysort/ray_sort_key.h"
#include "engine/raysort/ray_sort_report.h"
#include "engine/stats/stage_times.h"
#include "engine/trace/ray_buffer.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/pt.h"
#include "shaders/shared/raysort.h"
#include "shaders/shared/trace.h"

namespace rt {

namespace {

constexpr uint32_t kQueuesPerBounce = 2;  // extension, shadow
constexpr uint32_t kStatWords = 4;        // per bounce and queue: rays, chunks, runs, packets
constexpr uint32_t kStatSlots = (gpu::kPtMaxDepth + 1) * kQueuesPerBounce;

VkDeviceSize argsOffset(uint32_t dispatch) {
    return gpu::kRaySortArgsOffset + 16 * VkDeviceSize{dispatch};
}
VkDeviceSize orderOffset(bool permutation, bool packets) {
    return sizeof(gpu::RaySortTraceOrder) * VkDeviceSize{(permutation ? 2u : 0u) + (packets ? 1u : 0u)};
}

// One indirect dispatch of one invocation per counted element (the count at `countAddress`, at most
// `capacity`) into the state buffer's args slot `dispatch`, then the barrier its users need.
void recordDispatchArgs(CommandRecorder& rec, const RaySortArgsPass& args, VkDeviceAddress countAddress, uint32_t capacity,
                        VkDeviceAddress stateAddress, uint32_t dispatch) {
    gpu::RaySortArgsPush a{};
    a.countAddress = countAddress;
    a.maxCount = capacity;
    a.argsA = stateAddress + argsOffset(dispatch);
    a.groupSizeA = gpu::kRaySortWorkgroupSize;
    args.record(rec, a);
    rec.barrier();
}

// Everything sized by the queue capacity; replaced (never resized) when a larger queue comes.
struct SortBuffers {
    uint32_t capacity = 0;
    Buffer rayKeys;        // gl, morton: the key per ray in queue order
    Buffer heads;          // head flags of the compression, then of the decompression
    Buffer segmentValues;  // S: all ones between sorts
    Buffer chunkBase;
    Buffer chunkKeys, chunkKeysAlt;  // the radix sort's keys (direct: every ray's)
    Buffer chunkIds, chunkIdsAlt;    // and values
    Buffer chunkSizes, sortedSizes, sortedBases;
    Buffer runHeads, runStarts, packetsInRun, packets;
    Buffer permutation;  // gl, morton
    Buffer orders;       // gpu::kRaySortOrderCount gpu::RaySortTraceOrder, by orderOffset()
    std::optional<RadixKeyTexels> keyTexels;
    RayBuffer gatherRays;  // RayOrderUse::Gather
    Buffer gatherSlots, gatherPayload;
    Buffer scratch;
    bool segmentValuesFilled = false;
};

}  // namespace

struct RaySorter::Impl {
    const Context& ctx;
    RayHashPass hash;
    RaySortArgsPass args;
    RayChunksPass chunks;
    RayChunkOrderPass chunkOrder;
    RayDecompressPass decompress;
    RayPacketsPass packets;
    RayGatherPass gather;
    PrefixScan scan;
    StreamCompaction compaction;
    SegmentedScan segmentedScan;
    RadixSort sort;
    Buffer state;  // counts, indirect arguments, trace orders (gpu::kRaySort* offsets)
    Buffer stats;  // per bounce and queue, the last batch's counts (host-readable)
    std::unique_ptr<SortBuffers> buffers;
    // Buffers a larger queue replaced: commands recorded earlier may still use them until the submit.
    std::vector<std::unique_ptr<SortBuffers>> retired;

    // Per bounce and queue: what this render saw and measured.
    struct QueueState {
        RaySortQueueReport report;
        std::string sortStage, traceStage;  // full scope names
        bool seen = false;                  // handed over in the current batch
        bool sorted = false;                // and sorted
        uint32_t sortTries = 0, skipTries = 0;
        bool trialPlanned = false;  // auto: sort in the next batch, as the trial (engine/raysort/auto_sort_policy.h)
        enum class Choice { Undecided, Sort, Skip } choice = Choice::Undecided;
    };
    std::vector<MeasuredSortCost> sortCosts;  // auto: every timed sort of this render
    uint64_t renderBatches = 0;               // the batches the render takes (beginRender)
    std::vector<QueueState> queues = std::vector<QueueState>(kStatSlots);
    bool anyLastSort = false;
    bool lastDirect = false;

    Impl(const Context& c, const RaySortSettings& s)
        : ctx(c),
          hash(c),
          args(c),
          chunks(c),
          chunkOrder(c),
          decompress(c),
          packets(c),
          gather(c),
          scan(c),
          compaction(c),
          segmentedScan(c),
          sort(c, RadixSortOptions{.keysFromTexels = c.info().isCpu()}),
          state(c, gpu::kRaySortStateBytes, MemoryUsage::DeviceLocal, "raysort/state"),
          stats(c, VkDeviceSize{kStatSlots} * kStatWords * 4, MemoryUsage::Readback, "raysort/stats") {
        (void)s;
    }
};

RaySorter::RaySorter(const Context& ctx, const RaySortSettings& settings)
    : impl_(std::make_unique<Impl>(ctx, settings)), settings_(settings) {
    validate(settings);
}

RaySorter::~RaySorter() = default;

uint32_t RaySorter::keyBits() const {
    return raySortKeyBits(settings_.originBits, settings_.dirBits);
}
KeyWidth RaySorter::keyWidth() const {
    return keyBits() <= 32 ? KeyWidth::Bits32 : KeyWidth::Bits64;
}

void RaySorter::beginRender(uint32_t maxDepth, uint64_t batches) {
    (void)maxDepth;
    for (Impl::QueueState& q : impl_->queues) q = Impl::QueueState{};
    impl_->sortCosts.clear();
    impl_->renderBatches = batches;
    impl_->retired.clear();
}

namespace {

bool wantsSort(const RaySortSettings& s, const RayQueueView& q) {
    if (s.mode == RaySortMode::Off) return false;
    if (q.bounce < s.fromBounce) return false;
    return q.shadow ? s.shadowQueue : s.extensionQueue;
}

}  // namespace

TraceOrder RaySorter::record(CommandRecorder& rec, const RayQueueView& queue) {
    Impl& m = *impl_;
    if (!queue.rays || !queue.slots || !queue.counters)
        throw std::logic_error("RaySorter: the queue view lacks its rays, slots or counters");
    if (queue.shadow && !queue.payload)
        throw std::logic_error("RaySorter: a shadow queue without its contributions");
    if (queue.bounce > gpu::kPtMaxDepth) throw std::logic_error("RaySorter: bounce past kPtMaxDepth");
    const uint32_t slot = queue.bounce * kQueuesPerBounce + (queue.shadow ? 1u : 0u);
    const VkDeviceSize statOffset = VkDeviceSize{slot} * kStatWords * 4;
    Impl::QueueState& qs = m.queues[slot];
    qs.report.bounce = queue.bounce;
    qs.report.shadow = queue.shadow;
    qs.sortStage = queue.stagePrefix + (queue.shadow ? "/shadow_sort" : "/sort");
    qs.traceStage = queue.traceStage;
    qs.seen = true;
    // The queue's length for the batch's figures, whether sorted or not.
    rec.copy(*queue.counters, m.stats, 4, VkDeviceSize{queue.countWord} * 4, statOffset);

    bool sortIt = wantsSort(settings_, queue);
    if (sortIt && settings_.mode == RaySortMode::Auto) {
        using Choice = Impl::QueueState::Choice;
        if (qs.choice == Choice::Undecided) {
            // Unsorted first (measured at no cost), then a sorted trial where batchFinished planned one.
            sortIt = qs.skipTries > 0 && qs.sortTries == 0 && qs.trialPlanned;
            (sortIt ? qs.sortTries : qs.skipTries)++;
        } else {
            sortIt = qs.choice == Choice::Sort;
        }
    }
    qs.sorted = sortIt;
    if (!sortIt) return {};

    const uint32_t capacity = std::max(queue.capacity, 1u);
    const KeyWidth width = keyWidth();
    const uint32_t words = static_cast<uint32_t>(width);
    const bool direct = settings_.mode == RaySortMode::Direct;
    const bool gather = settings_.orderUse == RayOrderUse::Gather;
    const uint32_t traceWorkgroup =
        queue.traceWorkgroupSize ? queue.traceWorkgroupSize : gpu::kTraceWorkgroupSize;
    const uint32_t packetSize = std::min(settings_.packetSize, traceWorkgroup);
    const bool withPackets = packetSize > 0;

    if (!m.buffers || m.buffers->capacity < capacity) {
        if (m.buffers) m.retired.push_back(std::move(m.buffers));
        auto b = std::make_unique<SortBuffers>();
        const Context& ctx = m.ctx;
        b->capacity = capacity;
        const VkDeviceSize n = capacity;
        auto device = [&](VkDeviceSize bytes, const char* name, VkBufferUsageFlags extra = 0) {
            return Buffer(ctx, std::max<VkDeviceSize>(bytes, 16), MemoryUsage::DeviceLocal, name, extra);
        };
        const bool texels = m.sort.buildsTexelPasses() && RadixKeyTexels::fits(ctx, m.sort, capacity);
        const VkBufferUsageFlags keyUsage = texels ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT : 0;
        b->rayKeys = device(n * 4 * words, "raysort/ray-keys");
        b->heads = device(n * 4, "raysort/heads");
        b->segmentValues = device(n * 4, "raysort/segment-values");
        b->chunkBase = device(n * 4, "raysort/chunk-base");
        b->chunkKeys = device(n * 4 * words, "raysort/chunk-keys", keyUsage);
        b->chunkKeysAlt = device(n * 4 * words, "raysort/chunk-keys-alt", keyUsage);
        b->chunkIds = device(n * 4, "raysort/chunk-ids");
        b->chunkIdsAlt = device(n * 4, "raysort/chunk-ids-alt");
        b->chunkSizes = device(n * 4, "raysort/chunk-sizes");
        b->sortedSizes = device(n * 4, "raysort/sorted-sizes");
        b->sortedBases = device(n * 4, "raysort/sorted-bases");
        b->runHeads = device(n * 4, "raysort/run-heads");
        b->runStarts = device(n * 4, "raysort/run-starts");
        b->packetsInRun = device(n * 4, "raysort/packets-in-run");
        b->packets = device(n * 8, "raysort/packets");
        b->permutation = device(n * 4, "raysort/permutation");
        // The trace orders name these buffers, so they live and die with them. A sorter's permutation is
        // always in one place (the direct sort's is its sorted values).
        const VkDeviceAddress permutationAddress =
            !direct
                ? b->permutation.address()
                : (m.sort.resultInAlternate(keyBits()) ? b->chunkIdsAlt.address() : b->chunkIds.address());
        std::vector<gpu::RaySortTraceOrder> orders(gpu::kRaySortOrderCount);
        for (uint32_t k = 0; k < gpu::kRaySortOrderCount; ++k) {
            orders[k].permutation = (k & 2u) ? permutationAddress : 0;
            orders[k].packets = (k & 1u) ? b->packets.address() : 0;
        }
        b->orders = device(orders.size() * sizeof(gpu::RaySortTraceOrder), "raysort/trace-orders");
        b->orders.upload(orders);
        if (texels)
            b->keyTexels.emplace(ctx, m.sort, b->chunkKeys, b->chunkKeysAlt, width, "raysort/key-texels");
        if (gather) {
            b->gatherRays = RayBuffer(ctx, capacity, "raysort/gather-rays");
            b->gatherSlots = device(n * 4, "raysort/gather-slots");
            b->gatherPayload = device(n * 16, "raysort/gather-payload");
        }
        VkDeviceSize scratch =
            std::max({m.scan.scratchBytes(capacity), m.compaction.scratchBytes(capacity),
                      m.segmentedScan.scratchBytes(capacity), m.sort.scratchBytes(capacity)});
        b->scratch = device(scratch, "raysort/scratch");
        m.buffers = std::move(b);
    }
    SortBuffers& b = *m.buffers;
    if (!b.segmentValuesFilled) {
        rec.fill(b.segmentValues, 1);  // S is all ones between sorts (ray_decompress.comp restores it)
        b.segmentValuesFilled = true;
    }
    const VkDeviceAddress permutationAddress =
        !direct ? b.permutation.address()
                : (m.sort.resultInAlternate(keyBits()) ? b.chunkIdsAlt.address() : b.chunkIds.address());

    const VkDeviceAddress stateAddress = m.state.address();
    const VkDeviceAddress rayCountAddress = queue.counters->address() + VkDeviceSize{queue.countWord} * 4;
    const VkDeviceAddress chunkCountAddress = stateAddress + gpu::kRaySortWordChunks * 4;
    const VkDeviceAddress runCountAddress = stateAddress + gpu::kRaySortWordRuns * 4;
    const VkDeviceAddress packetCountAddress = stateAddress + gpu::kRaySortWordPackets * 4;
    const ElementCount rays = ElementCount::fromDevice(rayCountAddress, capacity);
    const ElementCount chunkCount = ElementCount::fromDevice(chunkCountAddress, capacity);
    const bool orderByPermutation = !gather;
    const VkDeviceSize traceOrderOffset = orderOffset(orderByPermutation, withPackets);
    const VkDeviceSize keyBytes = VkDeviceSize{capacity} * 4 * words;
    const VkDeviceSize wordBytes = VkDeviceSize{capacity} * 4;

    auto sortScope = rec.scope(queue.shadow ? "shadow_sort" : "sort");
    {
        auto scope = rec.scope("hash");
        gpu::RaySortArgsPush a{};
        a.countAddress = rayCountAddress;
        a.maxCount = capacity;
        a.argsA = stateAddress + argsOffset(gpu::kRaySortArgsRays);
        a.groupSizeA = gpu::kRaySortWorkgroupSize;
        if (!withPackets) {
            // Without packets the trace takes the sorted order in work-group-sized blocks of the queue.
            a.argsB = stateAddress + argsOffset(gpu::kRaySortArgsTrace);
            a.groupSizeB = traceWorkgroup;
            a.order = b.orders.address() + traceOrderOffset;
        }
        m.args.record(rec, a);
        rec.barrier();
        gpu::RaySortHashPush h{};
        h.sceneMin = glm::vec4(queue.sceneMin, 0.0f);
        h.sceneExtent = glm::vec4(glm::max(queue.sceneMax - queue.sceneMin, glm::vec3(0.0f)), 0.0f);
        h.countAddress = rayCountAddress;
        h.keys = direct ? b.chunkKeys.address() : b.rayKeys.address();
        h.heads = direct ? 0 : b.heads.address();
        h.values = direct ? b.chunkIds.address() : 0;
        h.maxCount = capacity;
        h.originBits = settings_.originBits;
        h.dirBits = settings_.dirBits;
        m.hash.record(rec, h, queue.rays->set(), width,
                      settings_.mode == RaySortMode::Morton ? gpu::kRaySortKeyMorton : gpu::kRaySortKeyGl,
                      m.state, argsOffset(gpu::kRaySortArgsRays));
        rec.barrier();
    }
    if (!direct) {
        auto scope = rec.scope("compress");
        m.compaction.record(rec, b.heads, DeviceSpan(), CompactElement::Index, b.chunkBase, rays,
                            chunkCountAddress, b.scratch);
        recordDispatchArgs(rec, m.args, chunkCountAddress, capacity, stateAddress, gpu::kRaySortArgsChunks);
        gpu::RaySortChunksPush c{};
        c.chunkBase = b.chunkBase.address();
        c.keys = b.rayKeys.address();
        c.chunkKeys = b.chunkKeys.address();
        c.chunkSizes = b.chunkSizes.address();
        c.chunkIds = b.chunkIds.address();
        c.heads = b.heads.address();
        c.chunkCountAddress = chunkCountAddress;
        c.rayCountAddress = rayCountAddress;
        c.maxCount = capacity;
        m.chunks.record(rec, c, width, m.state, argsOffset(gpu::kRaySortArgsChunks));
        rec.barrier();
    }
    // RadixSort opens its own "sort" scope: sort/sort.
    RadixSortBuffers sortBuffers{DeviceSpan(b.chunkKeys, 0, keyBytes), DeviceSpan(b.chunkIds, 0, wordBytes),
                                 DeviceSpan(b.chunkKeysAlt, 0, keyBytes),
                                 DeviceSpan(b.chunkIdsAlt, 0, wordBytes)};
    if (b.keyTexels) {
        sortBuffers.keyTexels = b.keyTexels->keys();
        sortBuffers.keyAltTexels = b.keyTexels->keysAlt();
        sortBuffers.scratchTexels = b.keyTexels->scratchTexels();
    }
    const RadixSortResult sorted =
        m.sort.record(rec, sortBuffers, width, keyBits(), direct ? rays : chunkCount, b.scratch);
    const ElementCount runHeadCount = direct ? rays : chunkCount;
    if (!direct) {
        auto scope = rec.scope("decompress");
        gpu::RaySortChunkOrderPush o{};
        o.sortedKeys = sorted.keys.address;
        o.sortedIds = sorted.values.address;
        o.chunkSizes = b.chunkSizes.address();
        o.chunkBase = b.chunkBase.address();
        o.sortedSizes = b.sortedSizes.address();
        o.sortedBases = b.sortedBases.address();
        o.runHeads = b.runHeads.address();
        o.countAddress = chunkCountAddress;
        o.maxCount = capacity;
        m.chunkOrder.record(rec, o, width, /* gatherChunks = */ true, m.state,
                            argsOffset(gpu::kRaySortArgsChunks));
        rec.barrier();
        m.scan.record(rec, b.sortedSizes, b.sortedSizes, chunkCount, ScanMode::Exclusive, b.scratch);
        gpu::RaySortDecompressPush d{};
        d.scanSizes = b.sortedSizes.address();
        d.sortedBases = b.sortedBases.address();
        d.segmentValues = b.segmentValues.address();
        d.heads = b.heads.address();
        d.countAddress = chunkCountAddress;
        d.maxCount = capacity;
        m.decompress.record(rec, d, /* restore = */ false, m.state, argsOffset(gpu::kRaySortArgsChunks));
        rec.barrier();
        m.segmentedScan.record(rec, b.segmentValues, b.heads, b.permutation, rays, b.scratch);
        m.decompress.record(rec, d, /* restore = */ true, m.state, argsOffset(gpu::kRaySortArgsChunks));
        rec.barrier();
    }
    if (withPackets) {
        auto scope = rec.scope("packets");
        if (direct) {
            gpu::RaySortChunkOrderPush o{};
            o.sortedKeys = sorted.keys.address;
            o.runHeads = b.runHeads.address();
            o.countAddress = rayCountAddress;
            o.maxCount = capacity;
            m.chunkOrder.record(rec, o, width, /* gatherChunks = */ false, m.state,
                                argsOffset(gpu::kRaySortArgsRays));
            rec.barrier();
            m.compaction.record(rec, b.runHeads, DeviceSpan(), CompactElement::Index, b.runStarts,
                                runHeadCount, runCountAddress, b.scratch);
        } else {
            // A run starts at its first chunk's output position, ScanChunkSize.
            m.compaction.record(rec, b.runHeads, b.sortedSizes, CompactElement::Uint32, b.runStarts,
                                runHeadCount, runCountAddress, b.scratch);
        }
        recordDispatchArgs(rec, m.args, runCountAddress, capacity, stateAddress, gpu::kRaySortArgsRuns);
        gpu::RaySortPacketsPush p{};
        p.runStarts = b.runStarts.address();
        p.packetsInRun = b.packetsInRun.address();
        p.packets = b.packets.address();
        p.runCountAddress = runCountAddress;
        p.rayCountAddress = rayCountAddress;
        p.packetCountAddress = packetCountAddress;
        p.maxCount = capacity;
        p.packetSize = packetSize;
        m.packets.record(rec, p, 0, m.state, argsOffset(gpu::kRaySortArgsRuns));
        rec.barrier();
        m.scan.record(rec, b.packetsInRun, b.packetsInRun,
                      ElementCount::fromDevice(runCountAddress, capacity), ScanMode::Exclusive, b.scratch,
                      packetCountAddress);
        gpu::RaySortArgsPush a{};
        a.countAddress = packetCountAddress;
        a.maxCount = capacity;
        a.argsA = stateAddress + argsOffset(gpu::kRaySortArgsPackets);
        a.groupSizeA = gpu::kRaySortWorkgroupSize;
        a.argsB = stateAddress + argsOffset(gpu::kRaySortArgsTrace);
        a.groupSizeB = 1;  // one work-group per packet
        a.order = b.orders.address() + traceOrderOffset;
        m.args.record(rec, a);
        rec.barrier();
        m.packets.record(rec, p, 1, m.state, argsOffset(gpu::kRaySortArgsPackets));
        rec.barrier();
    }
    if (gather) {
        auto scope = rec.scope("gather");
        gpu::RaySortGatherPush g{};
        g.permutation = permutationAddress;
        g.raysOut = b.gatherRays.buffer().address();
        g.slotsIn = queue.slots->address();
        g.slotsOut = b.gatherSlots.address();
        g.payloadIn = queue.payload ? queue.payload->address() : 0;
        g.payloadOut = queue.payload ? b.gatherPayload.address() : 0;
        g.countAddress = rayCountAddress;
        g.maxCount = capacity;
        m.gather.record(rec, g, queue.rays->set(), m.state, argsOffset(gpu::kRaySortArgsRays));
        rec.barrier();
        gpu::RaySortGatherPush back{};
        back.raysOut = queue.rays->buffer().address();
        back.slotsIn = b.gatherSlots.address();
        back.slotsOut = queue.slots->address();
        back.payloadIn = queue.payload ? b.gatherPayload.address() : 0;
        back.payloadOut = queue.payload ? queue.payload->address() : 0;
        back.countAddress = rayCountAddress;
        back.maxCount = capacity;
        m.gather.record(rec, back, b.gatherRays.set(), m.state, argsOffset(gpu::kRaySortArgsRays));
        rec.barrier();
    }
    if (direct)
        rec.copy(*queue.counters, m.state, 4, VkDeviceSize{queue.countWord} * 4, gpu::kRaySortWordChunks * 4);
    if (!withPackets) rec.fill(m.state, 0, gpu::kRaySortWordRuns * 4, 8);
    rec.barrier();
    rec.copy(m.state, m.stats, 12, 0, statOffset + 4);
    m.anyLastSort = true;
    m.lastDirect = direct;

    if (gather && !withPackets) return {};  // the queue itself is in sorted order now
    TraceOrder order;
    order.args = &m.state;
    order.argsOffset = argsOffset(gpu::kRaySortArgsTrace);
    order.order = b.orders.address() + traceOrderOffset;
    return order;
}

void RaySorter::batchFinished(const StageTimes* batchTimes) {
    Impl& m = *impl_;
    std::vector<uint32_t> words(size_t{kStatSlots} * kStatWords);
    m.stats.download(words.data(), words.size() * 4);
    using Choice = Impl::QueueState::Choice;
    for (uint32_t slot = 0; slot < kStatSlots; ++slot) {
        Impl::QueueState& q = m.queues[slot];
        if (!q.seen) continue;
        const uint32_t* w = &words[size_t{slot} * kStatWords];
        RaySortQueueReport& r = q.report;
        r.batches++;
        r.rays += w[0];
        const StageStat* trace = batchTimes ? batchTimes->find(q.traceStage) : nullptr;
        if (q.sorted) {
            r.sortedBatches++;
            r.sortedRays += w[0];
            r.chunks += w[1];
            r.packets += w[3];
            const StageStat* sortStat = batchTimes ? batchTimes->find(q.sortStage) : nullptr;
            if (trace && sortStat) {
                r.sortMs += sortStat->totalMs;
                r.sortedTraceMs += trace->totalMs;
                r.timedSortedRays += w[0];
            }
        } else if (trace) {
            r.unsortedTraceMs += trace->totalMs;
            r.timedUnsortedRays += w[0];
        }
        if (settings_.mode == RaySortMode::Auto && q.sorted && trace && w[0] > 0) {
            const StageStat* sortStat = batchTimes->find(q.sortStage);
            if (sortStat) m.sortCosts.push_back({double(w[0]), sortStat->totalMs});
        }
        if (settings_.mode == RaySortMode::Auto && q.choice == Choice::Undecided && q.sortTries > 0 &&
            q.skipTries > 0) {
            // Without both measurements (no profiler, or empty queues) the queue stays as it is.
            q.choice = sortPaid(r.sortMs, r.sortedTraceMs, double(r.timedSortedRays), r.unsortedTraceMs,
                                double(r.timedUnsortedRays))
                           ? Choice::Sort
                           : Choice::Skip;
        }
        q.seen = false;
        q.sorted = false;
    }
    if (settings_.mode == RaySortMode::Auto) planAutoTrials();
    m.retired.clear();
}

// engine/raysort/auto_sort_policy.h: after each batch, which undecided queues get a sorted trial in the next
// one, and which are kept unsorted without a trial (no sort could pay for them, or nothing was timed).
void RaySorter::planAutoTrials() {
    Impl& m = *impl_;
    using Choice = Impl::QueueState::Choice;
    Impl::QueueState* calibration = nullptr;
    double calibrationMs = 0;
    for (Impl::QueueState& q : m.queues) {
        q.trialPlanned = false;
        if (q.choice != Choice::Undecided || q.skipTries == 0 || q.sortTries > 0) continue;
        const RaySortQueueReport& r = q.report;
        if (r.timedUnsortedRays == 0 || !autoSortTrialsAmortize(m.renderBatches)) {
            q.choice = Choice::Skip;
            continue;
        }
        const double unsortedMsPerRay = r.unsortedTraceMs / double(r.timedUnsortedRays);
        const double raysPerBatch = double(r.rays) / double(std::max<uint64_t>(r.batches, 1));
        if (m.sortCosts.empty()) {
            // No sort measured yet: the queue that traced longest calibrates the bound.
            const double msPerBatch = unsortedMsPerRay * raysPerBatch;
            if (!calibration || msPerBatch > calibrationMs) calibration = &q, calibrationMs = msPerBatch;
            continue;
        }
        if (sortTrialCouldPay(m.sortCosts, raysPerBatch, unsortedMsPerRay))
            q.trialPlanned = true;
        else
            q.choice = Choice::Skip;
    }
    if (calibration) calibration->trialPlanned = true;
}

std::vector<RaySortQueueReport> RaySorter::reports() const {
    std::vector<RaySortQueueReport> out;
    using Choice = Impl::QueueState::Choice;
    for (const Impl::QueueState& q : impl_->queues) {
        if (q.report.batches == 0) continue;
        RaySortQueueReport r = q.report;
        const bool eligible = settings_.mode != RaySortMode::Off && r.bounce >= settings_.fromBounce &&
                              (r.shadow ? settings_.shadowQueue : settings_.extensionQueue);
        if (settings_.mode == RaySortMode::Auto) {
            r.decided = q.choice != Choice::Undecided;
            r.decision = eligible && q.choice == Choice::Sort;
        } else {
            r.decision = eligible;
        }
        out.push_back(r);
    }
    return out;
}

std::vector<std::pair<std::string, double>> RaySorter::counters() const {
    return raySortCounters(reports(), settings_);
}

std::string RaySorter::summary() const {
    return raySortSummary(reports(), settings_);
}

const Buffer* RaySorter::lastKeys() const {
    const Impl& m = *impl_;
    return m.anyLastSort && !m.lastDirect ? &m.buffers->rayKeys : nullptr;
}

const Buffer* RaySorter::lastPermutation() const {
    const Impl& m = *impl_;
    if (!m.anyLastSort) return nullptr;
    if (!m.lastDirect) return &m.buffers->permutation;
    return m.sort.resultInAlternate(keyBits()) ? &m.buffers->chunkIdsAlt : &m.buffers->chunkIds;
}

const Buffer* RaySorter::lastPackets() const {
    const Impl& m = *impl_;
    return m.anyLastSort ? &m.buffers->packets : nullptr;
}

const Buffer& RaySorter::state() const {
    return impl_->state;
}


uint64_t RaySorter::deviceBytes() const {
    const Impl& m = *impl_;
    uint64_t sum = m.state.sizeBytes() + m.stats.sizeBytes();
    if (!m.buffers) return sum;
    const SortBuffers& b = *m.buffers;
    for (const Buffer* x : {&b.rayKeys,      &b.heads,    &b.segmentValues, &b.chunkBase,     &b.chunkKeys,
                            &b.chunkKeysAlt, &b.chunkIds, &b.chunkIdsAlt,   &b.chunkSizes,    &b.sortedSizes,
                            &b.sortedBases,  &b.runHeads, &b.runStarts,     &b.packetsInRun,  &b.packets,
                            &b.permutation,  &b.orders,   &b.gatherSlots,   &b.gatherPayload, &b.scratch})
        if (x->valid()) sum += x->sizeBytes();
    if (b.gatherRays.capacity() > 0) sum += b.gatherRays.buffer().sizeBytes();
    if (b.keyTexels) sum += b.keyTexels->deviceBytes();
    return sum;
}

}  // namespace rt
