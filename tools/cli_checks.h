// Checks of command-line values the apps share (CLI11 validators).
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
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

}  // namespace prism::cli
