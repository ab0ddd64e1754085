// Checks of command-line values the apps share (CLI11 validators).
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <optional>
#include <vector>

#include <glm/glm.hpp>
#include <sstream>
#include <string>

namespace prism::cli {

// A finite number in [lo, hi]. CLI::Range alone lets NaN through (every comparison with it is
// false), and a NaN time step or growth factor would render nonsense without an error.
inline CLI::Validator finiteRange(double lo, double hi) {
  std::ostringstream range;
  range << "[" << lo << " - " << hi << "]";
  const std::string text = range.str();
  return CLI::Validator(
      [lo, hi, text](std::string& input) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(input, v)) return "Value " + input + " is not a number";
        if (!std::isfinite(v)) return "Value " + input + " is not a finite number";
        if (v < lo || v > hi) return "Value " + input + " not in range " + text;
        return std::string();
      },
      "FINITE in " + text);
}

// --probe X,Y,Z: where a glTF scene's probe sits (finite numbers).
inline CLI::Option* addProbeOption(CLI::App* app, std::optional<glm::vec3>& probe) {
  return app
      ->add_option_function<std::vector<double>>(
          "--probe", [&probe](const std::vector<double>& v) { probe = glm::vec3(float(v[0]), float(v[1]), float(v[2])); },
          "glTF scenes: the probe's position X,Y,Z (default: the centre of the scene's bounds)")
      ->expected(3)
      ->delimiter(',')
      ->check(finiteRange(-1e6, 1e6));
}

}  // namespace prism::cli
