#pragma once

// Checks that guard the loader and the GPU side: the node graph of a glTF scene must be a forest (no
// cycles, no node reached twice), and a finished Scene must be internally consistent before any of it
// is uploaded (every index in range, arrays parallel, everything finite).

#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace rt::scene {

struct NodeForest {
    std::string error;        // empty when the graph is a forest; else one sentence naming the nodes
    std::vector<int> order;   // reachable nodes, parents before children (depth-first preorder)
    std::vector<int> parent;  // per node: its parent, -1 for a root, -2 when not reachable
};

// `children[i]` lists node i's children; `roots` are the scene's nodes. Iterative, so a deep or cyclic
// hierarchy cannot overflow the stack; visits each node once, so sharing cannot blow up exponentially.
NodeForest checkNodeForest(const std::vector<std::vector<int>>& children, const std::vector<int>& roots);

// Empty when the scene is consistent; otherwise one line per problem found (at most a few per kind).
std::vector<std::string> findSceneProblems(const Scene& scene);

}  // namespace rt::scene
