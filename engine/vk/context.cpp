#include "engine/vk/context.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include "engine/vk/check.h"

namespace rt {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr const char* kNoVulkanHint =
    "no Vulkan driver was found; install Mesa's CPU driver lavapipe with "
    "'apt-get install mesa-vulkan-drivers libvulkan1' (or a GPU vendor's driver)";

std::string deviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

int deviceTypeRank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

bool hasLayer(const char* name) {
    uint32_t count = 0;
    RT_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
    std::vector<VkLayerProperties> layers(count);
    RT_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
    return std::any_of(layers.begin(), layers.end(),
                       [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool hasInstanceExtension(const char* name) {
    uint32_t count = 0;
    RT_VK_CHECK(vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr));
    std::vector<VkExtensionProperties> exts(count);
    RT_VK_CHECK(vkEnumerateInstanceExtensionProperties(nullptr, &count, exts.data()));
    return std::any_of(exts.begin(), exts.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

bool hasDeviceExtension(VkPhysicalDevice pd, const char* name) {
    uint32_t count = 0;
    RT_VK_CHECK(vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, nullptr));
    std::vector<VkExtensionProperties> exts(count);
    RT_VK_CHECK(vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, exts.data()));
    return std::any_of(exts.begin(), exts.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

VkInstance createBareInstance(bool validation, bool debugUtils, const void* next) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "rendertool";
    app.applicationVersion = VK_MAKE_VERSION(0, 1, 0);
    app.pEngineName = "rendertool";
    app.apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> layers;
    if (validation) layers.push_back(kValidationLayer);
    std::vector<const char*> extensions;
    if (debugUtils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = next;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = static_cast<uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkInstance instance = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&info, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER) throw VulkanError(kNoVulkanHint, r);
    RT_VK_CHECK(r);
    return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
    uint32_t count = 0;
    VkResult r = vkEnumeratePhysicalDevices(instance, &count, nullptr);
    if (r == VK_ERROR_INITIALIZATION_FAILED || count == 0) throw VulkanError(kNoVulkanHint, r);
    RT_VK_CHECK(r);
    std::vector<VkPhysicalDevice> devices(count);
    RT_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
    return devices;
}

// Finds the first queue family that can run compute and write timestamps.
int computeQueueFamily(VkPhysicalDevice pd, uint32_t* timestampBits) {
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, families.data());
    int best = -1;
    for (uint32_t i = 0; i < count; ++i) {
        if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
        // Prefer a family that also does graphics: on most GPUs it is the fastest for compute too.
        if (best < 0 || (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) {
            if (best < 0 || families[i].timestampValidBits > 0) best = static_cast<int>(i);
        }
    }
    *timestampBits = best >= 0 ? families[best].timestampValidBits : 0;
    return best;
}

DeviceInfo describeDevice(VkPhysicalDevice pd, uint32_t index) {
    VkPhysicalDeviceSubgroupSizeControlProperties sizeControl{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_PROPERTIES};
    VkPhysicalDeviceVulkan12Properties props12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
    props12.pNext = &sizeControl;
    VkPhysicalDeviceVulkan11Properties props11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
    props11.pNext = &props12;
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &props11;
    vkGetPhysicalDeviceProperties2(pd, &props);
    const VkPhysicalDeviceProperties& p = props.properties;

    DeviceInfo info;
    info.index = index;
    info.name = p.deviceName;
    info.type = deviceTypeName(p.deviceType);
    info.driverName = props12.driverName;
    info.driverInfo = props12.driverInfo;
    info.apiVersion = p.apiVersion;
    info.driverVersion = p.driverVersion;
    info.vendorId = p.vendorID;
    info.deviceId = p.deviceID;
    info.subgroupSize = props11.subgroupSize;
    info.minSubgroupSize = sizeControl.minSubgroupSize ? sizeControl.minSubgroupSize : props11.subgroupSize;
    info.maxSubgroupSize = sizeControl.maxSubgroupSize ? sizeControl.maxSubgroupSize : props11.subgroupSize;
    info.maxStorageBufferRange = p.limits.maxStorageBufferRange;
    info.maxUniformBufferRange = p.limits.maxUniformBufferRange;
    info.maxMemoryAllocationSize = props11.maxMemoryAllocationSize;
    info.maxComputeWorkGroupCountX = p.limits.maxComputeWorkGroupCount[0];
    info.maxComputeWorkGroupInvocations = p.limits.maxComputeWorkGroupInvocations;
    info.maxTexelBufferElements = p.limits.maxTexelBufferElements;
    info.maxComputeSharedMemoryBytes = p.limits.maxComputeSharedMemorySize;
    info.timestampPeriodNs = p.limits.timestampPeriod;

    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(pd, &mem);
    for (uint32_t h = 0; h < mem.memoryHeapCount; ++h) {
        info.heaps.push_back({mem.memoryHeaps[h].size,
                              (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) != 0});
    }
    if (p.apiVersion >= VK_API_VERSION_1_1 && hasDeviceExtension(pd, VK_EXT_MEMORY_BUDGET_EXTENSION_NAME)) {
        VkPhysicalDeviceMemoryBudgetPropertiesEXT budget{
            VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MEMORY_BUDGET_PROPERTIES_EXT};
        VkPhysicalDeviceMemoryProperties2 mem2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MEMORY_PROPERTIES_2};
        mem2.pNext = &budget;
        vkGetPhysicalDeviceMemoryProperties2(pd, &mem2);
        for (uint32_t h = 0; h < mem2.memoryProperties.memoryHeapCount; ++h) {
            if (!(mem2.memoryProperties.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)) continue;
            // The budget may already be spent by other processes' usage; never below zero.
            if (budget.heapBudget[h] > budget.heapUsage[h])
                info.deviceLocalBudgetBytes += budget.heapBudget[h] - budget.heapUsage[h];
        }
    }

    // The features rendertool relies on, in the order a user would want to hear about them.
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &f12;
    vkGetPhysicalDeviceFeatures2(pd, &features);
    const VkSubgroupFeatureFlags needOps = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT |
                                           VK_SUBGROUP_FEATURE_BALLOT_BIT | VK_SUBGROUP_FEATURE_SHUFFLE_BIT;
    int family = computeQueueFamily(pd, &info.timestampValidBits);
    auto missing = [&](const char* what) {
        if (info.missingFeature.empty()) info.missingFeature = std::string("it lacks ") + what;
    };
    if (p.apiVersion < VK_API_VERSION_1_2) missing("Vulkan 1.2");
    if (family < 0) missing("a compute queue");
    if (!f12.bufferDeviceAddress) missing("the bufferDeviceAddress feature");
    if (!f12.scalarBlockLayout) missing("the scalarBlockLayout feature");
    if (!f12.shaderBufferInt64Atomics) missing("the shaderBufferInt64Atomics feature");
    if (!features.features.shaderInt64) missing("the shaderInt64 feature");
    if (!(props11.subgroupSupportedStages & VK_SHADER_STAGE_COMPUTE_BIT)) missing("subgroup operations in compute shaders");
    if ((props11.subgroupSupportedOperations & needOps) != needOps)
        missing("subgroup basic, arithmetic, ballot and shuffle operations");
    if (info.timestampValidBits == 0) missing("timestamp queries on its compute queue");
    return info;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

std::filesystem::path defaultCacheDir() {
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "rendertool";
    if (const char* home = std::getenv("HOME"); home && *home)
        return std::filesystem::path(home) / ".cache" / "rendertool";
    return std::filesystem::temp_directory_path() / "rendertool-cache";
}

}  // namespace

std::string DeviceInfo::apiVersionString() const {
    return std::to_string(VK_API_VERSION_MAJOR(apiVersion)) + "." + std::to_string(VK_API_VERSION_MINOR(apiVersion)) +
           "." + std::to_string(VK_API_VERSION_PATCH(apiVersion));
}

std::string DeviceInfo::driverVersionString() const {
    if (vendorId == 0x10DE) {  // NVIDIA packs 10.8.8.6 bits
        return std::to_string((driverVersion >> 22) & 0x3ff) + "." + std::to_string((driverVersion >> 14) & 0xff) +
               "." + std::to_string((driverVersion >> 6) & 0xff);
    }
    return std::to_string(VK_API_VERSION_MAJOR(driverVersion)) + "." +
           std::to_string(VK_API_VERSION_MINOR(driverVersion)) + "." +
           std::to_string(VK_API_VERSION_PATCH(driverVersion));
}

uint64_t DeviceInfo::deviceLocalBytes() const {
    uint64_t total = 0;
    for (const auto& h : heaps)
        if (h.deviceLocal) total += h.sizeBytes;
    return total;
}

std::optional<uint64_t> memAvailableBytes(std::string_view meminfo) {
    for (size_t at = 0; at < meminfo.size();) {
        const size_t end = std::min(meminfo.find('\n', at), meminfo.size());
        const std::string_view line = meminfo.substr(at, end - at);
        at = end + 1;
        constexpr std::string_view kKey = "MemAvailable:";
        if (line.substr(0, kKey.size()) != kKey) continue;
        // "MemAvailable:   22301120 kB": the kernel always writes kibibytes.
        uint64_t kib = 0;
        bool digits = false;
        for (char c : line.substr(kKey.size())) {
            if (c >= '0' && c <= '9') {
                kib = kib * 10 + static_cast<uint64_t>(c - '0');
                digits = true;
            } else if (digits) {
                break;
            }
        }
        if (!digits) return std::nullopt;
        return kib * 1024;
    }
    return std::nullopt;
}

MemoryBudget deviceMemoryBudget(const DeviceInfo& device) {
    if (device.isCpu()) {
        std::ifstream in("/proc/meminfo");
        std::stringstream text;
        text << in.rdbuf();
        if (std::optional<uint64_t> available = memAvailableBytes(text.str()))
            return {*available, "available host memory (MemAvailable)"};
        // Not Linux, or no /proc: fall through to what the device reports.
    }
    if (device.deviceLocalBudgetBytes > 0)
        return {device.deviceLocalBudgetBytes, "device-local memory budget (VK_EXT_memory_budget)"};
    return {device.deviceLocalBytes(), "device-local memory"};
}

std::vector<DeviceInfo> enumerateDevices() {
    VkInstance instance = createBareInstance(false, false, nullptr);
    std::vector<DeviceInfo> result;
    try {
        auto devices = physicalDevices(instance);
        for (uint32_t i = 0; i < devices.size(); ++i) result.push_back(describeDevice(devices[i], i));
    } catch (...) {
        vkDestroyInstance(instance, nullptr);
        throw;
    }
    vkDestroyInstance(instance, nullptr);
    return result;
}

Context::Context(const ContextOptions& options)
    : validation_(options.validation), onValidationMessage_(options.onValidationMessage) {
    try {
        createInstance(options.validation);
        pickPhysicalDevice(options.deviceSelector);
        createDevice();
        loadPipelineCache(options);
    } catch (...) {
        destroy();
        throw;
    }
}

Context::~Context() { destroy(); }

void Context::destroy() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        if (pipelineCache_) {
            try {
                savePipelineCache();
            } catch (const std::exception& e) {
                std::fprintf(stderr, "warning: could not save the pipeline cache: %s\n", e.what());
            }
            vkDestroyPipelineCache(device_, pipelineCache_, nullptr);
        }
        if (commandPool_) vkDestroyCommandPool(device_, commandPool_, nullptr);
        vkDestroyDevice(device_, nullptr);
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
    pipelineCache_ = VK_NULL_HANDLE;
    commandPool_ = VK_NULL_HANDLE;
    device_ = VK_NULL_HANDLE;
    messenger_ = VK_NULL_HANDLE;
    instance_ = VK_NULL_HANDLE;
}

VkBool32 Context::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<Context*>(user);
    self->validationMessages_.fetch_add(1);
    std::string message = std::string("validation: ") + (data && data->pMessage ? data->pMessage : "(no text)");
    if (self->onValidationMessage_) {
        self->onValidationMessage_(message);
    } else {
        std::fprintf(stderr, "%s\n", message.c_str());
    }
    return VK_FALSE;
}

void Context::createInstance(bool validation) {
    if (validation && !hasLayer(kValidationLayer))
        throw std::runtime_error(
            "--validation needs the Khronos validation layer; install it with 'apt-get install "
            "vulkan-validationlayers'");
    debugUtils_ = hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

    VkDebugUtilsMessengerCreateInfoEXT messengerInfo{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messengerInfo.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messengerInfo.pfnUserCallback = &Context::debugCallback;
    messengerInfo.pUserData = this;
    // Synchronization validation catches missing barriers between passes, the bug class a wavefront
    // renderer is most prone to.
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    features.pNext = &messengerInfo;
    const void* next = validation && debugUtils_ ? &features : nullptr;
    instance_ = createBareInstance(validation, debugUtils_, next);
    if (validation && debugUtils_) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        if (create) RT_VK_CHECK(create(instance_, &messengerInfo, nullptr, &messenger_));
    }
    if (debugUtils_) {
        setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
            vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
    }
}

void Context::pickPhysicalDevice(const std::string& selector) {
    auto devices = physicalDevices(instance_);
    std::vector<DeviceInfo> infos;
    for (uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describeDevice(devices[i], i));
    auto list = [&] {
        std::string s;
        for (const auto& d : infos) s += (s.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
        return s;
    };

    int chosen = -1;
    if (selector.empty()) {
        int bestRank = 1000;
        for (uint32_t i = 0; i < devices.size(); ++i) {
            if (!infos[i].missingFeature.empty()) continue;
            VkPhysicalDeviceProperties p;
            vkGetPhysicalDeviceProperties(devices[i], &p);
            int rank = deviceTypeRank(p.deviceType);
            if (rank < bestRank) bestRank = rank, chosen = static_cast<int>(i);
        }
        if (chosen < 0) {
            throw std::runtime_error("no Vulkan device can run rendertool: " + infos[0].name + " " +
                                     infos[0].missingFeature);
        }
    } else {
        bool numeric = std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c); });
        if (numeric) {
            unsigned long index = std::strtoul(selector.c_str(), nullptr, 10);
            if (index >= devices.size())
                throw std::runtime_error("--device " + selector + " is out of range; the devices are " + list());
            chosen = static_cast<int>(index);
        } else {
            for (uint32_t i = 0; i < devices.size() && chosen < 0; ++i)
                if (lower(infos[i].name).find(lower(selector)) != std::string::npos) chosen = static_cast<int>(i);
            if (chosen < 0)
                throw std::runtime_error("--device '" + selector + "' matches no Vulkan device; the devices are " +
                                         list());
        }
        if (!infos[chosen].missingFeature.empty())
            throw std::runtime_error("the Vulkan device " + infos[chosen].name + " cannot run rendertool: " +
                                     infos[chosen].missingFeature);
    }
    physicalDevice_ = devices[chosen];
    info_ = infos[chosen];
    vkGetPhysicalDeviceMemoryProperties(physicalDevice_, &memoryProperties_);
}

void Context::createDevice() {
    uint32_t timestampBits = 0;
    queueFamily_ = static_cast<uint32_t>(computeQueueFamily(physicalDevice_, &timestampBits));

    VkPhysicalDeviceSubgroupSizeControlFeatures sizeControlQuery{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_FEATURES};
    VkPhysicalDeviceFeatures2 query{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    bool sizeControlAvailable = info_.apiVersion >= VK_API_VERSION_1_3 ||
                                hasDeviceExtension(physicalDevice_, VK_EXT_SUBGROUP_SIZE_CONTROL_EXTENSION_NAME);
    if (sizeControlAvailable) query.pNext = &sizeControlQuery;
    vkGetPhysicalDeviceFeatures2(physicalDevice_, &query);
    subgroupSizeControl_ = sizeControlAvailable && sizeControlQuery.subgroupSizeControl &&
                           sizeControlQuery.computeFullSubgroups;

    std::vector<const char*> extensions;
    if (subgroupSizeControl_ && info_.apiVersion < VK_API_VERSION_1_3)
        extensions.push_back(VK_EXT_SUBGROUP_SIZE_CONTROL_EXTENSION_NAME);

    VkPhysicalDeviceSubgroupSizeControlFeatures sizeControl{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_FEATURES};
    sizeControl.subgroupSizeControl = subgroupSizeControl_;
    sizeControl.computeFullSubgroups = subgroupSizeControl_;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.bufferDeviceAddress = VK_TRUE;
    f12.scalarBlockLayout = VK_TRUE;
    f12.shaderBufferInt64Atomics = VK_TRUE;  // the karras build's 64-bit visit words
    f12.pNext = subgroupSizeControl_ ? &sizeControl : nullptr;
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.features.shaderInt64 = VK_TRUE;
    features.pNext = &f12;

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = queueFamily_;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = &features;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    RT_VK_CHECK(vkCreateDevice(physicalDevice_, &info, nullptr, &device_));
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = queueFamily_;
    RT_VK_CHECK(vkCreateCommandPool(device_, &poolInfo, nullptr, &commandPool_));
}

void Context::loadPipelineCache(const ContextOptions& options) {
    std::vector<char> initial;
    if (options.pipelineCache) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(physicalDevice_, &p);
        char key[128];
        std::snprintf(key, sizeof key, "pipelines-%04x-%04x-%08x-", p.vendorID, p.deviceID, p.driverVersion);
        std::string name = key;
        for (uint8_t b : p.pipelineCacheUUID) {
            char hex[3];
            std::snprintf(hex, sizeof hex, "%02x", b);
            name += hex;
        }
        std::filesystem::path dir = options.pipelineCacheDir.empty() ? defaultCacheDir() : options.pipelineCacheDir;
        pipelineCachePath_ = dir / (name + ".bin");
        std::ifstream in(pipelineCachePath_, std::ios::binary);
        if (in) initial.assign(std::istreambuf_iterator<char>(in), {});
        // The header names vendor, device and cache UUID; the driver rejects a mismatch, but a short or
        // foreign file is dropped here so a corrupt cache can never fail a run.
        if (initial.size() < 32 || std::memcmp(initial.data() + 16, p.pipelineCacheUUID, VK_UUID_SIZE) != 0)
            initial.clear();
    }
    VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
    info.initialDataSize = initial.size();
    info.pInitialData = initial.empty() ? nullptr : initial.data();
    RT_VK_CHECK(vkCreatePipelineCache(device_, &info, nullptr, &pipelineCache_));
    pipelineCacheBytesLoaded_ = initial.size();
}

void Context::savePipelineCache() const {
    if (pipelineCachePath_.empty() || !pipelineCache_) return;
    size_t size = 0;
    RT_VK_CHECK(vkGetPipelineCacheData(device_, pipelineCache_, &size, nullptr));
    std::vector<char> data(size);
    RT_VK_CHECK(vkGetPipelineCacheData(device_, pipelineCache_, &size, data.data()));
    std::error_code ec;
    std::filesystem::create_directories(pipelineCachePath_.parent_path(), ec);
    if (ec) throw std::runtime_error("cannot create " + pipelineCachePath_.parent_path().string() + ": " + ec.message());
    // Written beside and renamed, so two concurrent runs never leave a torn cache file.
    auto tmp = pipelineCachePath_;
    tmp += ".tmp" + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(data.data(), static_cast<std::streamsize>(size));
        if (!out) throw std::runtime_error("cannot write " + tmp.string());
    }
    std::filesystem::rename(tmp, pipelineCachePath_, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error("cannot rename the pipeline cache into " + pipelineCachePath_.string());
    }
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                                 VkMemoryPropertyFlags preferred) const {
    int fallback = -1;
    for (uint32_t i = 0; i < memoryProperties_.memoryTypeCount; ++i) {
        if (!(typeBits & (1u << i))) continue;
        VkMemoryPropertyFlags flags = memoryProperties_.memoryTypes[i].propertyFlags;
        if ((flags & required) != required) continue;
        if ((flags & preferred) == preferred) return i;
        if (fallback < 0) fallback = static_cast<int>(i);
    }
    if (fallback < 0) throw std::runtime_error("the Vulkan device has no memory type suitable for a buffer");
    return static_cast<uint32_t>(fallback);
}

bool Context::memoryTypeIsHostVisible(uint32_t typeIndex) const {
    return (memoryProperties_.memoryTypes[typeIndex].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) &&
           (memoryProperties_.memoryTypes[typeIndex].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
}

void Context::setDebugName(VkObjectType type, uint64_t handle, const std::string& name) const {
    if (!setObjectName_ || name.empty()) return;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = name.c_str();
    RT_VK_CHECK(setObjectName_(device_, &info));
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) const {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = commandPool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    std::lock_guard<std::mutex> lock(queueMutex_);
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    RT_VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
    VkFence fence = VK_NULL_HANDLE;
    auto cleanup = [&] {
        if (fence) vkDestroyFence(device_, fence, nullptr);
        vkFreeCommandBuffers(device_, commandPool_, 1, &cmd);
    };
    try {
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        RT_VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
        record(cmd);
        RT_VK_CHECK(vkEndCommandBuffer(cmd));
        VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        RT_VK_CHECK(vkCreateFence(device_, &fenceInfo, nullptr, &fence));
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cmd;
        RT_VK_CHECK(vkQueueSubmit(queue_, 1, &submit, fence));
        RT_VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
    } catch (...) {
        cleanup();
        throw;
    }
    cleanup();
}

}  // namespace rt
