#pragma once

// A light read of a glTF's JSON before tinygltf parses it, for two things tinygltf 2.7 (Debian's
// libtinygltf-dev) gets wrong while parsing, before the loader can say anything:
//  - extensionsRequired: a file that needs Draco, meshopt or KTX2/BasisU fails inside tinygltf with
//    whatever it meets first (a Draco primitive's index accessor has no bufferView: "accessor[0] invalid
//    bufferView"), so the loader reads this one key first and refuses the file naming the extension.
//  - index accessors without a bufferView: glTF 2.0 (section 3.6.2.3, sparse accessors) lets any
//    accessor start as zeros and be filled by its sparse substitution, but tinygltf refuses a primitive's
//    index accessor that has no bufferView (it tags each index view ELEMENT_ARRAY_BUFFER). Such accessors
//    get a placeholder bufferView appended for the parse, and undoPlaceholders() takes it away again, so
//    the accessor code sees the file as written (bufferView -1: zeros, then sparse).
//
// Nothing is built: the walk skips strings and brackets, reads the top-level members, each mesh's
// primitives' "indices" and each accessor's "bufferView", and patches the text in place; only the array
// extensionsRequired goes through a JSON parser.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tinygltf {
class Model;
}

namespace rt::scene::detail {

// Where each member of the top-level JSON object lies: value = [valueBegin, valueEnd) of the text.
struct JsonMember {
    std::string key;
    size_t valueBegin = 0;
    size_t valueEnd = 0;
};

// The members of the top-level object, in file order; false when the text is not a well-formed object
// at this level (tinygltf then reports the real problem in its own words).
bool topLevelMembers(std::string_view json, std::vector<JsonMember>& members, size_t& objectBegin);

struct IndexPlaceholder {
    int accessor = -1;
    int originalBufferView = -1;  // what the file had: -1 when absent, else an index that does not exist
};

struct JsonPrepass {
    std::vector<std::string> extensionsRequired;  // empty when absent or not an array of strings
    // Non-empty when index accessors were given a placeholder: the text tinygltf parses instead.
    std::string patchedJson;
    std::vector<IndexPlaceholder> placeholders;
    int placeholderBufferView = -1;  // its index in bufferViews (appended last)
};

JsonPrepass prepassJson(std::string_view json);

// The GLB `glb` with its JSON chunk replaced by `json` (padded with spaces to 4 bytes, as the GLB layout
// requires); every later chunk is copied as it is. `glb` has passed the loader's header check.
std::vector<uint8_t> replaceGlbJson(std::span<const uint8_t> glb, std::string_view json);

// After the parse: drops the placeholder bufferView and gives each patched accessor the bufferView the
// file had (none, or the missing index the accessor code then names). Fails when the model does not end
// in the placeholder, which would mean tinygltf changed what it appends.
void undoPlaceholders(const JsonPrepass& prepass, tinygltf::Model& model);

}  // namespace rt::scene::detail
