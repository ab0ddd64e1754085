// GLFW for the viewer: the library's lifetime, one resizable window without a client API, its
// Vulkan surface, and the input gathered between two frames.
#pragma once
#include <string>
#include <vector>

#define GLFW_INCLUDE_VULKAN  // vulkan.h first: glfwCreateWindowSurface is declared
#include <GLFW/glfw3.h>

namespace prism::view {

// glfwInit .. glfwTerminate. Throws prism::Error ("... display ...") when there is no display to
// open or GLFW cannot find Vulkan.
class Glfw {
 public:
  Glfw();
  ~Glfw();
  Glfw(const Glfw&) = delete;
  Glfw& operator=(const Glfw&) = delete;
  // What vkCreateInstance needs for window surfaces here (e.g. VK_KHR_surface, VK_KHR_xcb_surface).
  std::vector<std::string> instanceExtensions() const;
};

struct KeyPress {
  int key;      // GLFW_KEY_*
  bool repeat;  // held down (auto-repeat)
};

// Everything the window saw since the last takeInput().
struct InputEvents {
  std::vector<KeyPress> keys;
  double dragX = 0.0, dragY = 0.0;  // cursor motion with the left button held, in screen pixels
  double scroll = 0.0;              // wheel steps, positive away from the user
  bool resized = false;             // the framebuffer size changed
};

class Window {
 public:
  Window(const Glfw& glfw, uint32_t width, uint32_t height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  VkSurfaceKHR createSurface(VkInstance instance) const;  // the caller owns it
  VkExtent2D framebufferSize() const;                      // 0 x 0 while minimized (iconified)
  bool shouldClose() const;
  void setTitle(const std::string& title);
  void poll();  // glfwPollEvents
  void wait();  // glfwWaitEvents: sleeps until something happens
  InputEvents takeInput();

 private:
  static Window& self(GLFWwindow* w);
  static void onKey(GLFWwindow* w, int key, int scancode, int action, int mods);
  static void onButton(GLFWwindow* w, int button, int action, int mods);
  static void onCursor(GLFWwindow* w, double x, double y);
  static void onScroll(GLFWwindow* w, double dx, double dy);
  static void onResize(GLFWwindow* w, int width, int height);

  GLFWwindow* window_ = nullptr;
  InputEvents input_;
  bool dragging_ = false;
  double cursorX_ = 0.0, cursorY_ = 0.0;
};

}  // namespace prism::view
