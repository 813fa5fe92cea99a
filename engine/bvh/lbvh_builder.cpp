#include "engine/bvh/lbvh_builder.h"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/ploc_hierarchy.h"
#include "engine/bvh/split_list_hierarchy.h"
#include "engine/passes/bounds_pass.h"
#include "engine/passes/karras_nodes_pass.h"
#include "engine/passes/lbvh_bottom_up_pass.h"
#include "engine/passes/lbvh_boxes_pass.h"
#include "engine/passes/lbvh_collapse_pass.h"
#include "engine/passes/lbvh_layout_pass.h"
#include "engine/passes/lbvh_root_pass.h"
#include "engine/passes/morton_codes_pass.h"
#include "engine/prims/prefix_scan.h"
#include "engine/prims/radix_sort.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {
namespace {

// Whether lbvh_bottom_up stores parent links: when reported, or for bvh/collapse, which climbs them.
bool writesParents(const BuildOptions& o) {
    return o.parentLinks || o.maxLeafSize > 1;
}

// A view of `buffer`, or where it holds more texels than a view may (fits false) of a one-texel
// placeholder made on first use: lbvh_bottom_up's set needs a valid view even where the pass reads by address.
TexelBufferView viewOrPlaceholder(const Context& ctx, const Buffer& buffer, bool fits, Buffer& placeholder,
                                  VkBufferUsageFlags usage, VkFormat format, VkDeviceSize texelBytes,
                                  const std::string& name) {
    if (fits) return TexelBufferView(ctx, buffer, format, texelBytes, name);
    if (placeholder.sizeBytes() == 0)
        placeholder = Buffer(ctx, texelBytes, MemoryUsage::DeviceLocal, name + "-placeholder", usage);
    return TexelBufferView(ctx, placeholder, format, texelBytes, name);
}

}  // namespace

struct LbvhBuilder::Impl {
    Impl(const Context& c, const BuildOptions& o, const LbvhBuilderTuning& t)
        : ctx(c),
          bounds(c),
          sort(c, RadixSortOptions{.digitBits = t.sortDigitBits != 0 ? t.sortDigitBits
                                                                     : defaultSortDigitBits(c, o.mortonBits),
                                   .keysFromTexels = t.sortKeysFromTexels.value_or(c.info().isCpu())}),
          fusion(t.fuseSortHistogram.value_or(c.info().isCpu())
                     ? MortonHistogramFusion{1u << sort.digitBits(), sort.subgroupsPerWorkgroup(),
                                             sort.buildsTexelPasses()}
                     : MortonHistogramFusion{}),
          morton(c, o.mortonBits, /* boxPairs = */ false, fusion) {
        if (o.builder == BuilderKind::SplitList || o.builder == BuilderKind::KarrasTopDown) {
            if (o.builder == BuilderKind::SplitList)
                splitList.emplace(c, o.mortonBits);
            else
                karrasNodes.emplace(c, o.mortonBits, t.hierarchyKeysFromTexels.value_or(c.info().isCpu()));
            layout.emplace(c);
            boxes.emplace(c, o.mortonBits);
        } else if (o.builder == BuilderKind::Ploc) {
            root.emplace(c, o.mortonBits);
            ploc.emplace(c, o.mortonBits);
        } else {
            root.emplace(c, o.mortonBits);
            bottomUp.emplace(c, LbvhBottomUpConfig{.mortonBits = o.mortonBits,
                                                   .collapse = o.maxLeafSize > 1,
                                                   .parentLinks = writesParents(o)});
        }
        if (o.maxLeafSize > 1) {
            scan.emplace(c);
            collapse.emplace(c);
        }
    }

    const Context& ctx;
    BoundsPass bounds;
    RadixSort sort;
    MortonHistogramFusion fusion;  // bvh/morton counts the sort's first digits (LbvhBuilderTuning)
    MortonCodesPass morton;
    // --bvh karras: Apetrei's bottom-up pass builds hierarchy, layout and boxes at once.
    std::optional<LbvhRootPass> root;
    std::optional<LbvhBottomUpPass> bottomUp;
    // --bvh split-list and karras-top-down: their hierarchy, then the renumbering and the boxes as separate
    // passes.
    std::optional<SplitListHierarchy> splitList;
    std::optional<KarrasNodesPass> karrasNodes;
    std::optional<LbvhLayoutPass> layout;
    std::optional<LbvhBoxesPass> boxes;
    // --bvh ploc: the clustering writes hierarchy, layout and boxes at once (lbvh_root does n < 2).
    std::optional<PlocHierarchy> ploc;
    std::optional<PrefixScan> scan;  // --max-leaf-size > 1 only
    std::optional<LbvhCollapsePass> collapse;

    uint32_t capacity = 0;
    bool reserved = false;
    uint32_t triangleCount = 0;  // of the last recorded build
    Buffer header;
    Buffer keys, primIds, keysAlt, primIdsAlt, sortScratch;
    Buffer buildNodes, leafParents, visitCounts;
    Buffer nodes, parents;
    // --max-leaf-size > 1: the full tree that bvh/collapse reduces into nodes/parents.
    Buffer treeNodes, treeParents, ranges, keep, newIds, scanScratch;
    BindingSet slotSet;  // karras: the tree's node array as lbvh_bottom_up's storage-buffer binding
    BindingSet keySet;   // karras-top-down: the sorted keys' texels for karras_nodes
    std::optional<RadixKeyTexels> keyTexels;  // bvh/keys and bvh/keys-alt as texels, for bvh/sort
    TexelBufferView sortedKeysView;           // karras (-top-down): bvh/keys as RG32UI texels
    Buffer placeholderKeys;                   // what sortedKeysView views when bvh/keys is too long for it
    TexelBufferView visitTexels;              // karras: bvh/visit-counts as R32UI storage texels
    Buffer placeholderVisits;                 // what visitTexels views when the pass exchanges by address
    TexelBufferView nodeTexels;               // karras: the tree's node array as RGBA32UI storage texels
    Buffer placeholderNodes;                  // what nodeTexels views when the array is too long for it

    std::vector<Buffer*> all() {
        return {&header,      &keys,        &primIds,     &keysAlt, &primIdsAlt, &sortScratch,
                &buildNodes,  &leafParents, &visitCounts, &nodes,   &parents,    &treeNodes,
                &treeParents, &ranges,      &keep,        &newIds,  &scanScratch};
    }
};

uint32_t defaultSortDigitBits(const Context& ctx, uint32_t mortonBits) {
    return ctx.info().isCpu() && mortonBits == 30 ? 10u : 8u;
}

LbvhBuilder::LbvhBuilder(const Context& ctx, const BuildOptions& options, const LbvhBuilderTuning& tuning)
    : options_(options), tuning_(tuning) {
    validate(options_);
    if (tuning_.hierarchyRowsPerSubgroup > 2)
        throw std::invalid_argument("LbvhBuilderTuning::hierarchyRowsPerSubgroup must be 0, 1 or 2, not " +
                                    std::to_string(tuning_.hierarchyRowsPerSubgroup));
    impl_ = std::make_unique<Impl>(ctx, options_, tuning_);
}

LbvhBuilder::~LbvhBuilder() = default;

void LbvhBuilder::reserve(uint32_t triangleCount) {
    Impl& m = *impl_;
    if (m.reserved && triangleCount <= m.capacity) return;
    if (triangleCount > (1u << 30))
        throw std::invalid_argument("the GPU LBVH build supports up to 2^30 triangles, not " +
                                    std::to_string(triangleCount));
    const uint64_t n = std::max(triangleCount, 1u);
    const uint64_t inner = std::max<uint64_t>(n - 1, 1);
    const uint64_t keyBytes = 8;  // 30-bit codes share their word with the triangle id
    const bool sortIds = options_.mortonBits == 63;  // 30-bit keys carry their ids
    // What the device can still give (on lavapipe the host's available memory, not its heap's size).
    const MemoryBudget budget = deviceMemoryBudget(m.ctx.info());
    // The builders that emit the intermediate tree (bvh_build.h) for bvh/layout and bvh/boxes.
    const bool intermediateTree = m.layout.has_value();
    const bool karras = options_.builder == BuilderKind::Karras;
    // karras: the visit words as 32-bit texels with two far ends beside each (lbvh_bottom_up.comp), where
    // the device's choice or the tuning asks for it and a view may hold them.
    const bool cpu = m.ctx.info().isCpu();
    const bool visitsAsTexels = karras && inner * 3 <= m.ctx.info().maxTexelBufferElements &&
                                tuning_.hierarchyVisitsAsTexels.value_or(cpu);
    const uint64_t visitBytes = karras ? (visitsAsTexels ? 12 : 8) : 4;
    // Per triangle: keys twice, ids (twice when they are the sort's values), (intermediate tree) leaf parents;
    // per inner node: (intermediate tree) build node and visit count or (karras) visit word(s), node, parent.
    uint64_t need = 48 + n * (2 * keyBytes + (sortIds ? 8 : 4) + (intermediateTree ? 4 : 0)) +
                    inner * ((intermediateTree ? 24 : 0) + (m.ploc ? 0 : visitBytes) + 64 + 4) +
                    (options_.maxLeafSize > 1 ? inner * (64 + 4 + 8 + 4 + 4) : 0) +
                    m.sort.scratchBytes(static_cast<uint32_t>(n)) +
                    (m.sort.buildsTexelPasses() ? m.sort.scratchTexels(static_cast<uint32_t>(n)) * 4 : 0);
    if (m.splitList) need += m.splitList->requiredBytes(static_cast<uint32_t>(n), m.sort);
    if (m.ploc) need += m.ploc->requiredBytes(static_cast<uint32_t>(n));
    if (budget.bytes > 0 && need > budget.bytes)
        throw std::runtime_error(
            "the " + toString(options_.builder) + " BVH build of " + std::to_string(n) + " triangles with " +
            std::to_string(options_.mortonBits) + "-bit codes needs " + std::to_string(need >> 20) +
            " MiB of device memory; the device has " + std::to_string(budget.bytes >> 20) + " MiB (" +
            budget.source + ")");
    // Release the old set first so that growing never holds two sets at once.
    m.keyTexels.reset();
    m.slotSet = BindingSet();
    m.keySet = BindingSet();
    m.sortedKeysView = TexelBufferView();
    m.nodeTexels = TexelBufferView();
    m.visitTexels = TexelBufferView();
    for (Buffer* b : m.all()) *b = Buffer();
    const Context& ctx = m.ctx;
    const auto local = MemoryUsage::DeviceLocal;
    // Uniform usage: lbvh_bottom_up reads rootSplit through a uniform-buffer binding.
    m.header =
        Buffer(ctx, sizeof(gpu::BvhBuildHeader), local, "bvh/header", VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    const bool keysFit = RadixKeyTexels::fits(ctx, m.sort, static_cast<uint32_t>(n));
    const bool keyTexels = m.sort.buildsTexelPasses() && keysFit;
    const VkBufferUsageFlags keyUsage =
        keyTexels || karras || m.karrasNodes ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT : 0;
    m.keys = Buffer(ctx, n * keyBytes, local, "bvh/keys", keyUsage);
    m.primIds = Buffer(ctx, n * 4, local, "bvh/prim-ids");
    m.keysAlt = Buffer(ctx, n * keyBytes, local, "bvh/keys-alt", keyUsage);
    if (keyTexels) m.keyTexels.emplace(ctx, m.sort, m.keys, m.keysAlt, KeyWidth::Bits64, "bvh/key-texels");
    // Per-lane counting in bvh/morton needs the key texels' scratch; keys too many for a texel view (above
    // maxTexelBufferElements) leave the first histogram to the sort.
    if (m.fusion.perLaneCounters && !keyTexels) {
        m.fusion = MortonHistogramFusion{};
        m.morton = MortonCodesPass(ctx, options_.mortonBits, m.morton.boxPairs(), m.fusion);
    }
    if (sortIds) m.primIdsAlt = Buffer(ctx, n * 4, local, "bvh/prim-ids-alt");
    m.sortScratch = Buffer(ctx, std::max<uint64_t>(m.sort.scratchBytes(static_cast<uint32_t>(n)), 16), local,
                           "bvh/sort-scratch");
    if (intermediateTree) {
        m.buildNodes = Buffer(ctx, inner * sizeof(gpu::BvhBuildNode), local, "bvh/build-nodes");
        m.leafParents = Buffer(ctx, n * 4, local, "bvh/leaf-parents");
    }
    // karras: visit words (lbvh_bottom_up.comp), storage texel usage for visitsAsTexels; split list:
    // 32-bit visit counts (lbvh_boxes.comp).
    if (!m.ploc)
        m.visitCounts = Buffer(ctx, inner * visitBytes, local, "bvh/visit-counts",
                               visitsAsTexels ? VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT : 0);
    // Texel usage: traversal views these nodes in place (engine/trace/trace_geometry.h).
    // Storage texel usage (karras): lbvh_bottom_up may read sibling slots through imageLoad.
    const VkBufferUsageFlags nodeUsage = karras ? VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT : 0;
    m.nodes = Buffer(ctx, inner * sizeof(gpu::BvhNode), local, "bvh/nodes",
                     VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | nodeUsage);
    m.parents = Buffer(ctx, inner * 4, local, "bvh/parents");
    if (options_.maxLeafSize > 1) {
        m.treeNodes = Buffer(ctx, inner * sizeof(gpu::BvhNode), local, "bvh/collapse/tree-nodes", nodeUsage);
        m.treeParents = Buffer(ctx, inner * 4, local, "bvh/collapse/tree-parents");
        m.ranges = Buffer(ctx, inner * 8, local, "bvh/collapse/ranges");
        m.keep = Buffer(ctx, inner * 4, local, "bvh/collapse/keep");
        m.newIds = Buffer(ctx, inner * 4, local, "bvh/collapse/new-ids");
        m.scanScratch =
            Buffer(ctx, std::max<uint64_t>(m.scan->scratchBytes(static_cast<uint32_t>(inner)), 16), local,
                   "bvh/collapse/scan-scratch");
    }
    if (m.splitList) m.splitList->reserve(static_cast<uint32_t>(n), m.sort);
    // Both karras passes read the sorted codes through this view (or, too many for it, by address with a
    // placeholder bound).
    if (m.karrasNodes || m.bottomUp)
        m.sortedKeysView = viewOrPlaceholder(ctx, m.keys, keysFit, m.placeholderKeys,
                                             VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, VK_FORMAT_R32G32_UINT, 8,
                                             "bvh/keys-view");
    if (m.karrasNodes) {
        const bool keysFromTexels = keysFit && tuning_.hierarchyKeysFromTexels.value_or(cpu);
        if (keysFromTexels != m.karrasNodes->keysFromTexels())
            m.karrasNodes.emplace(ctx, options_.mortonBits, keysFromTexels);
        m.keySet = m.karrasNodes->makeKeySet(ctx, m.sortedKeysView);
    }
    if (m.ploc) m.ploc->reserve(static_cast<uint32_t>(n));
    if (m.bottomUp) {
        const Buffer& tree = options_.maxLeafSize > 1 ? m.treeNodes : m.nodes;
        // One storage-buffer binding where the nodes fit it, two where they fit two (splitSlots), else
        // the device address (LbvhBuilderTuning forces the address or a small split in tests).
        const uint64_t slots = tree.sizeBytes() / 32;
        const uint32_t perBinding = tuning_.slotsPerBinding != 0 ? tuning_.slotsPerBinding / 8 * 8
                                                                 : LbvhBottomUpPass::maxSlotsPerBinding(ctx);
        const bool throughBinding = !tuning_.nodesByAddress && slots <= 2 * uint64_t{perBinding};
        const uint32_t splitSlots = throughBinding && slots > perBinding ? perBinding : 0;
        const bool keysFromTexels = keysFit && tuning_.hierarchyKeysFromTexels.value_or(cpu);
        const bool nodesFit = tree.sizeBytes() / 16 <= ctx.info().maxTexelBufferElements;
        const bool siblingsFromTexels = nodesFit && tuning_.hierarchySiblingsFromTexels.value_or(cpu);
        const uint32_t rows = tuning_.hierarchyRowsPerSubgroup != 0 ? tuning_.hierarchyRowsPerSubgroup
                              : cpu                                 ? 2u
                                                                    : 1u;
        LbvhBottomUpConfig config = m.bottomUp->config();
        config.slotsThroughBinding = throughBinding;
        config.splitSlots = splitSlots;
        config.keysFromTexels = keysFromTexels;
        config.siblingsFromTexels = siblingsFromTexels;
        config.rowsPerSubgroup = rows;
        config.visitsAsTexels = visitsAsTexels;
        if (config != m.bottomUp->config()) m.bottomUp.emplace(ctx, config);
        m.nodeTexels = viewOrPlaceholder(ctx, tree, nodesFit, m.placeholderNodes,
                                         VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT, VK_FORMAT_R32G32B32A32_UINT, 16,
                                         "bvh/node-texels");
        m.visitTexels = viewOrPlaceholder(ctx, m.visitCounts, visitsAsTexels, m.placeholderVisits,
                                          VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT, VK_FORMAT_R32_UINT, 4,
                                          "bvh/visit-texels");
        m.slotSet =
            m.bottomUp->makeSlotSet(ctx, tree, m.sortedKeysView, m.header, m.nodeTexels, m.visitTexels);
    }
    m.capacity = static_cast<uint32_t>(n);
    m.reserved = true;
}

void LbvhBuilder::matchGeometry(const GpuSceneGeometry& geometry) {
    Impl& m = *impl_;
    // Box-pair geometry gets the pipelines that skip its triangle texels (made on first use).
    if (m.morton.boxPairs() != geometry.boxPairs)
        m.morton = MortonCodesPass(m.ctx, options_.mortonBits, geometry.boxPairs, m.fusion);
    if (m.bottomUp && m.bottomUp->config().boxPairs != geometry.boxPairs) {
        LbvhBottomUpConfig config = m.bottomUp->config();
        config.boxPairs = geometry.boxPairs;
        m.bottomUp.emplace(m.ctx, config);
    }
}

void LbvhBuilder::record(CommandRecorder& rec, const GpuSceneGeometry& geometry) {
    const uint32_t n = geometry.triangleCount;
    reserve(n);
    matchGeometry(geometry);
    Impl& m = *impl_;
    m.triangleCount = n;
    const VkDescriptorSet texels = geometry.texels.set();
    auto bvhScope = rec.scope("bvh");
    {
        auto scope = rec.scope("bounds");
        // Identity elements of the ordered-key min/max reduction (lib/aabb.glsl).
        rec.fill(m.header, 0xFFFFFFFFu, offsetof(gpu::BvhBuildHeader, sceneMinKey), 16);
        rec.fill(m.header, 0u, offsetof(gpu::BvhBuildHeader, sceneMaxKey), 32);  // and the root fields
        rec.barrier();
        m.bounds.record(rec, geometry, m.header.address());
        rec.barrier();
    }
    // The sort ends in bvh/keys (and bvh/prim-ids): with an odd number of passes the codes start in the
    // alternates.
    const bool oddPasses = m.sort.resultInAlternate(options_.mortonBits);
    Buffer& codes = oddPasses ? m.keysAlt : m.keys;
    Buffer& codeIds = oddPasses && options_.mortonBits == 63 ? m.primIdsAlt : m.primIds;
    // With a fusion bvh/morton also counts the sort's first digits, in the sort's own chunks (per lane, in
    // the key texels' scratch, where the sort reads its keys from texels).
    const bool fused = m.fusion.buckets != 0 && n > 0;
    {
        auto scope = rec.scope("morton");
        gpu::BvhMortonPush push{
            m.header.address(),
            codes.address(),
            codeIds.address(),
            n,
            options_.centroid == CentroidKind::BBox ? gpu::kBvhCentroidBBox : gpu::kBvhCentroidBarycenter,
            options_.lattice == MortonLattice::Cube ? 1u : 0u,
            0};
        if (fused) {
            push.histogram = RadixSort::histogram(DeviceSpan(m.sortScratch)).address;
            push.chunkRows = m.sort.chunkSizeFor(ElementCount::fromHost(n)) / m.ctx.subgroupSize();
        }
        m.morton.record(rec, push, texels, m.keyTexels ? m.keyTexels->keys() : VK_NULL_HANDLE);
        rec.barrier();
    }
    // RadixSort opens its own "sort" scope, so the stage reads bvh/sort. The codes' bits above mortonBits
    // are 0 and need no pass: 30-bit codes are sorted keys only (the ids ride in the high words), 63-bit
    // ones with the ids as values.
    Buffer& codesAlt = oddPasses ? m.keys : m.keysAlt;
    RadixSortBuffers buffers{DeviceSpan(codes), DeviceSpan(), DeviceSpan(codesAlt), DeviceSpan()};
    if (m.keyTexels) {
        buffers.keyTexels = oddPasses ? m.keyTexels->keysAlt() : m.keyTexels->keys();
        buffers.keyAltTexels = oddPasses ? m.keyTexels->keys() : m.keyTexels->keysAlt();
        buffers.scratchTexels = m.keyTexels->scratchTexels();
    }
    if (options_.mortonBits == 63) {
        buffers.values = DeviceSpan(codeIds);
        buffers.valuesAlt = DeviceSpan(oddPasses ? m.primIds : m.primIdsAlt);
    }
    RadixSortResult sorted = m.sort.record(rec, buffers, KeyWidth::Bits64, options_.mortonBits,
                                           ElementCount::fromHost(n), DeviceSpan(m.sortScratch), fused);
    if (sorted.keys.address != m.keys.address())
        throw std::logic_error("LbvhBuilder expects the sorted codes back in bvh/keys");
    recordTree(rec, texels, n);
}

void LbvhBuilder::recordFromSortedCodes(CommandRecorder& rec, const GpuSceneGeometry& geometry,
                                        uint32_t triangleCount) {
    Impl& m = *impl_;
    if (!m.reserved || triangleCount > m.capacity)
        throw std::logic_error("LbvhBuilder::recordFromSortedCodes: reserve() the triangle count first");
    if (geometry.triangleCount < triangleCount)
        throw std::logic_error("LbvhBuilder::recordFromSortedCodes: the geometry has fewer triangles");
    m.triangleCount = triangleCount;
    matchGeometry(geometry);
    auto bvhScope = rec.scope("bvh");
    recordTree(rec, geometry.texels.set(), triangleCount);
}

void LbvhBuilder::recordTree(CommandRecorder& rec, VkDescriptorSet texels, uint32_t n) {
    Impl& m = *impl_;
    const bool collapse = options_.maxLeafSize > 1 && n >= 2;
    // With --max-leaf-size > 1, the tree is built into treeNodes/treeParents and bvh/collapse writes the
    // result.
    const Buffer& treeNodes = collapse ? m.treeNodes : m.nodes;
    const Buffer& treeParents = collapse ? m.treeParents : m.parents;
    // The node count when nothing is collapsed (bvh/collapse's scan overwrites it otherwise).
    auto fillNodeCount = [&] {
        rec.fill(m.header, std::max(n, 2u) - 1, offsetof(gpu::BvhBuildHeader, nodeCount), 4);
    };
    if (m.ploc) {
        // PLOC writes hierarchy, layout ids, parents and boxes as it merges, all timed as bvh/hierarchy.
        {
            auto scope = rec.scope("hierarchy");
            fillNodeCount();
            m.root->record(rec,
                           gpu::BvhRootPush{m.keys.address(), m.primIds.address(), m.nodes.address(),
                                            m.parents.address(), m.header.address(), n, 0},
                           texels);
            rec.barrier();
            if (n >= 2)
                m.ploc->record(rec, m.keys.address(), m.primIds.address(), n, m.nodes.address(),
                               m.parents.address(), m.header.address(), texels);
        }
        { auto scope = rec.scope("layout"); }
        { auto scope = rec.scope("boxes"); }
    } else if (m.bottomUp) {
        // Karras's radix tree by Apetrei's bottom-up pass: hierarchy, layout ids, parents and boxes in one
        // dispatch, all timed as bvh/hierarchy; bvh/layout and bvh/boxes stay (empty) so that every build
        // reports the same six stages.
        {
            auto scope = rec.scope("hierarchy");
            // Only the exchanged words need zeros: the far ends beside texel visit words are written before
            // they are read.
            if (n >= 2)
                rec.fill(m.visitCounts, 0u, 0,
                         uint64_t(n - 1) * (m.bottomUp->config().visitsAsTexels ? 4 : 8));
            fillNodeCount();
            m.root->record(rec,
                           gpu::BvhRootPush{m.keys.address(), m.primIds.address(), m.nodes.address(),
                                            treeParents.address(), m.header.address(), n, 0},
                           texels);
            rec.barrier();
            if (n >= 2) {
                m.bottomUp->record(
                    rec,
                    gpu::BvhBottomUpPush{m.keys.address(), m.primIds.address(), treeNodes.address(),
                                         treeParents.address(), m.visitCounts.address(), m.header.address(),
                                         collapse ? m.ranges.address() : 0, collapse ? m.keep.address() : 0,
                                         n, options_.maxLeafSize},
                    texels, m.slotSet.set());
                rec.barrier();
            }
        }
        { auto scope = rec.scope("layout"); }
        { auto scope = rec.scope("boxes"); }
    } else {
        {
            auto scope = rec.scope("hierarchy");
            if (n >= 2) {
                if (m.splitList) {
                    m.splitList->record(rec, m.sort, m.keys.address(), n, m.buildNodes.address(),
                                        m.header.address());
                } else {
                    auto nodesScope = rec.scope("nodes");
                    m.karrasNodes->record(rec,
                                          gpu::BvhKarrasNodesPush{m.keys.address(), m.buildNodes.address(),
                                                                  m.header.address(), n, 0},
                                          m.keySet.set());
                    rec.barrier();
                }
            }
        }
        {
            // The traversal layout's node ids and parent links.
            auto scope = rec.scope("layout");
            m.layout->record(
                rec,
                gpu::BvhLayoutPush{m.buildNodes.address(), m.header.address(), m.primIds.address(),
                                   m.nodes.address(), treeParents.address(), m.leafParents.address(),
                                   collapse ? m.ranges.address() : 0, collapse ? m.keep.address() : 0, n,
                                   collapse ? options_.maxLeafSize : 1},
                texels);
            if (n >= 2) rec.fill(m.visitCounts, 0u, 0, uint64_t(n - 1) * 4);
            fillNodeCount();
            rec.barrier();
        }
        {
            auto scope = rec.scope("boxes");
            if (n >= 2) {
                m.boxes->record(
                    rec,
                    gpu::BvhBoxesPush{m.keys.address(), m.primIds.address(), treeParents.address(),
                                      m.leafParents.address(), treeNodes.address(), m.visitCounts.address(),
                                      m.header.address(), n, 0},
                    texels);
                rec.barrier();
            }
        }
    }
    if (collapse) {
        auto scope = rec.scope("collapse");
        const uint32_t inner = n - 1;
        m.scan->record(rec, DeviceSpan(m.keep), DeviceSpan(m.newIds), ElementCount::fromHost(inner),
                       ScanMode::Exclusive, DeviceSpan(m.scanScratch),
                       m.header.address() + offsetof(gpu::BvhBuildHeader, nodeCount));
        m.collapse->record(rec, gpu::BvhCollapsePush{m.treeNodes.address(), m.treeParents.address(),
                                                     m.ranges.address(), m.keep.address(), m.newIds.address(),
                                                     m.nodes.address(), m.parents.address(), n, 0});
        rec.barrier();
    }
}

Bvh LbvhBuilder::bvh() const {
    const Impl& m = *impl_;
    Bvh b;
    if (!m.reserved) return b;
    b.nodes = m.nodes.address();
    b.nodeBuffer = &m.nodes;
    b.nodeCountAddress = m.header.address() + offsetof(gpu::BvhBuildHeader, nodeCount);
    b.primIndices = m.primIds.address();
    b.parents = options_.parentLinks ? m.parents.address() : 0;
    b.triangleCount = m.triangleCount;
    b.nodeCount = std::max(m.triangleCount, 2u) - 1;
    b.maxDepth = std::min(b.nodeCount, m.ploc ? PlocHierarchy::depthBound(b.triangleCount) : options_.mortonBits + 32);
    return b;
}

BvhHost LbvhBuilder::download() const {
    const Impl& m = *impl_;
    if (!m.reserved) throw std::logic_error("LbvhBuilder::download before any build");
    Bvh b = bvh();
    uint32_t nodeCount = 0;
    m.header.download(&nodeCount, 4, offsetof(gpu::BvhBuildHeader, nodeCount));
    if (nodeCount == 0 || nodeCount > b.nodeCount)
        throw std::logic_error("LbvhBuilder::download: the build reported " + std::to_string(nodeCount) +
                               " nodes");
    BvhHost host;
    host.nodes = m.nodes.download<gpu::BvhNode>(nodeCount);
    if (options_.parentLinks) host.parents = m.parents.download<uint32_t>(nodeCount);
    host.primIndices = m.primIds.download<uint32_t>(b.triangleCount);
    return host;
}

uint64_t LbvhBuilder::deviceBytes() const {
    const Impl& m = *impl_;
    if (!m.reserved) return 0;
    uint64_t sum = 0;
    for (const Buffer* b : impl_->all()) sum += b->sizeBytes();
    if (m.splitList) sum += m.splitList->deviceBytes();
    if (m.ploc) sum += m.ploc->deviceBytes();
    if (m.keyTexels) sum += m.keyTexels->deviceBytes();
    return sum;
}

uint64_t LbvhBuilder::bvhBytes() const {
    Bvh b = bvh();
    return uint64_t(b.nodeCount) * sizeof(gpu::BvhNode) + uint64_t(b.triangleCount) * 4;
}

Buffer& LbvhBuilder::sortedKeys() const {
    return impl_->keys;
}
Buffer& LbvhBuilder::sortedPrimIds() const {
    return impl_->primIds;
}
Buffer& LbvhBuilder::header() const {
    return impl_->header;
}

}  // namespace rt
