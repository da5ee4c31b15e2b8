#include "view/window.h"

#if VKVOL_HAVE_WINDOW

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <thread>

#include "vkvol/vulkan_interop.h"

namespace vkvol::cli::view {
namespace {

std::string vk_text(VkResult r) { return "VkResult " + std::to_string(int(r)); }

#define VIEW_CHECK(call)                                                                          \
  do {                                                                                            \
    const VkResult view_result_ = (call);                                                         \
    if (view_result_ != VK_SUCCESS)                                                               \
      return make_error(ErrorCode::Vulkan, std::string(#call) + " failed: " + vk_text(view_result_)); \
  } while (0)

std::atomic<std::uint64_t> g_messages{0};

// Whether a press at (x, y) belongs to the panel: over one of Dear ImGui's windows as last drawn
// (a drop-down included), or wanted by it. WantCaptureMouse alone lags a frame behind a cursor
// that jumps onto the panel and presses in the same batch of events.
bool panel_takes(double x, double y) {
  if (ImGui::GetIO().WantCaptureMouse) return true;
  for (const ImGuiWindow* w : ImGui::GetCurrentContext()->Windows)
    if (w->WasActive && !w->Hidden && w->Rect().Contains(ImVec2(float(x), float(y)))) return true;
  return false;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  ++g_messages;
  std::cerr << "vkvol: validation: " << (data && data->pMessage ? data->pMessage : "") << "\n";
  return VK_FALSE;
}

class GlfwWindow final : public Window {
 public:
  ~GlfwWindow() override;
  Result<void> create(const WindowOptions& options);

  Engine& engine() override { return *engine_; }
  std::vector<InputEvent> poll(double timeout_s, double now_ms, bool record_input) override;
  Result<std::optional<Image>> render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                                      const RenderSettings& settings, bool readback, RenderStats* stats) override;
  Result<void> present(const std::function<void()>& ui) override;
  void set_title(const std::string& title) override { glfwSetWindowTitle(window_, title.c_str()); }
  Result<void> resize(int width, int height) override;
  void minimize(bool minimized) override {
    if (minimized) glfwIconifyWindow(window_);
    else glfwRestoreWindow(window_);
  }
  bool close_requested() const override { return glfwWindowShouldClose(window_); }
  int swapchain_recreations() const override { return recreations_; }
  std::uint64_t validation_messages() const override { return g_messages.load(); }

 private:
  Result<void> pick_device(const std::string& wanted);
  Result<void> create_swapchain();
  Result<void> create_panel_renderer();
  Result<void> ensure_framebuffers();
  Result<void> submit_once(const std::function<void(VkCommandBuffer)>& record);
  void destroy_swapchain();
  Result<void> ensure_frame_image(int width, int height);
  Result<std::uint32_t> memory_type(std::uint32_t bits, VkMemoryPropertyFlags flags) const;
  void push(InputEvent e);
  void flush_move();

  static GlfwWindow* self(GLFWwindow* w) { return static_cast<GlfwWindow*>(glfwGetWindowUserPointer(w)); }

  GLFWwindow* window_ = nullptr;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t family_ = 0;
  std::optional<Engine> engine_;

  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat swap_format_ = VK_FORMAT_UNDEFINED;
  VkExtent2D extent_{};
  std::vector<VkImage> swap_images_;
  std::vector<VkSemaphore> present_ready_;  // one per swapchain image: a present may still wait on it
  std::vector<VkImageView> swap_views_;
  std::vector<VkFramebuffer> framebuffers_;  // the panel's pass over each swapchain image
  bool swapchain_stale_ = false;
  int recreations_ = 0;

  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkSemaphore acquired_ = VK_NULL_HANDLE, rendered_ = VK_NULL_HANDLE, blitted_ = VK_NULL_HANDLE;
  bool blitted_pending_ = false;  // blitted_ signalled and not yet waited on by a render
  bool rendered_pending_ = false;  // rendered_ signalled and not yet waited on by a present
  bool has_frame_ = false;         // frame_ holds a finished render

  // The panel: Dear ImGui's GLFW input and Vulkan drawing, in a render pass over the swapchain
  // image after the blit.
  bool imgui_context_ = false, imgui_glfw_ = false, imgui_vulkan_ = false;
  VkRenderPass panel_pass_ = VK_NULL_HANDLE;
  VkDescriptorPool panel_descriptors_ = VK_NULL_HANDLE;

  // The frame the engine renders into (32-bit float: the exact values of Engine::render) and a
  // host buffer for reading it back.
  VkImage frame_ = VK_NULL_HANDLE;
  VkDeviceMemory frame_memory_ = VK_NULL_HANDLE;
  VkBuffer readback_ = VK_NULL_HANDLE;
  VkDeviceMemory readback_memory_ = VK_NULL_HANDLE;
  int frame_w_ = 0, frame_h_ = 0;
  VkFilter blit_filter_ = VK_FILTER_NEAREST;

  // Input gathered by the callbacks.
  bool recording_ = false;
  double now_ms_ = 0.0;
  std::vector<InputEvent> input_;
  std::optional<InputEvent> pending_move_;
  double cursor_x_ = 0.0, cursor_y_ = 0.0;
};

constexpr VkFormat kFrameFormat = VK_FORMAT_R32G32B32A32_SFLOAT;

void GlfwWindow::push(InputEvent e) {
  if (!recording_) return;
  flush_move();
  e.t_ms = now_ms_;
  input_.push_back(e);
}

void GlfwWindow::flush_move() {
  if (pending_move_) input_.push_back(*pending_move_);
  pending_move_.reset();
}

Result<void> GlfwWindow::create(const WindowOptions& options) {
  glfwSetErrorCallback([](int, const char*) {});  // errors are reported where they matter, once
  if (!glfwInit()) {
    const char* display = std::getenv("DISPLAY");
    return make_error(ErrorCode::Unsupported,
                      std::string("vkvol view: cannot open a window: ") +
                          (display && *display ? "no display at DISPLAY=" + std::string(display)
                                               : std::string("no display (DISPLAY is not set)")) +
                          "; run under a display or xvfb-run, or replay with --offscreen");
  }
  if (!glfwVulkanSupported())
    return make_error(ErrorCode::Unsupported, "vkvol view: the Vulkan loader cannot present to this display");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!window_) return make_error(ErrorCode::Unsupported, "vkvol view: cannot create a window on this display");
  glfwSetWindowUserPointer(window_, this);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  imgui_context_ = true;
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's directory
  ImGui::StyleColorsDark();
  // The swapchain is sRGB, so what the panel draws is taken as linear and encoded: its style's
  // colours, written for an sRGB target, are decoded once here to look as designed.
  for (ImVec4& c : ImGui::GetStyle().Colors)
    for (float* channel : {&c.x, &c.y, &c.z})
      *channel = *channel <= 0.04045f ? *channel / 12.92f : std::pow((*channel + 0.055f) / 1.055f, 2.4f);
  imgui_glfw_ = ImGui_ImplGlfw_InitForVulkan(window_, false);  // the callbacks below forward to it

  // Every input goes to the panel first; what it takes (a click on a widget, typing in a field)
  // is not the view's.
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
    ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
    GlfwWindow* s = self(w);
    if (action == GLFW_PRESS && panel_takes(s->cursor_x_, s->cursor_y_)) return;
    InputEvent e;
    e.type = action == GLFW_PRESS ? InputEvent::Type::Press : InputEvent::Type::Release;
    e.button = button == GLFW_MOUSE_BUTTON_RIGHT ? Button::Right
               : button == GLFW_MOUSE_BUTTON_MIDDLE ? Button::Middle
                                                    : Button::Left;
    e.shift = (mods & GLFW_MOD_SHIFT) != 0;
    // Where the cursor was when the button went down, not where it is when the events are read.
    e.x = s->cursor_x_;
    e.y = s->cursor_y_;
    s->push(e);
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
    GlfwWindow* s = self(w);
    s->cursor_x_ = x;
    s->cursor_y_ = y;
    if (!s->recording_) return;
    InputEvent e;
    e.type = InputEvent::Type::Move;
    e.t_ms = s->now_ms_;
    e.x = x;
    e.y = y;
    s->pending_move_ = e;
  });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double dx, double dy) {
    ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
    if (panel_takes(self(w)->cursor_x_, self(w)->cursor_y_)) return;
    InputEvent e;
    e.type = InputEvent::Type::Scroll;
    e.scroll = dy;
    self(w)->push(e);
  });
  glfwSetCharCallback(window_, [](GLFWwindow* w, unsigned int c) {
    ImGui_ImplGlfw_CharCallback(w, c);
    if (ImGui::GetIO().WantCaptureKeyboard) return;
    static const std::string kKeys = "123456tp+-srqh";
    char k = char(c < 128 ? std::tolower(int(c)) : 0);
    if (k == '=') k = '+';  // the unshifted "+" key
    if (k == 0 || kKeys.find(k) == std::string::npos) return;
    InputEvent e;
    e.type = InputEvent::Type::Key;
    e.key = std::string(1, k);
    self(w)->push(e);
  });
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
    ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
    if (ImGui::GetIO().WantCaptureKeyboard) return;
    if (key == GLFW_KEY_ESCAPE && action == GLFW_PRESS) {
      InputEvent e;
      e.type = InputEvent::Type::Key;
      e.key = "q";
      self(w)->push(e);
    }
  });
  glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int width, int height) {
    GlfwWindow* s = self(w);
    s->swapchain_stale_ = true;
    if (width <= 0 || height <= 0) return;  // minimised: the iconify callback says so
    InputEvent e;
    e.type = InputEvent::Type::Resize;
    e.width = width;
    e.height = height;
    s->push(e);
  });
  glfwSetWindowIconifyCallback(window_, [](GLFWwindow* w, int iconified) {
    InputEvent e;
    e.type = iconified ? InputEvent::Type::Minimize : InputEvent::Type::Restore;
    self(w)->push(e);
  });
  glfwSetWindowCloseCallback(window_, [](GLFWwindow* w) {
    InputEvent e;
    e.type = InputEvent::Type::Close;
    self(w)->push(e);
  });

  // The instance: what GLFW needs to present, and validation when asked.
  std::uint32_t glfw_count = 0;
  const char** glfw_extensions = glfwGetRequiredInstanceExtensions(&glfw_count);
  std::vector<const char*> extensions(glfw_extensions, glfw_extensions + glfw_count);
  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = &on_message;
  VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT, &messenger_info};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = &sync;
  const char* layer = "VK_LAYER_KHRONOS_validation";
  if (options.validate) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "vkvol view";
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, options.validate ? &features : nullptr};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = options.validate ? 1 : 0;
  info.ppEnabledLayerNames = &layer;
  info.enabledExtensionCount = std::uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  if (const VkResult r = vkCreateInstance(&info, nullptr, &instance_); r != VK_SUCCESS)
    return make_error(ErrorCode::NoDevice, "vkvol view: cannot create a Vulkan instance for a window (" + vk_text(r) +
                                               (options.validate ? "; are the validation layers installed?)" : ")"));
  if (options.validate) {
    auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create_messenger) return make_error(ErrorCode::Vulkan, "vkvol view: no vkCreateDebugUtilsMessengerEXT");
    VIEW_CHECK(create_messenger(instance_, &messenger_info, nullptr, &messenger_));
  }
  VIEW_CHECK(glfwCreateWindowSurface(instance_, window_, nullptr, &surface_));
  VKVOL_TRY(pick_device(options.device));

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  q.queueFamilyIndex = family_;
  q.queueCount = 1;
  q.pQueuePriorities = &priority;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = f13.synchronization2 = f13.maintenance4 = VK_TRUE;
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
  const char* swapchain_extension = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
  VkDeviceCreateInfo dinfo{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f2};
  dinfo.queueCreateInfoCount = 1;
  dinfo.pQueueCreateInfos = &q;
  dinfo.enabledExtensionCount = 1;
  dinfo.ppEnabledExtensionNames = &swapchain_extension;
  VIEW_CHECK(vkCreateDevice(physical_, &dinfo, nullptr, &device_));
  vkGetDeviceQueue(device_, family_, 0, &queue_);
  VKVOL_ASSIGN(Engine engine, create_engine(VulkanDevice{instance_, physical_, device_, queue_, family_}));
  engine_.emplace(std::move(engine));

  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = family_;
  VIEW_CHECK(vkCreateCommandPool(device_, &pool_info, nullptr, &pool_));
  VkCommandBufferAllocateInfo a{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  a.commandPool = pool_;
  a.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  a.commandBufferCount = 1;
  VIEW_CHECK(vkAllocateCommandBuffers(device_, &a, &cmd_));
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VIEW_CHECK(vkCreateFence(device_, &fence_info, nullptr, &fence_));
  VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  for (VkSemaphore* s : {&acquired_, &rendered_, &blitted_}) VIEW_CHECK(vkCreateSemaphore(device_, &sem, nullptr, s));

  VkFormatProperties frame_props;
  vkGetPhysicalDeviceFormatProperties(physical_, kFrameFormat, &frame_props);
  if (!(frame_props.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_SRC_BIT))
    return make_error(ErrorCode::Vulkan, "vkvol view: the device cannot blit from R32G32B32A32_SFLOAT images");
  // A frame smaller than the window (interactive) is scaled up smoothly where the device filters floats.
  if (frame_props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT)
    blit_filter_ = VK_FILTER_LINEAR;
  VKVOL_TRY(create_swapchain());
  return create_panel_renderer();
}

Result<void> GlfwWindow::submit_once(const std::function<void(VkCommandBuffer)>& record) {
  VIEW_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VIEW_CHECK(vkBeginCommandBuffer(cmd_, &begin));
  record(cmd_);
  VIEW_CHECK(vkEndCommandBuffer(cmd_));
  VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cmd_info.commandBuffer = cmd_;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &cmd_info;
  VIEW_CHECK(vkQueueSubmit2(queue_, 1, &submit, fence_));
  VIEW_CHECK(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX));
  VIEW_CHECK(vkResetFences(device_, 1, &fence_));
  return {};
}

Result<void> GlfwWindow::create_panel_renderer() {
  if (swap_format_ == VK_FORMAT_UNDEFINED)
    return make_error(ErrorCode::Vulkan, "vkvol view: the window opened minimised; there is no swapchain to draw on");
  // Drawn after the blit, over it: the attachment is loaded, and left ready to present.
  VkAttachmentDescription attachment{};
  attachment.format = swap_format_;
  attachment.samples = VK_SAMPLE_COUNT_1_BIT;
  attachment.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachment.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachment.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachment.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  attachment.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &ref;
  VkSubpassDependency after_blit{};
  after_blit.srcSubpass = VK_SUBPASS_EXTERNAL;
  after_blit.dstSubpass = 0;
  after_blit.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  after_blit.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  after_blit.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  after_blit.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rp.attachmentCount = 1;
  rp.pAttachments = &attachment;
  rp.subpassCount = 1;
  rp.pSubpasses = &subpass;
  rp.dependencyCount = 1;
  rp.pDependencies = &after_blit;
  VIEW_CHECK(vkCreateRenderPass(device_, &rp, nullptr, &panel_pass_));

  const VkDescriptorPoolSize sizes{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};
  VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dp.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  dp.maxSets = 16;
  dp.poolSizeCount = 1;
  dp.pPoolSizes = &sizes;
  VIEW_CHECK(vkCreateDescriptorPool(device_, &dp, nullptr, &panel_descriptors_));

  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = instance_;
  info.PhysicalDevice = physical_;
  info.Device = device_;
  info.QueueFamily = family_;
  info.Queue = queue_;
  info.DescriptorPool = panel_descriptors_;
  info.MinImageCount = std::max<std::uint32_t>(2, std::uint32_t(swap_images_.size()));
  info.ImageCount = std::max<std::uint32_t>(2, std::uint32_t(swap_images_.size()));
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  if (!ImGui_ImplVulkan_Init(&info, panel_pass_)) return make_error(ErrorCode::Vulkan, "vkvol view: the panel's renderer failed to start");
  imgui_vulkan_ = true;
  VKVOL_TRY(submit_once([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); }));
  ImGui_ImplVulkan_DestroyFontUploadObjects();
  return {};
}

Result<void> GlfwWindow::pick_device(const std::string& wanted) {
  std::uint32_t count = 0;
  VIEW_CHECK(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  VIEW_CHECK(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));
  std::string seen;
  for (std::uint32_t i = 0; i < count; ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    seen += (seen.empty() ? "" : ", ") + std::string(p.deviceName);
    if (!wanted.empty() && wanted != std::to_string(i) && std::string(p.deviceName).find(wanted) == std::string::npos)
      continue;
    if (p.apiVersion < VK_API_VERSION_1_3) continue;
    std::uint32_t qcount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(devices[i], &qcount, nullptr);
    std::vector<VkQueueFamilyProperties> families(qcount);
    vkGetPhysicalDeviceQueueFamilyProperties(devices[i], &qcount, families.data());
    for (std::uint32_t f = 0; f < qcount; ++f) {
      VkBool32 present = VK_FALSE;
      VIEW_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(devices[i], f, surface_, &present));
      const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
      if (present && (families[f].queueFlags & need) == need) {
        physical_ = devices[i];
        family_ = f;
        return {};
      }
    }
  }
  return make_error(ErrorCode::NoDevice, "vkvol view: no Vulkan 1.3 device" +
                                             (wanted.empty() ? std::string() : " matching '" + wanted + "'") +
                                             " can present to this window (devices: " + (seen.empty() ? "none" : seen) + ")");
}

Result<void> GlfwWindow::create_swapchain() {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  if (w <= 0 || h <= 0) return {};  // minimised: made again once there is something to show
  VkSurfaceCapabilitiesKHR caps;
  VIEW_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps));
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  if ((caps.supportedUsageFlags & usage) != usage)
    return make_error(ErrorCode::Vulkan, "vkvol view: the swapchain's images cannot be blitted to and drawn on");
  std::uint32_t count = 0;
  VIEW_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  VIEW_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &count, formats.data()));
  if (formats.empty()) return make_error(ErrorCode::Vulkan, "vkvol view: the surface offers no format");
  // sRGB so the blit encodes the linear frame as the PNG writer does; else the first offered.
  VkSurfaceFormatKHR chosen = formats.front();
  for (const VkSurfaceFormatKHR& f : formats)
    if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
        f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
      chosen = f;
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == 0xFFFFFFFFu) extent = {std::uint32_t(w), std::uint32_t(h)};
  extent.width = std::clamp(extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
  extent.height = std::clamp(extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  if (extent.width == 0 || extent.height == 0) return {};
  std::uint32_t images = caps.minImageCount + 1;
  if (caps.maxImageCount > 0) images = std::min(images, caps.maxImageCount);

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface_;
  info.minImageCount = images;
  info.imageFormat = chosen.format;
  info.imageColorSpace = chosen.colorSpace;
  info.imageExtent = extent;
  info.imageArrayLayers = 1;
  info.imageUsage = usage;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  if (!(caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR))
    info.compositeAlpha = VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
  // A viewer draws only when something changed, so the last image presented must be the one on
  // screen: IMMEDIATE or MAILBOX where offered (a FIFO queue may hold the last image back until
  // the next present, as Mesa's X11 presentation does), else FIFO, which every device has.
  std::uint32_t mode_count = 0;
  VIEW_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(physical_, surface_, &mode_count, nullptr));
  std::vector<VkPresentModeKHR> modes(mode_count);
  VIEW_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(physical_, surface_, &mode_count, modes.data()));
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;
  for (VkPresentModeKHR wanted : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
    if (std::find(modes.begin(), modes.end(), wanted) != modes.end()) info.presentMode = wanted;
  info.clipped = VK_TRUE;
  info.oldSwapchain = swapchain_;
  if (panel_pass_ && chosen.format != swap_format_)
    return make_error(ErrorCode::Vulkan, "vkvol view: the window's new swapchain changed its format");
  VkSwapchainKHR made = VK_NULL_HANDLE;
  VIEW_CHECK(vkCreateSwapchainKHR(device_, &info, nullptr, &made));
  destroy_swapchain();
  swapchain_ = made;
  swap_format_ = chosen.format;
  extent_ = extent;
  VIEW_CHECK(vkGetSwapchainImagesKHR(device_, swapchain_, &count, nullptr));
  swap_images_.resize(count);
  VIEW_CHECK(vkGetSwapchainImagesKHR(device_, swapchain_, &count, swap_images_.data()));
  VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  present_ready_.assign(count, VK_NULL_HANDLE);
  for (VkSemaphore& s : present_ready_) VIEW_CHECK(vkCreateSemaphore(device_, &sem, nullptr, &s));
  for (VkImage image : swap_images_) {
    VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    v.image = image;
    v.viewType = VK_IMAGE_VIEW_TYPE_2D;
    v.format = swap_format_;
    v.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    VIEW_CHECK(vkCreateImageView(device_, &v, nullptr, &view));
    swap_views_.push_back(view);
  }
  swapchain_stale_ = false;
  return {};
}

void GlfwWindow::destroy_swapchain() {
  if (!device_) return;
  vkDeviceWaitIdle(device_);  // every present and blit of the old chain has finished
  for (VkSemaphore s : present_ready_) vkDestroySemaphore(device_, s, nullptr);
  present_ready_.clear();
  for (VkFramebuffer f : framebuffers_) vkDestroyFramebuffer(device_, f, nullptr);
  framebuffers_.clear();
  for (VkImageView v : swap_views_) vkDestroyImageView(device_, v, nullptr);
  swap_views_.clear();
  if (swapchain_) vkDestroySwapchainKHR(device_, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
  swap_images_.clear();
}

Result<std::uint32_t> GlfwWindow::memory_type(std::uint32_t bits, VkMemoryPropertyFlags flags) const {
  VkPhysicalDeviceMemoryProperties mem;
  vkGetPhysicalDeviceMemoryProperties(physical_, &mem);
  for (std::uint32_t t = 0; t < mem.memoryTypeCount; ++t)
    if ((bits & (1u << t)) && (mem.memoryTypes[t].propertyFlags & flags) == flags) return t;
  return make_error(ErrorCode::Vulkan, "vkvol view: no suitable memory type");
}

Result<void> GlfwWindow::ensure_frame_image(int width, int height) {
  if (frame_ && frame_w_ == width && frame_h_ == height) return {};
  VIEW_CHECK(vkDeviceWaitIdle(device_));
  if (frame_) vkDestroyImage(device_, frame_, nullptr);
  if (frame_memory_) vkFreeMemory(device_, frame_memory_, nullptr);
  if (readback_) vkDestroyBuffer(device_, readback_, nullptr);
  if (readback_memory_) vkFreeMemory(device_, readback_memory_, nullptr);
  frame_ = VK_NULL_HANDLE;
  frame_memory_ = readback_memory_ = VK_NULL_HANDLE;
  readback_ = VK_NULL_HANDLE;
  frame_w_ = frame_h_ = 0;

  VkImageCreateInfo i{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  i.imageType = VK_IMAGE_TYPE_2D;
  i.format = kFrameFormat;
  i.extent = {std::uint32_t(width), std::uint32_t(height), 1};
  i.mipLevels = i.arrayLayers = 1;
  i.samples = VK_SAMPLE_COUNT_1_BIT;
  i.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  VIEW_CHECK(vkCreateImage(device_, &i, nullptr, &frame_));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device_, frame_, &req);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  VKVOL_ASSIGN(alloc.memoryTypeIndex, memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT));
  VIEW_CHECK(vkAllocateMemory(device_, &alloc, nullptr, &frame_memory_));
  VIEW_CHECK(vkBindImageMemory(device_, frame_, frame_memory_, 0));

  VkBufferCreateInfo b{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  b.size = VkDeviceSize(width) * VkDeviceSize(height) * 16;
  b.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  VIEW_CHECK(vkCreateBuffer(device_, &b, nullptr, &readback_));
  vkGetBufferMemoryRequirements(device_, readback_, &req);
  alloc.allocationSize = req.size;
  VKVOL_ASSIGN(alloc.memoryTypeIndex,
               memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT));
  VIEW_CHECK(vkAllocateMemory(device_, &alloc, nullptr, &readback_memory_));
  VIEW_CHECK(vkBindBufferMemory(device_, readback_, readback_memory_, 0));
  frame_w_ = width;
  frame_h_ = height;
  return {};
}

std::vector<InputEvent> GlfwWindow::poll(double timeout_s, double now_ms, bool record_input) {
  recording_ = record_input;
  now_ms_ = now_ms;
  if (timeout_s > 0.0) glfwWaitEventsTimeout(timeout_s);
  else glfwPollEvents();
  flush_move();
  std::vector<InputEvent> out;
  out.swap(input_);
  return out;
}

Result<void> GlfwWindow::resize(int width, int height) {
  glfwSetWindowSize(window_, width, height);
  // The window system answers asynchronously; a replay must not draw the old size.
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    glfwPollEvents();
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    if (w == width && h == height) return {};
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(5))
      return make_error(ErrorCode::Vulkan, "vkvol view: the window system did not resize the window to " +
                                                    std::to_string(width) + "x" + std::to_string(height) + " (it is " +
                                                    std::to_string(w) + "x" + std::to_string(h) + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

Result<std::optional<Image>> GlfwWindow::render(const TransferFunction& tf, const Camera& camera,
                                                std::span<const Light> lights, const RenderSettings& settings,
                                                bool readback, RenderStats* stats) {
  VKVOL_TRY(ensure_frame_image(settings.width, settings.height));
  // The previous present's blit read this image: the write waits for it.
  VulkanImageTarget target{frame_, kFrameFormat, settings.width, settings.height, VK_IMAGE_LAYOUT_UNDEFINED,
                           VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, blitted_pending_ ? blitted_ : VK_NULL_HANDLE,
                           readback ? VK_NULL_HANDLE : rendered_};
  has_frame_ = false;
  VKVOL_TRY(render_to_image(*engine_, tf, camera, lights, settings, target, stats));
  blitted_pending_ = false;
  has_frame_ = true;
  if (!readback) {
    rendered_pending_ = true;
    return std::optional<Image>{};
  }
  // Read back on the same queue after the engine's fence: the copy is ordered after its write.
  VKVOL_TRY(submit_once([&](VkCommandBuffer cmd) {
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {std::uint32_t(settings.width), std::uint32_t(settings.height), 1};
    VkImageMemoryBarrier2 written{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    written.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    written.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT;
    written.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT;  // this copy, the next blit
    written.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
    written.oldLayout = written.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    written.image = frame_;
    written.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &written;
    vkCmdPipelineBarrier2(cmd, &dep);
    vkCmdCopyImageToBuffer(cmd, frame_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_, 1, &copy);
    VkMemoryBarrier2 to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    to_host.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    to_host.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    to_host.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
    to_host.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
    VkDependencyInfo host{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    host.memoryBarrierCount = 1;
    host.pMemoryBarriers = &to_host;
    vkCmdPipelineBarrier2(cmd, &host);
  }));
  Image image(settings.width, settings.height);
  void* mapped = nullptr;
  VIEW_CHECK(vkMapMemory(device_, readback_memory_, 0, VK_WHOLE_SIZE, 0, &mapped));
  std::memcpy(image.rgba.data(), mapped, image.rgba.size() * sizeof(float));
  vkUnmapMemory(device_, readback_memory_);
  return std::optional<Image>(std::move(image));
}

Result<void> GlfwWindow::ensure_framebuffers() {
  if (framebuffers_.size() == swap_views_.size()) return {};
  for (VkImageView view : swap_views_) {
    VkFramebufferCreateInfo f{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    f.renderPass = panel_pass_;
    f.attachmentCount = 1;
    f.pAttachments = &view;
    f.width = extent_.width;
    f.height = extent_.height;
    f.layers = 1;
    VkFramebuffer fb = VK_NULL_HANDLE;
    VIEW_CHECK(vkCreateFramebuffer(device_, &f, nullptr, &fb));
    framebuffers_.push_back(fb);
  }
  return {};
}

Result<void> GlfwWindow::present(const std::function<void()>& ui) {
  // The panel's frame is built even when nothing is shown, so its input state stays current.
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  if (ui) ui();
  ImGui::Render();
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  if (fw <= 0 || fh <= 0) return {};  // minimised
  if (swapchain_stale_ || !swapchain_ || extent_.width != std::uint32_t(fw) || extent_.height != std::uint32_t(fh)) {
    VKVOL_TRY(create_swapchain());
    ++recreations_;
  }
  VKVOL_TRY(ensure_framebuffers());

  std::uint32_t index = 0;
  for (int attempt = 0;; ++attempt) {
    const VkResult r = vkAcquireNextImageKHR(device_, swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
    if (r == VK_SUCCESS || r == VK_SUBOPTIMAL_KHR) break;
    if (r != VK_ERROR_OUT_OF_DATE_KHR || attempt > 2)
      return make_error(ErrorCode::Vulkan, "vkAcquireNextImageKHR failed: " + vk_text(r));
    VKVOL_TRY(create_swapchain());
    ++recreations_;
    VKVOL_TRY(ensure_framebuffers());
  }

  VIEW_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VIEW_CHECK(vkBeginCommandBuffer(cmd_, &begin));
  const VkImageSubresourceRange whole{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageMemoryBarrier2 to_dst{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  to_dst.srcStageMask = VK_PIPELINE_STAGE_2_BLIT_BIT;  // the acquire semaphore's wait stage
  to_dst.dstStageMask = VK_PIPELINE_STAGE_2_BLIT_BIT | VK_PIPELINE_STAGE_2_CLEAR_BIT;
  to_dst.dstAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
  to_dst.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  to_dst.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  to_dst.image = swap_images_[index];
  to_dst.subresourceRange = whole;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = 1;
  dep.pImageMemoryBarriers = &to_dst;
  vkCmdPipelineBarrier2(cmd_, &dep);
  if (has_frame_) {
    VkImageBlit2 region{VK_STRUCTURE_TYPE_IMAGE_BLIT_2};
    region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.srcOffsets[1] = {frame_w_, frame_h_, 1};
    region.dstOffsets[1] = {std::int32_t(extent_.width), std::int32_t(extent_.height), 1};
    VkBlitImageInfo2 blit{VK_STRUCTURE_TYPE_BLIT_IMAGE_INFO_2};
    blit.srcImage = frame_;
    blit.srcImageLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    blit.dstImage = swap_images_[index];
    blit.dstImageLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    blit.regionCount = 1;
    blit.pRegions = &region;
    blit.filter = blit_filter_;
    vkCmdBlitImage2(cmd_, &blit);
  } else {
    const VkClearColorValue black{};
    vkCmdClearColorImage(cmd_, swap_images_[index], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &whole);
  }
  VkRenderPassBeginInfo pass{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  pass.renderPass = panel_pass_;
  pass.framebuffer = framebuffers_[index];
  pass.renderArea.extent = extent_;
  vkCmdBeginRenderPass(cmd_, &pass, VK_SUBPASS_CONTENTS_INLINE);
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd_);
  vkCmdEndRenderPass(cmd_);
  VIEW_CHECK(vkEndCommandBuffer(cmd_));

  // Waits: the acquire, and the engine's write of the frame when one is new. Signals: the present,
  // and (once) the next render's wait for this blit's read.
  VkSemaphoreSubmitInfo waits[2]{{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO}, {VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO}};
  waits[0].semaphore = acquired_;
  waits[0].stageMask = VK_PIPELINE_STAGE_2_BLIT_BIT;
  waits[1].semaphore = rendered_;
  waits[1].stageMask = VK_PIPELINE_STAGE_2_BLIT_BIT;
  VkSemaphoreSubmitInfo signals[2]{{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO}, {VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO}};
  signals[0].semaphore = present_ready_[index];
  signals[0].stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  signals[1].semaphore = blitted_;
  signals[1].stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cmd_info.commandBuffer = cmd_;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.waitSemaphoreInfoCount = rendered_pending_ ? 2 : 1;
  submit.pWaitSemaphoreInfos = waits;
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &cmd_info;
  submit.signalSemaphoreInfoCount = has_frame_ && !blitted_pending_ ? 2 : 1;
  submit.pSignalSemaphoreInfos = signals;
  VIEW_CHECK(vkQueueSubmit2(queue_, 1, &submit, fence_));
  rendered_pending_ = false;
  if (submit.signalSemaphoreInfoCount == 2) blitted_pending_ = true;

  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &present_ready_[index];
  present.swapchainCount = 1;
  present.pSwapchains = &swapchain_;
  present.pImageIndices = &index;
  const VkResult presented = vkQueuePresentKHR(queue_, &present);
  VIEW_CHECK(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX));
  VIEW_CHECK(vkResetFences(device_, 1, &fence_));
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) swapchain_stale_ = true;
  else if (presented != VK_SUCCESS) return make_error(ErrorCode::Vulkan, "vkQueuePresentKHR failed: " + vk_text(presented));
  return {};
}

GlfwWindow::~GlfwWindow() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    engine_.reset();  // before the device it lives on
    if (imgui_vulkan_) ImGui_ImplVulkan_Shutdown();
    if (panel_pass_) vkDestroyRenderPass(device_, panel_pass_, nullptr);
    if (panel_descriptors_) vkDestroyDescriptorPool(device_, panel_descriptors_, nullptr);
    destroy_swapchain();
    if (frame_) vkDestroyImage(device_, frame_, nullptr);
    if (frame_memory_) vkFreeMemory(device_, frame_memory_, nullptr);
    if (readback_) vkDestroyBuffer(device_, readback_, nullptr);
    if (readback_memory_) vkFreeMemory(device_, readback_memory_, nullptr);
    for (VkSemaphore s : {acquired_, rendered_, blitted_})
      if (s) vkDestroySemaphore(device_, s, nullptr);
    if (fence_) vkDestroyFence(device_, fence_, nullptr);
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  if (imgui_glfw_) ImGui_ImplGlfw_Shutdown();
  if (imgui_context_) ImGui::DestroyContext();
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

}  // namespace

Result<std::unique_ptr<Window>> Window::open(const WindowOptions& options) {
  auto window = std::make_unique<GlfwWindow>();
  VKVOL_TRY(window->create(options));
  return std::unique_ptr<Window>(std::move(window));
}

}  // namespace vkvol::cli::view

#else  // built without GLFW or Dear ImGui

namespace vkvol::cli::view {
Result<std::unique_ptr<Window>> Window::open(const WindowOptions&) {
  return make_error(ErrorCode::Unsupported,
                    "vkvol view: this build has no window (GLFW or Dear ImGui was not found); replay with --offscreen");
}
}  // namespace vkvol::cli::view

#endif
