// Which per-pass clock tells the truth on this device. lavapipe's compute timestamps stop measuring
// the work once any render pass has run on the queue (what they read: docs/BENCHMARKS.md);
// this checks it directly: a render pass, then a compute dispatch of a few milliseconds between two
// timestamps, timed by the host around its submit-and-wait as well.
#pragma once
#include <string>

#include "vk/context.h"

namespace prism {

struct ClockCheck {
  double timestampMs = 0.0;  // what the timestamps read for the dispatch
  double hostMs = 0.0;       // the host's steady clock around the submission
  bool timestampsTrusted = false;  // the timestamps account for at least half of the host's time
};

// Runs the check once per device (two short dispatches) and caches it: the
// answer is the device's and its driver's, the same for every context on it.
const ClockCheck& checkClocks(const Context& ctx);
std::string describe(const ClockCheck& check);

}  // namespace prism
