#pragma once
// One checker for every VkResult: the failing call's text, the VkResult name and file:line become a
// VulkanError, which main() turns into one sentence and a non-zero exit.
#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace rt {

class VulkanError : public std::runtime_error {
public:
    VulkanError(const std::string& message, VkResult result) : std::runtime_error(message), result_(result) {}
    VkResult result() const { return result_; }

private:
    VkResult result_;
};

const char* vkResultName(VkResult result);
[[noreturn]] void throwVulkanError(const char* call, VkResult result, const char* file, int line);

}  // namespace rt

#define RT_VK_CHECK(call)                                                                \
    do {                                                                                 \
        VkResult rtVkResult_ = (call);                                                   \
        if (rtVkResult_ != VK_SUCCESS) ::rt::throwVulkanError(#call, rtVkResult_, __FILE__, __LINE__); \
    } while (0)
