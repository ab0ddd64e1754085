#include "window.h"

#include <cstdlib>

#include "vk/check.h"

namespace prism::view {
namespace {

std::string& lastGlfwError() {
  static std::string error;
  return error;
}

void onGlfwError(int code, const char* description) {
  lastGlfwError() = std::string(description ? description : "unknown error") + " (GLFW error " + std::to_string(code) + ")";
}

bool hasEnv(const char* name) {
  const char* v = std::getenv(name);
  return v && *v;
}

}  // namespace

Glfw::Glfw() {
  glfwSetErrorCallback(&onGlfwError);
  if (!hasEnv("DISPLAY") && !hasEnv("WAYLAND_DISPLAY"))
    throw Error("no display: DISPLAY is not set (prism-view needs a window; for a virtual display run it under "
                "xvfb-run, or use `prism capture` headlessly)");
  if (!glfwInit()) throw Error("cannot open the display: " + lastGlfwError());
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    throw Error("GLFW finds no Vulkan loader for window surfaces on this display: " + lastGlfwError());
  }
}

Glfw::~Glfw() { glfwTerminate(); }

std::vector<std::string> Glfw::instanceExtensions() const {
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  if (!names) throw Error("the Vulkan driver cannot present to this display: " + lastGlfwError());
  return std::vector<std::string>(names, names + count);
}

Window::Window(const Glfw&, uint32_t width, uint32_t height, const std::string& title) {
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  window_ = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
  if (!window_) throw Error("cannot create a " + std::to_string(width) + " x " + std::to_string(height) + " window on the display: " + lastGlfwError());
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, &Window::onKey);
  glfwSetMouseButtonCallback(window_, &Window::onButton);
  glfwSetCursorPosCallback(window_, &Window::onCursor);
  glfwSetScrollCallback(window_, &Window::onScroll);
  glfwSetFramebufferSizeCallback(window_, &Window::onResize);
}

Window::~Window() { glfwDestroyWindow(window_); }

VkSurfaceKHR Window::createSurface(VkInstance instance) const {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VkResult r = glfwCreateWindowSurface(instance, window_, nullptr, &surface);
  if (r != VK_SUCCESS) throw Error(std::string("glfwCreateWindowSurface failed with ") + vkResultName(r) + ": " + lastGlfwError());
  return surface;
}

VkExtent2D Window::framebufferSize() const {
  // X11 keeps an iconified window's size: report 0 x 0 there too, so that nothing renders.
  if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED)) return {0, 0};
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return {uint32_t(w > 0 ? w : 0), uint32_t(h > 0 ? h : 0)};
}

bool Window::shouldClose() const { return glfwWindowShouldClose(window_); }
void Window::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }
void Window::poll() { glfwPollEvents(); }
void Window::wait() { glfwWaitEvents(); }

InputEvents Window::takeInput() {
  InputEvents out = std::move(input_);
  input_ = {};
  return out;
}

Window& Window::self(GLFWwindow* w) { return *static_cast<Window*>(glfwGetWindowUserPointer(w)); }

void Window::onKey(GLFWwindow* w, int key, int, int action, int) {
  if (action == GLFW_PRESS || action == GLFW_REPEAT) self(w).input_.keys.push_back({key, action == GLFW_REPEAT});
}

void Window::onButton(GLFWwindow* w, int button, int action, int) {
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  Window& s = self(w);
  s.dragging_ = action == GLFW_PRESS;
  glfwGetCursorPos(w, &s.cursorX_, &s.cursorY_);
}

void Window::onCursor(GLFWwindow* w, double x, double y) {
  Window& s = self(w);
  if (s.dragging_) {
    s.input_.dragX += x - s.cursorX_;
    s.input_.dragY += y - s.cursorY_;
  }
  s.cursorX_ = x;
  s.cursorY_ = y;
}

void Window::onScroll(GLFWwindow* w, double, double dy) { self(w).input_.scroll += dy; }

void Window::onResize(GLFWwindow* w, int, int) { self(w).input_.resized = true; }

}  // namespace prism::view
