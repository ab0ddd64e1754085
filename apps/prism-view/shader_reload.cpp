#include "shader_reload.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <vector>

#include "vk/check.h"

namespace prism::view {
namespace {

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<std::filesystem::path> shaderSources(const std::filesystem::path& dir) {
  static const std::set<std::string> kStages = {".comp", ".vert", ".frag", ".geom", ".tesc", ".tese"};
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file() && kStages.count(entry.path().extension().string())) out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Runs `command` through the shell; its stdout and stderr go to `output`. True on exit status 0.
bool run(const std::string& command, std::string& output) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) {
    output += "cannot run " + command + ": " + std::strerror(errno) + "\n";
    return false;
  }
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

TempDir::TempDir(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) throw Error("cannot create a temporary directory " + pattern + ": " + std::strerror(errno));
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

ShaderBuild compileShaders(const std::filesystem::path& glslang, const std::filesystem::path& sourceDir) {
  ShaderBuild build;
  try {
    build.dir = std::make_unique<TempDir>("prism-view-shaders-");
    const auto sources = shaderSources(sourceDir);
    if (sources.empty()) throw Error("no shader sources in " + sourceDir.string());
    build.ok = true;
    for (const auto& src : sources) {
      // The same flags as cmake/Shaders.cmake.
      const std::string command = shellQuote(glslang.string()) + " --quiet --target-env vulkan1.3 " +
                                  shellQuote("-I" + sourceDir.string()) + " " + shellQuote(src.string()) + " -o " +
                                  shellQuote((build.dir->path() / (src.filename().string() + ".spv")).string());
      std::string output;
      if (!run(command, output)) {
        build.ok = false;
        build.log += src.filename().string() + ":\n" + output;
      }
      ++build.sources;
    }
  } catch (const std::exception& e) {
    build.ok = false;
    build.log += std::string(e.what()) + "\n";
  }
  return build;
}

ShaderReloader::~ShaderReloader() {
  if (pending_.valid()) pending_.wait();
}

void ShaderReloader::start() {
  if (running()) return;
  pending_ = std::async(std::launch::async, [glslang = glslang_, dir = sourceDir_] { return compileShaders(glslang, dir); });
}

std::optional<ShaderBuild> ShaderReloader::poll() {
  if (!running() || pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return std::nullopt;
  return pending_.get();
}

}  // namespace prism::view
