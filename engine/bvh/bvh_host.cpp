#include "engine/bvh/bvh_host.h"

#include <algorithm>
#include <bit>
#include <sstream>

namespace rt {
namespace {

glm::vec3 xyz(const glm::vec4& v) {
    return {v.x, v.y, v.z};
}

std::string boxText(const Aabb& b) {
    std::ostringstream s;
    s << "[(" << b.lo.x << ", " << b.lo.y << ", " << b.lo.z << "), (" << b.hi.x << ", " << b.hi.y << ", "
      << b.hi.z << ")]";
    return s.str();
}

}  // namespace

BvhChild bvhChild(const gpu::BvhNode& node, int side) {
    const glm::vec4& lo = side == 0 ? node.leftMin : node.rightMin;
    const glm::vec4& hi = side == 0 ? node.leftMax : node.rightMax;
    BvhChild c;
    c.box.lo = xyz(lo);
    c.box.hi = xyz(hi);
    c.index = std::bit_cast<uint32_t>(lo.w);
    c.count = std::bit_cast<uint32_t>(hi.w);
    return c;
}

void setBvhChild(gpu::BvhNode& node, int side, const BvhChild& child) {
    glm::vec4 lo(child.box.lo, std::bit_cast<float>(child.index));
    glm::vec4 hi(child.box.hi, std::bit_cast<float>(child.count));
    (side == 0 ? node.leftMin : node.rightMin) = lo;
    (side == 0 ? node.leftMax : node.rightMax) = hi;
}

Aabb BvhHost::rootBox() const {
    Aabb box;
    if (nodes.empty()) return box;
    for (int side = 0; side < 2; ++side) {
        BvhChild c = bvhChild(nodes[gpu::kBvhRootIndex], side);
        if (!c.isEmpty()) box.grow(c.box);
    }
    return box;
}

BvhHost makeTrivialBvh(std::span<const Aabb> primBoxes) {
    BvhHost bvh;
    bvh.nodes.resize(1);
    BvhChild empty;
    setBvhChild(bvh.nodes[0], 0, empty);
    setBvhChild(bvh.nodes[0], 1, empty);
    if (primBoxes.size() == 1) {
        setBvhChild(bvh.nodes[0], 0, BvhChild{primBoxes[0], 0, 1});
        bvh.primIndices = {0};
    }
    bvh.parents = {gpu::kBvhInvalidIndex};
    return bvh;
}

BvhHost collapseLeaves(const BvhHost& bvh, uint32_t maxLeafSize) {
    const size_t nodeCount = bvh.nodes.size();
    if (maxLeafSize <= 1 || nodeCount == 0) return bvh;
    // Each node's range of primIndices slots: children are visited after their parents in a depth-first
    // walk, so a post-order over the recorded order fills them bottom-up.
    std::vector<uint32_t> first(nodeCount, UINT32_MAX), count(nodeCount, 0), order;
    std::vector<uint32_t> stack = {gpu::kBvhRootIndex};
    while (!stack.empty()) {
        uint32_t i = stack.back();
        stack.pop_back();
        order.push_back(i);
        for (int side = 0; side < 2; ++side) {
            BvhChild c = bvhChild(bvh.nodes[i], side);
            if (!c.isEmpty() && !c.isLeaf()) stack.push_back(c.index);
        }
    }
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        for (int side = 0; side < 2; ++side) {
            BvhChild c = bvhChild(bvh.nodes[*it], side);
            if (c.isEmpty()) continue;
            uint32_t f = c.isLeaf() ? c.index : first[c.index];
            uint32_t k = c.isLeaf() ? c.count : count[c.index];
            first[*it] = std::min(first[*it], f);
            count[*it] += k;
        }
    }
    std::vector<uint32_t> newId(nodeCount, gpu::kBvhInvalidIndex);
    BvhHost out;
    out.primIndices = bvh.primIndices;
    for (uint32_t i = 0; i < nodeCount; ++i) {
        if (i != gpu::kBvhRootIndex && count[i] <= maxLeafSize) continue;
        newId[i] = static_cast<uint32_t>(out.nodes.size());
        out.nodes.push_back(bvh.nodes[i]);
    }
    for (gpu::BvhNode& node : out.nodes) {
        for (int side = 0; side < 2; ++side) {
            BvhChild c = bvhChild(node, side);
            if (c.isEmpty() || c.isLeaf()) continue;
            if (newId[c.index] != gpu::kBvhInvalidIndex) {
                c.index = newId[c.index];
            } else {
                c = BvhChild{c.box, first[c.index], count[c.index]};
            }
            setBvhChild(node, side, c);
        }
    }
    if (!bvh.parents.empty()) {
        out.parents.resize(out.nodes.size());
        for (uint32_t i = 0; i < nodeCount; ++i) {
            if (newId[i] == gpu::kBvhInvalidIndex) continue;
            uint32_t p = bvh.parents[i];
            out.parents[newId[i]] = p == gpu::kBvhInvalidIndex
                                        ? p
                                        : newId[p & ~gpu::kBvhParentRightBit] | (p & gpu::kBvhParentRightBit);
        }
    }
    return out;
}

double sahCost(const BvhHost& bvh, const SahConstants& constants) {
    double rootArea = bvh.rootBox().area();
    if (bvh.nodes.empty() || rootArea <= 0.0) return 0.0;
    // The root is an inner node with the root box; every other node's area is the box its parent stores.
    double sum = constants.traversal * rootArea;
    for (const gpu::BvhNode& node : bvh.nodes) {
        for (int side = 0; side < 2; ++side) {
            BvhChild c = bvhChild(node, side);
            if (c.isEmpty()) continue;
            double area = c.box.area();
            sum += c.isLeaf() ? constants.intersection * c.count * area : constants.traversal * area;
        }
    }
    return sum / rootArea;
}

std::string validateBvh(const BvhHost& bvh, std::span<const Aabb> primBoxes, BvhStats* stats) {
    const size_t primCount = primBoxes.size();
    const size_t nodeCount = bvh.nodes.size();
    std::ostringstream err;
    if (nodeCount == 0) return "the BVH has no nodes (even an empty scene has a root)";
    if (bvh.primIndices.size() != primCount) {
        err << "primIndices has " << bvh.primIndices.size() << " entries for " << primCount << " triangles";
        return err.str();
    }
    std::vector<uint8_t> primSeen(primCount, 0);
    for (size_t slot = 0; slot < primCount; ++slot) {
        uint32_t prim = bvh.primIndices[slot];
        if (prim >= primCount || primSeen[prim]++) {
            err << "primIndices is not a permutation: slot " << slot << " holds " << prim;
            return err.str();
        }
    }
    if (!bvh.parents.empty() && bvh.parents.size() != nodeCount) return "parents and nodes differ in size";
    if (!bvh.parents.empty() && bvh.parents[gpu::kBvhRootIndex] != gpu::kBvhInvalidIndex)
        return "the root has a parent";

    BvhStats s;
    std::vector<uint8_t> nodeSeen(nodeCount, 0);
    std::vector<uint8_t> slotSeen(primCount, 0);
    struct Item {
        uint32_t node;
        uint32_t depth;
    };
    std::vector<Item> stack = {{gpu::kBvhRootIndex, 1}};
    nodeSeen[gpu::kBvhRootIndex] = 1;
    while (!stack.empty()) {
        Item item = stack.back();
        stack.pop_back();
        ++s.innerNodes;
        s.maxDepth = std::max(s.maxDepth, item.depth);
        const gpu::BvhNode& node = bvh.nodes[item.node];
        for (int side = 0; side < 2; ++side) {
            BvhChild c = bvhChild(node, side);
            const char* sideName = side == 0 ? "left" : "right";
            if (c.isEmpty()) {
                bool allowed =
                    primCount == 0 || (primCount == 1 && side == 1 && item.node == gpu::kBvhRootIndex);
                if (!allowed || !c.box.empty()) {
                    err << "node " << item.node << " has an empty " << sideName << " child";
                    return err.str();
                }
                continue;
            }
            if (c.isLeaf()) {
                Aabb box;
                if (static_cast<uint64_t>(c.index) + c.count > primCount) {
                    err << "node " << item.node << ": leaf range " << c.index << "+" << c.count
                        << " is out of bounds";
                    return err.str();
                }
                for (uint32_t slot = c.index; slot < c.index + c.count; ++slot) {
                    if (slotSeen[slot]++) {
                        err << "primIndices slot " << slot << " is in two leaves";
                        return err.str();
                    }
                    box.grow(primBoxes[bvh.primIndices[slot]]);
                }
                if (!(box == c.box)) {
                    err << "node " << item.node << ": " << sideName << " leaf box " << boxText(c.box)
                        << " is not the union of its triangles' boxes " << boxText(box);
                    return err.str();
                }
                ++s.leaves;
                s.maxLeafSize = std::max(s.maxLeafSize, c.count);
                continue;
            }
            if (c.index >= nodeCount) {
                err << "node " << item.node << ": " << sideName << " child " << c.index
                    << " is out of bounds";
                return err.str();
            }
            if (nodeSeen[c.index]++) {
                err << "node " << c.index << " is reachable twice";
                return err.str();
            }
            uint32_t parentRef = item.node | (side == 1 ? gpu::kBvhParentRightBit : 0u);
            if (!bvh.parents.empty() && bvh.parents[c.index] != parentRef) {
                err << "node " << c.index << " has parent entry " << bvh.parents[c.index] << " but is the "
                    << sideName << " child of " << item.node;
                return err.str();
            }
            Aabb box;
            for (int grandSide = 0; grandSide < 2; ++grandSide) {
                BvhChild g = bvhChild(bvh.nodes[c.index], grandSide);
                if (!g.isEmpty()) box.grow(g.box);
            }
            if (!(box == c.box)) {
                err << "node " << item.node << ": " << sideName << " box " << boxText(c.box)
                    << " is not the union of node " << c.index << "'s children " << boxText(box);
                return err.str();
            }
            stack.push_back({c.index, item.depth + 1});
        }
    }
    for (size_t i = 0; i < nodeCount; ++i) {
        if (!nodeSeen[i]) {
            err << "node " << i << " of " << nodeCount << " is not reachable from the root";
            return err.str();
        }
    }
    for (size_t slot = 0; slot < primCount; ++slot) {
        if (!slotSeen[slot]) {
            err << "primIndices slot " << slot << " is in no leaf";
            return err.str();
        }
    }
    if (stats) *stats = s;
    return "";
}

}  // namespace rt
