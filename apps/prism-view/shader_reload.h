// Shader hot reload: every shader source in the source tree's shaders/ compiled again, the way
// the build does (cmake/Shaders.cmake: glslangValidator --target-env vulkan1.3 -I<shaders>), into a
// fresh temporary directory, on a worker thread so the window keeps drawing meanwhile.
#pragma once
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>

namespace prism::view {

// A directory made with mkdtemp, removed with everything in it when destroyed.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct ShaderBuild {
  std::unique_ptr<TempDir> dir;  // the .spv files, named as the build names them
  bool ok = false;               // every source compiled
  uint32_t sources = 0;
  std::string log;               // glslang's messages for the failures (and any setup error)
};

// Compiles every .comp/.vert/.frag/... in `sourceDir`. Never throws: problems go to the log.
ShaderBuild compileShaders(const std::filesystem::path& glslang, const std::filesystem::path& sourceDir);

class ShaderReloader {
 public:
  ShaderReloader(std::filesystem::path glslang, std::filesystem::path sourceDir)
      : glslang_(std::move(glslang)), sourceDir_(std::move(sourceDir)) {}
  ~ShaderReloader();  // waits for a compilation in progress
  void start();       // does nothing while one is running
  bool running() const { return pending_.valid(); }
  // The build once it has finished (then running() is false again).
  std::optional<ShaderBuild> poll();

 private:
  std::filesystem::path glslang_, sourceDir_;
  std::future<ShaderBuild> pending_;
};

}  // namespace prism::view
