#include "io/file_format.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace fenestra {

std::string lowerExtension(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    if (name.size() > 10 && name.ends_with(".city.json")) return "city.json";
    const auto dot = name.rfind('.');
    if (dot == std::string::npos || dot == 0) return {};
    return name.substr(dot + 1);
}

}  // namespace fenestra
