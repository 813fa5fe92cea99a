#include "engine/bvh/cpu_sah_builder.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace rt {
namespace {

class SahBuilder {
public:
    SahBuilder(std::span<const Aabb> boxes, const SahBuildOptions& options)
        : boxes_(boxes), options_(options) {
        centres_.resize(boxes.size());
        for (size_t i = 0; i < boxes.size(); ++i) centres_[i] = (boxes[i].lo + boxes[i].hi) * 0.5f;
        refs_.resize(boxes.size());
        std::iota(refs_.begin(), refs_.end(), 0u);
        bins_.resize(options.binCount);
        rightArea_.resize(options.binCount);
    }

    BvhHost build() {
        bvh_.nodes.reserve(boxes_.size());
        bvh_.parents.reserve(boxes_.size());
        build(0, static_cast<uint32_t>(boxes_.size()), gpu::kBvhInvalidIndex);
        bvh_.primIndices = refs_;
        return std::move(bvh_);
    }

private:
    struct Bin {
        Aabb box;
        uint32_t count = 0;
    };

    // Builds refs_[first, end) and returns it as a child of `parent` (id | kBvhParentRightBit on the right).
    BvhChild build(uint32_t first, uint32_t end, uint32_t parent) {
        uint32_t count = end - first;
        Aabb box, centreBox;
        for (uint32_t i = first; i < end; ++i) {
            box.grow(boxes_[refs_[i]]);
            centreBox.grow(centres_[refs_[i]]);
        }
        if (count <= 1 && parent != gpu::kBvhInvalidIndex) return BvhChild{box, first, count};

        // The root is always an inner node (bvh_node.h has no leaf roots).
        uint32_t mid =
            findSplit(first, end, box, centreBox, /* allowLeaf = */ parent != gpu::kBvhInvalidIndex);
        if (mid == end) return BvhChild{box, first, count};  // a leaf is cheaper than any split

        uint32_t id = static_cast<uint32_t>(bvh_.nodes.size());
        bvh_.nodes.emplace_back();
        bvh_.parents.push_back(parent);
        BvhChild left = build(first, mid, id);
        BvhChild right = build(mid, end, id | gpu::kBvhParentRightBit);
        setBvhChild(bvh_.nodes[id], 0, left);
        setBvhChild(bvh_.nodes[id], 1, right);
        return BvhChild{box, id, 0};
    }

    // Partitions refs_[first, end) and returns the first index of the right half, or `end` for a leaf.
    uint32_t findSplit(uint32_t first, uint32_t end, const Aabb& box, const Aabb& centreBox, bool allowLeaf) {
        const uint32_t count = end - first;
        const uint32_t binCount = options_.binCount;
        double bestCost = std::numeric_limits<double>::infinity();
        int bestAxis = -1;
        uint32_t bestBin = 0;
        for (int axis = 0; axis < 3; ++axis) {
            float lo = centreBox.lo[axis];
            float extent = centreBox.hi[axis] - lo;
            if (!(extent > 0.0f)) continue;
            float scale = static_cast<float>(binCount) / extent;
            std::fill(bins_.begin(), bins_.end(), Bin{});
            for (uint32_t i = first; i < end; ++i) {
                uint32_t b = binOf(centres_[refs_[i]][axis], lo, scale);
                bins_[b].box.grow(boxes_[refs_[i]]);
                ++bins_[b].count;
            }
            Aabb right;
            for (uint32_t b = binCount - 1; b > 0; --b) {
                right.grow(bins_[b].box);
                rightArea_[b] = right.area();
            }
            Aabb left;
            uint32_t leftCount = 0;
            for (uint32_t b = 0; b + 1 < binCount; ++b) {
                left.grow(bins_[b].box);
                leftCount += bins_[b].count;
                if (leftCount == 0 || leftCount == count) continue;
                double cost = static_cast<double>(left.area()) * leftCount +
                              static_cast<double>(rightArea_[b + 1]) * (count - leftCount);
                if (cost < bestCost) {
                    bestCost = cost;
                    bestAxis = axis;
                    bestBin = b;
                }
            }
        }
        const SahConstants& k = options_.constants;
        if (allowLeaf && count <= options_.maxLeafSize) {
            double leafCost = k.intersection * count * box.area();
            double splitCost = k.traversal * box.area() + k.intersection * bestCost;
            if (bestAxis < 0 || leafCost <= splitCost) return end;
        }
        if (bestAxis < 0) return first + count / 2;  // all centres coincide: the median by index
        float lo = centreBox.lo[bestAxis];
        float scale = static_cast<float>(binCount) / (centreBox.hi[bestAxis] - lo);
        auto middle = std::partition(refs_.begin() + first, refs_.begin() + end, [&](uint32_t r) {
            return binOf(centres_[r][bestAxis], lo, scale) <= bestBin;
        });
        return static_cast<uint32_t>(middle - refs_.begin());
    }

    uint32_t binOf(float c, float lo, float scale) const {
        float b = (c - lo) * scale;
        return std::min(options_.binCount - 1, static_cast<uint32_t>(std::max(b, 0.0f)));
    }

    std::span<const Aabb> boxes_;
    SahBuildOptions options_;
    std::vector<glm::vec3> centres_;
    std::vector<uint32_t> refs_;
    std::vector<Bin> bins_;
    std::vector<float> rightArea_;
    BvhHost bvh_;
};

}  // namespace

BvhHost buildBinnedSahCpu(std::span<const Aabb> primBoxes, const SahBuildOptions& options) {
    if (options.binCount < 2) throw std::invalid_argument("binned SAH needs at least 2 bins");
    if (options.maxLeafSize < 1) throw std::invalid_argument("binned SAH needs maxLeafSize >= 1");
    if (primBoxes.size() < 2) return makeTrivialBvh(primBoxes);
    return SahBuilder(primBoxes, options).build();
}

}  // namespace rt
