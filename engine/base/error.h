// The engine's one error type. A user's mistake (a missing or corrupt file, a bad scene field, a
// size over a device limit) and a failed Vulkan call both throw it, with a message that names the
// file, the field or the call; the apps print it once and exit non-zero.
#pragma once
#include <stdexcept>

namespace prism {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace prism
