#include "engine/scene/gltf_json_prepass.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "engine/scene/diagnostics.h"

namespace rt::scene::detail {
namespace {

constexpr size_t kNone = std::string_view::npos;

bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

size_t skipSpace(std::string_view text, size_t i) {
    while (i < text.size() && isSpace(text[i])) ++i;
    return i;
}

// `i` is at an opening quote; returns the index just past the closing one, or kNone. Data URIs make
// strings megabytes long, so the scan jumps from quote to quote with memchr; a quote is escaped when an
// odd number of backslashes precedes it.
size_t skipString(std::string_view text, size_t i) {
    const char* data = text.data();
    for (size_t j = i + 1; j < text.size();) {
        const void* found = std::memchr(data + j, '"', text.size() - j);
        if (found == nullptr) return kNone;
        const auto quote = static_cast<size_t>(static_cast<const char*>(found) - data);
        size_t backslashes = 0;
        while (quote - backslashes > i + 1 && data[quote - backslashes - 1] == '\\') ++backslashes;
        if (backslashes % 2 == 0) return quote + 1;
        j = quote + 1;
    }
    return kNone;
}

// `i` is at the first character of a value; returns the index just past it, or kNone.
size_t skipValue(std::string_view text, size_t i) {
    if (i >= text.size()) return kNone;
    const char c = text[i];
    if (c == '"') return skipString(text, i);
    if (c == '{' || c == '[') {
        // Nesting is bounded by checkJsonNesting before this runs; brackets need not match in kind here,
        // tinygltf refuses a file where they do not.
        size_t depth = 0;
        for (size_t j = i; j < text.size(); ++j) {
            const char d = text[j];
            if (d == '"') {
                j = skipString(text, j);
                if (j == kNone) return kNone;
                --j;  // the loop steps past the closing quote
            } else if (d == '{' || d == '[') {
                ++depth;
            } else if ((d == '}' || d == ']') && --depth == 0) {
                return j + 1;
            }
        }
        return kNone;
    }
    size_t j = i;
    while (j < text.size() && !isSpace(text[j]) && text[j] != ',' && text[j] != '}' && text[j] != ']') ++j;
    return j > i ? j : kNone;
}

// A key as JSON spells it, escapes decoded (nlohmann does that for the rare key that has one).
std::string keyText(std::string_view quoted) {
    if (quoted.find('\\') == kNone) return std::string(quoted.substr(1, quoted.size() - 2));
    const nlohmann::json decoded =
        nlohmann::json::parse(quoted.begin(), quoted.end(), nullptr, /* allow_exceptions = */ false);
    return decoded.is_string() ? decoded.get<std::string>() : std::string();
}

// The members of the object that starts at `begin` (a '{'), each with its value's span; false when it is
// not a well-formed object at this level.
bool objectMembers(std::string_view json, size_t begin, std::vector<JsonMember>& members) {
    members.clear();
    if (begin >= json.size() || json[begin] != '{') return false;
    size_t i = skipSpace(json, begin + 1);
    if (i < json.size() && json[i] == '}') return true;
    while (i < json.size()) {
        if (json[i] != '"') return false;
        const size_t keyEnd = skipString(json, i);
        if (keyEnd == kNone) return false;
        JsonMember member;
        member.key = keyText(json.substr(i, keyEnd - i));
        i = skipSpace(json, keyEnd);
        if (i >= json.size() || json[i] != ':') return false;
        member.valueBegin = skipSpace(json, i + 1);
        member.valueEnd = skipValue(json, member.valueBegin);
        if (member.valueEnd == kNone) return false;
        members.push_back(std::move(member));
        i = skipSpace(json, members.back().valueEnd);
        if (i >= json.size()) return false;
        if (json[i] == '}') return true;
        if (json[i] != ',') return false;
        i = skipSpace(json, i + 1);
    }
    return false;
}

struct Span {
    size_t begin = 0;
    size_t end = 0;
};

// The elements of the array that starts at `begin` (a '['); false when it is not a well-formed array.
bool arrayElements(std::string_view json, size_t begin, std::vector<Span>& elements) {
    elements.clear();
    if (begin >= json.size() || json[begin] != '[') return false;
    size_t i = skipSpace(json, begin + 1);
    if (i < json.size() && json[i] == ']') return true;
    while (i < json.size()) {
        const size_t end = skipValue(json, i);
        if (end == kNone) return false;
        elements.push_back({i, end});
        i = skipSpace(json, end);
        if (i >= json.size()) return false;
        if (json[i] == ']') return true;
        if (json[i] != ',') return false;
        i = skipSpace(json, i + 1);
    }
    return false;
}

const JsonMember* findMember(const std::vector<JsonMember>& members, std::string_view key) {
    // Duplicate keys: the last one wins, as in nlohmann (and so tinygltf).
    const JsonMember* found = nullptr;
    for (const JsonMember& m : members) {
        if (m.key == key) found = &m;
    }
    return found;
}

// A JSON integer (digits, an optional minus) as glTF writes indices; nullopt for anything else, which
// tinygltf does not read as an index either.
std::optional<int64_t> integerValue(std::string_view text) {
    size_t i = text.size() > 0 && text[0] == '-' ? 1 : 0;
    if (i == text.size() || text.size() > 18) return std::nullopt;
    int64_t value = 0;
    for (; i < text.size(); ++i) {
        if (text[i] < '0' || text[i] > '9') return std::nullopt;
        value = value * 10 + (text[i] - '0');
    }
    return text[0] == '-' ? -value : value;
}

std::string_view valueText(std::string_view json, const JsonMember& m) {
    return json.substr(m.valueBegin, m.valueEnd - m.valueBegin);
}

std::vector<std::string> stringArray(std::string_view json, const JsonMember* member) {
    if (member == nullptr) return {};
    const nlohmann::json value =
        nlohmann::json::parse(valueText(json, *member), nullptr, /* allow_exceptions = */ false);
    std::vector<std::string> out;
    if (!value.is_array()) return out;
    for (const nlohmann::json& item : value) {
        if (!item.is_string()) return {};
        out.push_back(item.get<std::string>());
    }
    return out;
}

// The accessors that primitives use as indices, each once, in order of first use.
std::vector<int> indexAccessors(std::string_view json, const JsonMember& meshes, size_t accessorCount) {
    std::vector<int> out;
    std::vector<bool> seen(accessorCount, false);
    std::vector<Span> meshList, primitiveList;
    std::vector<JsonMember> meshMembers, primitiveMembers;
    if (!arrayElements(json, meshes.valueBegin, meshList)) return out;
    for (const Span& mesh : meshList) {
        if (!objectMembers(json, mesh.begin, meshMembers)) continue;
        const JsonMember* primitives = findMember(meshMembers, "primitives");
        if (primitives == nullptr || !arrayElements(json, primitives->valueBegin, primitiveList)) continue;
        for (const Span& primitive : primitiveList) {
            if (!objectMembers(json, primitive.begin, primitiveMembers)) continue;
            const JsonMember* indices = findMember(primitiveMembers, "indices");
            if (indices == nullptr) continue;
            const std::optional<int64_t> index = integerValue(valueText(json, *indices));
            if (!index || *index < 0 || static_cast<uint64_t>(*index) >= accessorCount ||
                seen[static_cast<size_t>(*index)])
                continue;
            seen[static_cast<size_t>(*index)] = true;
            out.push_back(static_cast<int>(*index));
        }
    }
    return out;
}

struct Replacement {
    size_t begin;
    size_t end;
    std::string text;
};

// `text` with each [begin, end) replaced (replacements sorted and disjoint).
std::string spliced(std::string_view text, const std::vector<Replacement>& replacements) {
    std::string out;
    size_t at = 0;
    for (const Replacement& r : replacements) {
        out.append(text.substr(at, r.begin - at));
        out.append(r.text);
        at = r.end;
    }
    out.append(text.substr(at));
    return out;
}

// Gives index accessors without a usable bufferView the placeholder one, by editing the text in place (a
// parse and a dump of the document would cost as much as tinygltf's own parse); fills
// prepass.patchedJson when any needed it.
void patchIndexAccessors(std::string_view json, const std::vector<JsonMember>& members, size_t objectBegin,
                         JsonPrepass& prepass) {
    const JsonMember* accessorsMember = findMember(members, "accessors");
    const JsonMember* meshesMember = findMember(members, "meshes");
    if (accessorsMember == nullptr || meshesMember == nullptr) return;
    std::vector<Span> accessors, views;
    if (!arrayElements(json, accessorsMember->valueBegin, accessors)) return;
    const JsonMember* viewsMember = findMember(members, "bufferViews");
    if (viewsMember && !arrayElements(json, viewsMember->valueBegin, views)) return;
    const auto viewCount = static_cast<int64_t>(views.size());
    const std::string placeholderIndex = std::to_string(viewCount);
    std::vector<Replacement> replacements;
    std::vector<JsonMember> accessorMembers;
    for (int index : indexAccessors(json, *meshesMember, accessors.size())) {
        const Span& accessor = accessors[static_cast<size_t>(index)];
        if (!objectMembers(json, accessor.begin, accessorMembers)) continue;
        IndexPlaceholder placeholder{index, -1};
        if (const JsonMember* view = findMember(accessorMembers, "bufferView")) {
            const std::optional<int64_t> value = integerValue(valueText(json, *view));
            if (value && *value >= 0 && *value < viewCount) continue;  // a view tinygltf accepts
            // tinygltf reads a malformed bufferView (a string, a fraction) as none; so does this.
            if (value && *value >= 0 && *value <= std::numeric_limits<int>::max())
                placeholder.originalBufferView = static_cast<int>(*value);
            replacements.push_back({view->valueBegin, view->valueEnd, placeholderIndex});
        } else {
            const std::string member = "\"bufferView\":" + placeholderIndex;
            replacements.push_back(
                {accessor.begin + 1, accessor.begin + 1, accessorMembers.empty() ? member : member + ","});
        }
        prepass.placeholders.push_back(placeholder);
    }
    if (prepass.placeholders.empty()) return;
    // One byte of buffer 0: tinygltf checks neither the buffer nor the range of a view it does not read.
    const std::string view = R"({"buffer":0,"byteLength":1,"name":"rendertool placeholder"})";
    prepass.placeholderBufferView = static_cast<int>(viewCount);
    if (!viewsMember) {
        replacements.push_back({objectBegin + 1, objectBegin + 1, "\"bufferViews\":[" + view + "],"});
    } else if (views.empty()) {
        replacements.push_back({viewsMember->valueBegin, viewsMember->valueEnd, "[" + view + "]"});
    } else {
        replacements.push_back({views.back().end, views.back().end, "," + view});
    }
    std::sort(replacements.begin(), replacements.end(),
              [](const Replacement& a, const Replacement& b) { return a.begin < b.begin; });
    prepass.patchedJson = spliced(json, replacements);
}

void put32(std::vector<uint8_t>& out, uint32_t value) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(value >> (8 * i)));
}

}  // namespace

bool topLevelMembers(std::string_view json, std::vector<JsonMember>& members, size_t& objectBegin) {
    members.clear();
    size_t i = 0;
    if (json.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // a UTF-8 byte order mark
    i = skipSpace(json, i);
    objectBegin = i;
    return objectMembers(json, i, members);
}

JsonPrepass prepassJson(std::string_view json) {
    JsonPrepass prepass;
    std::vector<JsonMember> members;
    size_t objectBegin = 0;
    if (!topLevelMembers(json, members, objectBegin)) return prepass;
    prepass.extensionsRequired = stringArray(json, findMember(members, "extensionsRequired"));
    patchIndexAccessors(json, members, objectBegin, prepass);
    return prepass;
}

std::vector<uint8_t> replaceGlbJson(std::span<const uint8_t> glb, std::string_view json) {
    uint32_t oldJsonLength = 0;
    std::memcpy(&oldJsonLength, glb.data() + 12, 4);
    const std::span<const uint8_t> rest = glb.subspan(20 + uint64_t{oldJsonLength});
    const uint64_t paddedJson = (json.size() + 3) / 4 * 4;
    const uint64_t total = 20 + paddedJson + rest.size();
    if (total > std::numeric_limits<uint32_t>::max())
        throw InputError("GLB larger than 4 GiB once its index accessors get a placeholder bufferView");
    std::vector<uint8_t> out;
    out.reserve(total);
    put32(out, 0x46546C67);  // "glTF"
    put32(out, 2);
    put32(out, static_cast<uint32_t>(total));
    put32(out, static_cast<uint32_t>(paddedJson));
    put32(out, 0x4E4F534A);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    out.resize(20 + paddedJson, ' ');
    out.insert(out.end(), rest.begin(), rest.end());
    return out;
}

void undoPlaceholders(const JsonPrepass& prepass, tinygltf::Model& model) {
    if (prepass.placeholders.empty()) return;
    const size_t placeholder = static_cast<size_t>(prepass.placeholderBufferView);
    if (model.bufferViews.size() != placeholder + 1)
        throw InputError("internal error: tinygltf returned " + std::to_string(model.bufferViews.size()) +
                         " bufferViews, expected the file's " + std::to_string(placeholder) +
                         " and the placeholder");
    model.bufferViews.pop_back();
    for (const IndexPlaceholder& p : prepass.placeholders) {
        tinygltf::Accessor& accessor = model.accessors.at(static_cast<size_t>(p.accessor));
        accessor.bufferView = p.originalBufferView;
    }
}

}  // namespace rt::scene::detail
