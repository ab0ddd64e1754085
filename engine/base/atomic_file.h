// Output files are written whole or not at all: to a temporary file in the target's directory
// (so the final rename is atomic), renamed over the target only after a complete write. A failed
// write leaves neither a partial target nor the temporary behind.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

namespace prism {

// Throws prism::Error naming `path` unless its directory (the current one for a bare file name)
// exists: the check every writer makes before any work.
void requireOutputDirectory(const std::filesystem::path& path);

// Calls write(tmp) with a temporary path next to `path` that keeps its extension (libraries that
// pick a format by extension see the right one), then renames it to `path`. If write throws, or the
// rename fails, the temporary is removed and prism::Error is thrown: a prism::Error from write as
// it is, anything else as "<path>: cannot write <what>: <reason>".
void writeAtomically(const std::filesystem::path& path, const std::string& what,
                     const std::function<void(const std::filesystem::path& tmp)>& write);

// `text` as the whole file at `path`, by writeAtomically.
void writeTextAtomically(const std::filesystem::path& path, const std::string& what, const std::string& text);

}  // namespace prism
