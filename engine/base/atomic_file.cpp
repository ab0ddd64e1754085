#include "base/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "base/error.h"

namespace prism {

void requireOutputDirectory(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Error(path.string() + ": directory " + dir.string() + " does not exist");
}

void writeAtomically(const std::filesystem::path& path, const std::string& what,
                     const std::function<void(const std::filesystem::path& tmp)>& write) {
  requireOutputDirectory(path);
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  // Hidden, unique to the process, same extension. Appended piece by piece: one long chain of
  // string + trips a false -Wrestrict in GCC 12.
  std::string name = ".";
  name += path.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += path.extension().string();
  const std::filesystem::path tmp = dir / name;
  auto discard = [&] {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
  };
  try {
    write(tmp);
  } catch (const Error&) {
    discard();
    throw;
  } catch (const std::exception& e) {
    discard();
    throw Error(path.string() + ": cannot write " + what + ": " + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    discard();
    throw Error(path.string() + ": cannot write " + what + ": " + ec.message());
  }
}

void writeTextAtomically(const std::filesystem::path& path, const std::string& what, const std::string& text) {
  writeAtomically(path, what, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error(path.string() + ": cannot write " + what);
  });
}

}  // namespace prism
