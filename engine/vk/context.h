#pragma once
// The Vulkan instance, the chosen physical device, one compute queue, a command pool and the on-disk
// pipeline cache. Everything else in engine/ borrows a const Context&.
#include <vulkan/vulkan.h>

#include <atomic>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rt {

struct MemoryHeapInfo {
    uint64_t sizeBytes = 0;
    bool deviceLocal = false;
};

struct DeviceInfo {
    uint32_t index = 0;
    std::string name;
    std::string type;  // "discrete GPU", "integrated GPU", "virtual GPU", "CPU", "other"
    // A CPU device (lavapipe): passes pick the paths measured on it (lane-loop-free reads, narrow subgroups).
    bool isCpu() const { return type == "CPU"; }
    std::string driverName;
    std::string driverInfo;
    uint32_t apiVersion = 0;
    uint32_t driverVersion = 0;
    uint32_t vendorId = 0;
    uint32_t deviceId = 0;
    uint32_t subgroupSize = 0;
    uint32_t minSubgroupSize = 0;
    uint32_t maxSubgroupSize = 0;
    uint64_t maxStorageBufferRange = 0;
    uint64_t maxUniformBufferRange = 0;
    uint64_t maxMemoryAllocationSize = 0;
    uint32_t maxComputeWorkGroupCountX = 0;
    uint32_t maxComputeWorkGroupInvocations = 0;
    uint32_t maxTexelBufferElements = 0;
    uint32_t maxComputeSharedMemoryBytes = 0;
    float timestampPeriodNs = 0;
    uint32_t timestampValidBits = 0;
    std::vector<MemoryHeapInfo> heaps;
    // VK_EXT_memory_budget, read when the device was described: what this process may still allocate on
    // the device-local heaps (heapBudget - heapUsage, summed); 0 when the device lacks the extension.
    uint64_t deviceLocalBudgetBytes = 0;
    // Empty when the device has every feature rendertool needs; otherwise one sentence naming the first gap.
    std::string missingFeature;

    std::string apiVersionString() const;
    std::string driverVersionString() const;
    uint64_t deviceLocalBytes() const;
};

// The memory a job may allocate on a device now, and where that figure comes from (for messages).
struct MemoryBudget {
    uint64_t bytes = 0;  // 0: not known, and nothing is refused for its total size
    std::string source;  // e.g. "available host memory (MemAvailable)"
};

// On a CPU device (lavapipe) the host's MemAvailable, read now: lavapipe's memory heap is host memory
// and its size a fixed report, not a limit (a Vulkan program allocated, mapped and wrote 8 blocks of
// 1.5 GiB, 12 GiB in all, on lavapipe whose heap says 2 GiB). Else VK_EXT_memory_budget's figure where
// the device has it, else the size of its device-local heaps. maxMemoryAllocationSize still bounds each
// allocation, whatever the budget.
MemoryBudget deviceMemoryBudget(const DeviceInfo& device);

// MemAvailable in bytes from the text of /proc/meminfo; nullopt when it is not there.
std::optional<uint64_t> memAvailableBytes(std::string_view meminfo);

struct ContextOptions {
    std::string deviceSelector;  // "" = best device; a number = index; anything else = name substring
    bool validation = false;
    bool pipelineCache = true;
    std::filesystem::path pipelineCacheDir;  // "" = $XDG_CACHE_HOME/rendertool or ~/.cache/rendertool
    // Tests pass a callback to count messages; the default prints each message to stderr.
    std::function<void(const std::string&)> onValidationMessage;
};

// Lists every Vulkan device (with its own short-lived instance); throws when there is no Vulkan at all.
std::vector<DeviceInfo> enumerateDevices();

class Context {
public:
    explicit Context(const ContextOptions& options);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physicalDevice() const { return physicalDevice_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    uint32_t queueFamily() const { return queueFamily_; }
    VkCommandPool commandPool() const { return commandPool_; }
    VkPipelineCache pipelineCache() const { return pipelineCache_; }
    const DeviceInfo& info() const { return info_; }
    uint32_t subgroupSize() const { return info_.subgroupSize; }
    // True when pipelines can pin gl_SubgroupSize to info().subgroupSize with full subgroups.
    bool canRequireSubgroupSize() const { return subgroupSizeControl_; }
    bool validationEnabled() const { return validation_; }

    uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred) const;
    bool memoryTypeIsHostVisible(uint32_t typeIndex) const;

    void setDebugName(VkObjectType type, uint64_t handle, const std::string& name) const;

    // Records with `record`, submits once and waits. For uploads, readbacks and tests; real jobs use
    // CommandRecorder so that a whole build or frame is one submit.
    void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;

    std::filesystem::path pipelineCachePath() const { return pipelineCachePath_; }
    size_t pipelineCacheBytesLoaded() const { return pipelineCacheBytesLoaded_; }
    void savePipelineCache() const;

    uint64_t validationMessageCount() const { return validationMessages_.load(); }

    // Wall-clock cost of vkCreateComputePipelines, reported as the setup/pipelines stage.
    void notePipelineCreated(double elapsedMs) const {
        std::lock_guard<std::mutex> lock(queueMutex_);
        pipelineCreateMs_ += elapsedMs;
        ++pipelineCount_;
    }
    double pipelineCreateMs() const { return pipelineCreateMs_; }
    uint32_t pipelineCount() const { return pipelineCount_; }

private:
    static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                        VkDebugUtilsMessageTypeFlagsEXT types,
                                                        const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                        void* user);
    void destroy();
    void createInstance(bool validation);
    void pickPhysicalDevice(const std::string& selector);
    void createDevice();
    void loadPipelineCache(const ContextOptions& options);

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queueFamily_ = 0;
    VkCommandPool commandPool_ = VK_NULL_HANDLE;
    VkPipelineCache pipelineCache_ = VK_NULL_HANDLE;
    VkPhysicalDeviceMemoryProperties memoryProperties_{};
    DeviceInfo info_;
    bool validation_ = false;
    bool subgroupSizeControl_ = false;
    bool debugUtils_ = false;
    std::filesystem::path pipelineCachePath_;
    size_t pipelineCacheBytesLoaded_ = 0;
    std::function<void(const std::string&)> onValidationMessage_;
    mutable std::atomic<uint64_t> validationMessages_{0};
    mutable std::mutex queueMutex_;
    mutable double pipelineCreateMs_ = 0;
    mutable uint32_t pipelineCount_ = 0;
    PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;
};

}  // namespace rt
