// The speed-against-error pictures of `prism bench` (PNG), drawn by gnuplot (Debian's
// gnuplot-nox, installed by scripts/setup.sh): time on x, error on y (both logarithmic), one curve
// per method or scene, and each group's Pareto front (no other setting is both faster and more
// accurate) as a dashed line.
#pragma once
#include <filesystem>
#include <vector>

#include "tools/bench.h"
#include "tools/scene_bench.h"

namespace prism {

// Throws prism::Error (naming the file) when gnuplot is missing or fails; the PNG is written whole or not at all.
void plotPrefilterBench(const std::filesystem::path& png, const std::vector<PrefilterBenchRow>& rows);
void plotSceneBench(const std::filesystem::path& png, const std::vector<SceneBenchRow>& rows);

}  // namespace prism
