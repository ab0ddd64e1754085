// Small string helpers used across the engine.
#pragma once
#include <filesystem>
#include <string>

namespace prism {

// ASCII lower case (file extensions, attribute values; locale-independent).
std::string lowercase(std::string s);

// The path's extension, lower-cased, with its dot (".exr"); empty when it has none.
std::string lowerExtension(const std::filesystem::path& path);

// Multi-line messages (libraries' errors) as one line: newlines become "; ", trailing space goes.
std::string oneLine(std::string s);

}  // namespace prism
