#include "engine/vk/check.h"

#include <cstring>

namespace rt {

const char* vkResultName(VkResult result) {
    switch (result) {
#define RT_CASE(r) \
    case r:        \
        return #r;
        RT_CASE(VK_SUCCESS)
        RT_CASE(VK_NOT_READY)
        RT_CASE(VK_TIMEOUT)
        RT_CASE(VK_EVENT_SET)
        RT_CASE(VK_EVENT_RESET)
        RT_CASE(VK_INCOMPLETE)
        RT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        RT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        RT_CASE(VK_ERROR_INITIALIZATION_FAILED)
        RT_CASE(VK_ERROR_DEVICE_LOST)
        RT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        RT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        RT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        RT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        RT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        RT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        RT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        RT_CASE(VK_ERROR_FRAGMENTED_POOL)
        RT_CASE(VK_ERROR_UNKNOWN)
        RT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        RT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        RT_CASE(VK_ERROR_FRAGMENTATION)
        RT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        RT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
#undef RT_CASE
        default:
            return "VK_RESULT_UNKNOWN";
    }
}

void throwVulkanError(const char* call, VkResult result, const char* file, int line) {
    const char* base = std::strrchr(file, '/');
    std::string where = base ? base + 1 : file;
    std::string message;
    if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY) {
        message = "the Vulkan device ran out of memory (";
    } else if (result == VK_ERROR_DEVICE_LOST) {
        message = "the Vulkan device was lost, usually a GPU hang or crash (";
    } else {
        message = "a Vulkan call failed (";
    }
    std::string callText = call;
    if (auto paren = callText.find('('); paren != std::string::npos) callText = callText.substr(0, paren);
    message += callText + " returned " + vkResultName(result) + " at " + where + ":" + std::to_string(line) + ")";
    throw VulkanError(message, result);
}

}  // namespace rt
