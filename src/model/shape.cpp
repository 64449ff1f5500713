#include "model/shape.h"

#include "model/error.h"

#include <array>

namespace fenestra {
namespace {
constexpr std::array<const char*, 12> kClassNames = {"unset",   "wall", "window",  "door",     "balcony", "roof",
                                                     "shop",    "cornice", "sill", "ornament", "glass",   "frame"};
}

const char* toString(SemanticClass c) { return kClassNames[static_cast<std::size_t>(c)]; }

SemanticClass semanticClassFromString(const std::string& name) {
    for (std::size_t i = 0; i < kClassNames.size(); ++i)
        if (name == kClassNames[i]) return static_cast<SemanticClass>(i);
    std::string known;
    for (const char* n : kClassNames) known += std::string(known.empty() ? "" : ", ") + n;
    throw InvalidArgumentError("unknown semantic class '" + name + "' (known: " + known + ")");
}

}  // namespace fenestra
