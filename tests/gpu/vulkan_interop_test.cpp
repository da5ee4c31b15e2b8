// vkvol inside a Vulkan application: the test is the application. It creates its own instance
// (validation with synchronization validation, its own messenger), device, queue and images, puts
// an Engine on them, has it render into its images with semaphores, reads them back itself and
// compares with Engine::render of the same frame.
#include <gtest/gtest.h>

#include <vulkan/vulkan.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <vector>

#include "test_support.h"
#include "test_volumes.h"
#include "vkvol/vulkan_interop.h"

namespace vkvol {
namespace {

#define APP_CHECK(call) ASSERT_EQ((call), VK_SUCCESS) << #call

std::atomic<int> g_app_messages{0};

VKAPI_ATTR VkBool32 VKAPI_CALL count_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  ++g_app_messages;
  ADD_FAILURE() << "validation (application's messenger): " << (data && data->pMessage ? data->pMessage : "");
  return VK_FALSE;
}

// The application's side: everything here is plain Vulkan, owned and destroyed by the test.
class App {
 public:
  void create() {
    VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger_info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger_info.pfnUserCallback = &count_message;
    VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT, &messenger_info};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &sync;
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_3;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, &features};
    info.pApplicationInfo = &app;
    info.enabledLayerCount = 1;
    info.ppEnabledLayerNames = &layer;
    info.enabledExtensionCount = 1;
    info.ppEnabledExtensionNames = &extension;
    APP_CHECK(vkCreateInstance(&info, nullptr, &instance));
    auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    ASSERT_NE(create_messenger, nullptr);
    APP_CHECK(create_messenger(instance, &messenger_info, nullptr, &this->messenger));

    std::uint32_t count = 0;
    APP_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    APP_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
    for (VkPhysicalDevice d : devices) {
      VkPhysicalDeviceProperties p;
      vkGetPhysicalDeviceProperties(d, &p);
      if (p.apiVersion >= VK_API_VERSION_1_3) physical = d;
    }
    ASSERT_NE(physical, VK_NULL_HANDLE) << "no Vulkan 1.3 device";
    std::uint32_t qcount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &qcount, nullptr);
    std::vector<VkQueueFamilyProperties> families(qcount);
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &qcount, families.data());
    while (family < qcount && !(families[family].queueFlags & VK_QUEUE_GRAPHICS_BIT)) ++family;
    ASSERT_LT(family, qcount);
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    q.queueFamilyIndex = family;
    q.queueCount = 1;
    q.pQueuePriorities = &priority;
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = f13.synchronization2 = f13.maintenance4 = VK_TRUE;
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
    VkDeviceCreateInfo dinfo{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f2};
    dinfo.queueCreateInfoCount = 1;
    dinfo.pQueueCreateInfos = &q;
    APP_CHECK(vkCreateDevice(physical, &dinfo, nullptr, &device));
    vkGetDeviceQueue(device, family, 0, &queue);
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.queueFamilyIndex = family;
    APP_CHECK(vkCreateCommandPool(device, &pool_info, nullptr, &pool));
  }

  void destroy() {
    if (device) {
      vkDeviceWaitIdle(device);
      for (VkSemaphore s : semaphores) vkDestroySemaphore(device, s, nullptr);
      for (VkImage i : images) vkDestroyImage(device, i, nullptr);
      for (VkBuffer b : buffers) vkDestroyBuffer(device, b, nullptr);
      for (VkDeviceMemory m : memories) vkFreeMemory(device, m, nullptr);
      if (pool) vkDestroyCommandPool(device, pool, nullptr);
      vkDestroyDevice(device, nullptr);
    }
    if (messenger) {
      auto destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
      destroy_messenger(instance, messenger, nullptr);
    }
    if (instance) vkDestroyInstance(instance, nullptr);
  }

  VkDeviceMemory bind(VkMemoryRequirements req, VkMemoryPropertyFlags flags) {
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(physical, &mem);
    std::uint32_t type = 0;
    while (type < mem.memoryTypeCount &&
           !((req.memoryTypeBits & (1u << type)) && (mem.memoryTypes[type].propertyFlags & flags) == flags))
      ++type;
    VkMemoryAllocateInfo a{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    a.allocationSize = req.size;
    a.memoryTypeIndex = type;
    VkDeviceMemory m = VK_NULL_HANDLE;
    EXPECT_EQ(vkAllocateMemory(device, &a, nullptr, &m), VK_SUCCESS);
    memories.push_back(m);
    return m;
  }

  VkImage image(VkFormat format, int w, int h) {
    VkImageCreateInfo i{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    i.imageType = VK_IMAGE_TYPE_2D;
    i.format = format;
    i.extent = {std::uint32_t(w), std::uint32_t(h), 1};
    i.mipLevels = i.arrayLayers = 1;
    i.samples = VK_SAMPLE_COUNT_1_BIT;
    i.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    VkImage img = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateImage(device, &i, nullptr, &img), VK_SUCCESS);
    images.push_back(img);
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device, img, &req);
    EXPECT_EQ(vkBindImageMemory(device, img, bind(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT), 0), VK_SUCCESS);
    return img;
  }

  VkSemaphore semaphore() {
    VkSemaphoreCreateInfo s{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore sem = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateSemaphore(device, &s, nullptr, &sem), VK_SUCCESS);
    semaphores.push_back(sem);
    return sem;
  }

  // Signals `sem` from an empty submission, as a swapchain acquire would.
  void signal(VkSemaphore sem) {
    VkSemaphoreSubmitInfo s{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    s.semaphore = sem;
    s.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.signalSemaphoreInfoCount = 1;
    submit.pSignalSemaphoreInfos = &s;
    EXPECT_EQ(vkQueueSubmit2(queue, 1, &submit, VK_NULL_HANDLE), VK_SUCCESS);
  }

  // Waits for `after` (when set), copies `img` (in TRANSFER_SRC_OPTIMAL) into host memory.
  std::vector<std::byte> read(VkImage img, int w, int h, std::size_t pixel_bytes, VkSemaphore after) {
    const VkDeviceSize bytes = VkDeviceSize(w) * h * pixel_bytes;
    VkBufferCreateInfo b{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    b.size = bytes;
    b.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateBuffer(device, &b, nullptr, &buffer), VK_SUCCESS);
    buffers.push_back(buffer);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, buffer, &req);
    VkDeviceMemory m = bind(req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    EXPECT_EQ(vkBindBufferMemory(device, buffer, m, 0), VK_SUCCESS);

    VkCommandBufferAllocateInfo a{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    a.commandPool = pool;
    a.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    a.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    EXPECT_EQ(vkAllocateCommandBuffers(device, &a, &cmd), VK_SUCCESS);
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    EXPECT_EQ(vkBeginCommandBuffer(cmd, &begin), VK_SUCCESS);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {std::uint32_t(w), std::uint32_t(h), 1};
    vkCmdCopyImageToBuffer(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
    VkMemoryBarrier2 to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    to_host.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    to_host.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    to_host.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
    to_host.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &to_host;
    vkCmdPipelineBarrier2(cmd, &dep);
    EXPECT_EQ(vkEndCommandBuffer(cmd), VK_SUCCESS);
    VkCommandBufferSubmitInfo c{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    c.commandBuffer = cmd;
    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = after;
    wait.stageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &c;
    if (after) {
      submit.waitSemaphoreInfoCount = 1;
      submit.pWaitSemaphoreInfos = &wait;
    }
    EXPECT_EQ(vkQueueSubmit2(queue, 1, &submit, VK_NULL_HANDLE), VK_SUCCESS);
    EXPECT_EQ(vkQueueWaitIdle(queue), VK_SUCCESS);
    std::vector<std::byte> out(bytes);
    void* mapped = nullptr;
    EXPECT_EQ(vkMapMemory(device, m, 0, bytes, 0, &mapped), VK_SUCCESS);
    std::memcpy(out.data(), mapped, bytes);
    vkUnmapMemory(device, m);
    vkFreeCommandBuffers(device, pool, 1, &cmd);
    return out;
  }

  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  VkCommandPool pool = VK_NULL_HANDLE;
  std::vector<VkSemaphore> semaphores;
  std::vector<VkImage> images;
  std::vector<VkBuffer> buffers;
  std::vector<VkDeviceMemory> memories;
};

TEST(VulkanInterop, RendersIntoTheApplicationsImageOnItsOwnDevice) {
  g_app_messages = 0;
  App app;
  app.create();
  ASSERT_FALSE(testing::Test::HasFatalFailure());
  {
    auto created = create_engine({app.instance, app.physical, app.device, app.queue, app.family});
    ASSERT_TRUE(created.ok()) << created.error().message;
    Engine engine = std::move(created).value();
    const Volume volume = test::smooth_blobs(24);
    ASSERT_TRUE(engine.set_volume(volume).ok());
    RenderSettings settings;
    settings.width = 40;
    settings.height = 30;
    settings.slices = 48;
    settings.technique = Technique::HalfAngle;
    settings.precision = Precision::Float32;
    settings.background = {0.1, 0.2, 0.3, 1.0};
    const Camera camera = Camera::fit(volume.bounds(), {0.3, -0.4, -1.0}, Projection::Perspective, 40.0 / 30.0);
    const Light light = camera_key_light();
    const TransferFunction tf = test::ramp_tf(0.6, 0.1);
    auto expected = engine.render(tf, camera, {&light, 1}, settings);
    ASSERT_TRUE(expected.ok()) << expected.error().message;

    // Into an image of the application's, left ready for its copy to the host.
    auto to_image = [&](VkImage image, VkFormat format, int width, VkSemaphore wait, VkSemaphore signal) {
      return render_to_image(engine, tf, camera, {&light, 1}, settings,
                             {image, format, width, 30, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                              wait, signal});
    };

    // A float image, after an "acquire" semaphore, signalling when written.
    const VkImage float_image = app.image(VK_FORMAT_R32G32B32A32_SFLOAT, 40, 30);
    const VkSemaphore acquired = app.semaphore(), rendered = app.semaphore();
    app.signal(acquired);
    const auto r = to_image(float_image, VK_FORMAT_R32G32B32A32_SFLOAT, 40, acquired, rendered);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const auto floats = app.read(float_image, 40, 30, 16, rendered);
    double max_diff = 0.0;
    for (std::size_t i = 0; i < expected->rgba.size(); ++i) {
      float v;
      std::memcpy(&v, floats.data() + 4 * i, 4);
      max_diff = std::max(max_diff, std::abs(double(v) - double(expected->rgba[i])));
    }
    std::printf("float image vs Engine::render: max difference %.2e\n", max_diff);
    EXPECT_LT(max_diff, 1e-6) << "the same frame, composited on the device instead of the host";

    // An 8-bit unorm image without semaphores: the frame quantised.
    const VkImage bytes_image = app.image(VK_FORMAT_R8G8B8A8_UNORM, 40, 30);
    const auto r8 = to_image(bytes_image, VK_FORMAT_R8G8B8A8_UNORM, 40, VK_NULL_HANDLE, VK_NULL_HANDLE);
    ASSERT_TRUE(r8.ok()) << r8.error().message;
    const auto bytes = app.read(bytes_image, 40, 30, 4, VK_NULL_HANDLE);
    int worst = 0;
    for (std::size_t i = 0; i < expected->rgba.size(); ++i) {
      const int want = int(std::lround(std::clamp(double(expected->rgba[i]), 0.0, 1.0) * 255.0));
      worst = std::max(worst, std::abs(int(std::to_integer<std::uint8_t>(bytes[i])) - want));
    }
    EXPECT_LE(worst, 1);

    // Supersampling averages on the host: refused for a device image, before anything renders.
    RenderSettings supersampled = settings;
    supersampled.supersample = 2;
    const auto refused = render_to_image(engine, tf, camera, {&light, 1}, supersampled,
                                         {float_image, VK_FORMAT_R32G32B32A32_SFLOAT, 40, 30, VK_IMAGE_LAYOUT_UNDEFINED,
                                          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_NULL_HANDLE, VK_NULL_HANDLE});
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().code, ErrorCode::InvalidArgument);

    // The engine's own frames carry on (replayed: the output pass left the eye buffer as a frame does).
    RenderStats stats;
    auto again = engine.render(tf, camera, {&light, 1}, settings, &stats);
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_TRUE(stats.replayed);
    EXPECT_EQ(compare_images(*again, *expected).rmse, 0.0);

    // A target of the wrong size is refused before anything is submitted.
    const auto wrong = to_image(bytes_image, VK_FORMAT_R8G8B8A8_UNORM, 41, VK_NULL_HANDLE, VK_NULL_HANDLE);
    ASSERT_FALSE(wrong.ok());
    EXPECT_NE(wrong.error().message.find("settings ask for 40x30"), std::string::npos) << wrong.error().message;
  }  // the engine goes first: it destroys only its own objects, on the application's device
  app.destroy();
  EXPECT_EQ(g_app_messages.load(), 0);
}

TEST(VulkanInterop, RefusesAnIncompleteDevice) {
  const auto r = create_engine({});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace vkvol
