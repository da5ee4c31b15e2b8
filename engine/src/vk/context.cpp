#include "vk/context.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "vk/check.h"

namespace vkvol::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr const char* kNoDriver =
    "no Vulkan driver found; install one (Debian: mesa-vulkan-drivers provides lavapipe, a CPU driver)";

std::string device_type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

// Preference when no device is named: discrete, then integrated, then virtual, then CPU.
int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string version_text(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

struct Candidate {
  VkPhysicalDevice handle;
  DeviceInfo info;
  int rank;
  bool usable;
  std::string why_not;
  std::uint32_t queue_family;
};

bool layer_available(const char* name) {
  std::uint32_t count = 0;
  if (vkEnumerateInstanceLayerProperties(&count, nullptr) != VK_SUCCESS) return false;
  std::vector<VkLayerProperties> layers(count);
  if (vkEnumerateInstanceLayerProperties(&count, layers.data()) != VK_SUCCESS) return false;
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

Result<VkInstance> create_instance(bool validate, const VkDebugUtilsMessengerCreateInfoEXT* messenger_info) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "vkvol";
  app.pEngineName = "vkvol";
  app.apiVersion = VK_API_VERSION_1_3;

  std::vector<const char*> layers, extensions;
  VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  if (validate) {
    if (!layer_available(kValidationLayer))
      return make_error(ErrorCode::Unsupported,
                        "validation requested but VK_LAYER_KHRONOS_validation is not installed "
                        "(Debian: vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    // Chain: instance → validation features → messenger, so instance creation is covered too.
    features.pNext = messenger_info;
    info.pNext = &features;
  }
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();

  VkInstance instance = VK_NULL_HANDLE;
  const VkResult created = vkCreateInstance(&info, nullptr, &instance);
  // The loader answers INCOMPATIBLE_DRIVER when it finds no driver at all (no ICD installed, or
  // VK_ICD_FILENAMES naming none): a set-up problem, not a failed call.
  if (created == VK_ERROR_INCOMPATIBLE_DRIVER)
    return Error{ErrorCode::NoDevice, std::string(kNoDriver) + " (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER)",
                 static_cast<int>(created)};
  VKVOL_VK_CHECK(created);
  return instance;
}

Result<std::vector<Candidate>> candidates(VkInstance instance) {
  std::uint32_t count = 0;
  VKVOL_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  VKVOL_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));

  std::vector<Candidate> out;
  for (std::uint32_t i = 0; i < count; ++i) {
    Candidate c{devices[i], {}, 0, true, {}, 0};
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(devices[i], &props);
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(devices[i], &mem);
    c.info.index = static_cast<int>(i);
    c.info.name = props.deviceName;
    c.info.type = device_type_name(props.deviceType);
    c.info.api_version = version_text(props.apiVersion);
    c.info.max_image_dimension_3d = props.limits.maxImageDimension3D;
    c.info.max_image_array_layers = props.limits.maxImageArrayLayers;
    for (std::uint32_t h = 0; h < mem.memoryHeapCount; ++h)
      if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) c.info.device_local_bytes += mem.memoryHeaps[h].size;

    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
    vkGetPhysicalDeviceProperties2(devices[i], &props2);
    c.info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
    c.rank = type_rank(props.deviceType);

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
    vkGetPhysicalDeviceFeatures2(devices[i], &f2);
    std::uint32_t qcount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(devices[i], &qcount, nullptr);
    std::vector<VkQueueFamilyProperties> families(qcount);
    vkGetPhysicalDeviceQueueFamilyProperties(devices[i], &qcount, families.data());
    int family = -1;
    for (std::uint32_t q = 0; q < qcount; ++q)
      if ((families[q].queueFlags & VK_QUEUE_GRAPHICS_BIT) && (families[q].queueFlags & VK_QUEUE_COMPUTE_BIT)) {
        family = static_cast<int>(q);
        break;
      }
    if (props.apiVersion < VK_API_VERSION_1_3) {
      c.usable = false;
      c.why_not = "needs Vulkan 1.3, has " + c.info.api_version;
    } else if (!f13.dynamicRendering || !f13.synchronization2 || !f13.maintenance4) {
      c.usable = false;
      c.why_not = "lacks dynamicRendering, synchronization2 or maintenance4";
    } else if (family < 0) {
      c.usable = false;
      c.why_not = "has no graphics+compute queue";
    } else {
      c.queue_family = static_cast<std::uint32_t>(family);
    }
    out.push_back(std::move(c));
  }
  return out;
}

Result<Candidate> choose(std::vector<Candidate> all, std::string requested) {
  if (all.empty()) return make_error(ErrorCode::NoDevice, kNoDriver);
  if (requested.empty())
    if (const char* env = std::getenv("VKVOL_DEVICE")) requested = env;
  if (!requested.empty()) {
    const bool is_index = std::all_of(requested.begin(), requested.end(), [](unsigned char ch) { return std::isdigit(ch); });
    for (auto& c : all) {
      const bool match = is_index ? std::to_string(c.info.index) == requested
                                  : lower(c.info.name).find(lower(requested)) != std::string::npos;
      if (!match) continue;
      if (!c.usable) return make_error(ErrorCode::Unsupported, "device '" + c.info.name + "' " + c.why_not);
      return c;
    }
    std::string names;
    for (auto& c : all) names += (names.empty() ? "" : ", ") + std::to_string(c.info.index) + ": " + c.info.name;
    return make_error(ErrorCode::InvalidArgument, "no Vulkan device matches '" + requested + "' (have " + names + ")");
  }
  std::stable_sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.rank < b.rank; });
  for (auto& c : all)
    if (c.usable) return c;
  return make_error(ErrorCode::NoDevice, "no Vulkan device supports Vulkan 1.3 with dynamic rendering and "
                                         "synchronization2 (first: " + all.front().info.name + " " +
                                         all.front().why_not + ")");
}

}  // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                       VkDebugUtilsMessageTypeFlagsEXT,
                                                       const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* self = static_cast<Context*>(user);
  ++self->messages_;
  const std::string text = data && data->pMessage ? data->pMessage : "(no message)";
  if (self->on_message_)
    self->on_message_(text);
  else
    std::cerr << "vkvol: validation: " << text << "\n";
  return VK_FALSE;
}

Result<std::vector<DeviceInfo>> Context::enumerate_devices() {
  VKVOL_ASSIGN(VkInstance instance, create_instance(false, nullptr));
  auto all = candidates(instance);
  std::vector<DeviceInfo> out;
  if (all.ok())
    for (auto& c : *all) out.push_back(c.info);
  vkDestroyInstance(instance, nullptr);
  if (!all.ok()) return all.error();
  return out;
}

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
  std::unique_ptr<Context> ctx(new Context());
  ctx->on_message_ = options.on_validation_message;

  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = &Context::debug_callback;
  messenger_info.pUserData = ctx.get();

  VKVOL_ASSIGN(ctx->instance_, create_instance(options.validate, &messenger_info));
  if (options.validate) {
    auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(ctx->instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create_messenger) return make_error(ErrorCode::Unsupported, "vkCreateDebugUtilsMessengerEXT is unavailable");
    VKVOL_VK_CHECK(create_messenger(ctx->instance_, &messenger_info, nullptr, &ctx->messenger_));
  }

  VKVOL_ASSIGN(auto all, candidates(ctx->instance_));
  VKVOL_ASSIGN(Candidate chosen, choose(std::move(all), options.device));
  ctx->physical_device_ = chosen.handle;
  ctx->queue_family_ = chosen.queue_family;
  ctx->info_ = chosen.info;
  vkGetPhysicalDeviceProperties(chosen.handle, &ctx->properties_);
  vkGetPhysicalDeviceMemoryProperties(chosen.handle, &ctx->memory_properties_);

  std::uint32_t qcount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(chosen.handle, &qcount, nullptr);
  std::vector<VkQueueFamilyProperties> families(qcount);
  vkGetPhysicalDeviceQueueFamilyProperties(chosen.handle, &qcount, families.data());
  ctx->timestamps_supported_ = families[chosen.queue_family].timestampValidBits > 0 &&
                               ctx->properties_.limits.timestampComputeAndGraphics;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = chosen.queue_family;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;

  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = VK_TRUE;
  f13.synchronization2 = VK_TRUE;
  f13.maintenance4 = VK_TRUE;  // glslang's Vulkan 1.3 compute shaders declare LocalSizeId
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};

  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f2};
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  VKVOL_VK_CHECK(vkCreateDevice(chosen.handle, &device_info, nullptr, &ctx->device_));
  vkGetDeviceQueue(ctx->device_, chosen.queue_family, 0, &ctx->queue_);
  return ctx;
}

Result<std::unique_ptr<Context>> Context::adopt(VkInstance instance, VkPhysicalDevice physical_device,
                                                VkDevice device, VkQueue queue, std::uint32_t queue_family) {
  if (!instance || !physical_device || !device || !queue)
    return make_error(ErrorCode::InvalidArgument, "VulkanDevice: instance, physical_device, device and queue must be set");
  std::unique_ptr<Context> ctx(new Context());
  ctx->adopted_ = true;
  VKVOL_ASSIGN(auto all, candidates(instance));
  const auto it = std::find_if(all.begin(), all.end(), [&](const Candidate& c) { return c.handle == physical_device; });
  if (it == all.end())
    return make_error(ErrorCode::InvalidArgument, "VulkanDevice: physical_device is not one of the instance's devices");
  if (!it->usable) return make_error(ErrorCode::Unsupported, "VulkanDevice: device '" + it->info.name + "' " + it->why_not);
  std::uint32_t qcount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &qcount, nullptr);
  std::vector<VkQueueFamilyProperties> families(qcount);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &qcount, families.data());
  if (queue_family >= qcount || !(families[queue_family].queueFlags & VK_QUEUE_GRAPHICS_BIT) ||
      !(families[queue_family].queueFlags & VK_QUEUE_COMPUTE_BIT))
    return make_error(ErrorCode::InvalidArgument, "VulkanDevice: queue family " + std::to_string(queue_family) +
                                                      " does not exist or lacks graphics and compute");
  ctx->instance_ = instance;
  ctx->physical_device_ = physical_device;
  ctx->device_ = device;
  ctx->queue_ = queue;
  ctx->queue_family_ = queue_family;
  ctx->info_ = it->info;
  vkGetPhysicalDeviceProperties(physical_device, &ctx->properties_);
  vkGetPhysicalDeviceMemoryProperties(physical_device, &ctx->memory_properties_);
  ctx->timestamps_supported_ =
      families[queue_family].timestampValidBits > 0 && ctx->properties_.limits.timestampComputeAndGraphics;
  return ctx;
}

Context::~Context() {
  if (adopted_) return;  // the application's to destroy; every vkvol submission was waited for
  if (device_) {
    vkDeviceWaitIdle(device_);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

int Context::find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required) const {
  for (std::uint32_t i = 0; i < memory_properties_.memoryTypeCount; ++i)
    if ((type_bits & (1u << i)) && (memory_properties_.memoryTypes[i].propertyFlags & required) == required)
      return static_cast<int>(i);
  return -1;
}

}  // namespace vkvol::vk
