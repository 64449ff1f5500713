#pragma once
// Helpers shared by the format readers and writers.

#include <string>

namespace fenestra {

/// The extension of `path` in lower case without the dot ("ply", "las"); "city.json" for CityJSON
/// files named *.city.json. Empty when there is none.
std::string lowerExtension(const std::string& path);

}  // namespace fenestra
