#include "base/strings.h"

#include <cctype>

namespace prism {

std::string lowercase(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string lowerExtension(const std::filesystem::path& path) { return lowercase(path.extension().string()); }

std::string oneLine(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::string out;
  for (char c : s) {
    if (c == '\n') out += "; ";
    else out += c;
  }
  return out;
}

}  // namespace prism
