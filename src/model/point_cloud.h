#pragma once
// A point cloud as Fenestra holds it in memory.
//
// Coordinates are metres in the file's own frame. Georeferenced files (UTM, EPSG:25832 …) have
// coordinates around 10^5–10^6 m where float has ~6 cm resolution, so positions are stored as float
// offsets from a double-precision `origin` (the global shift): world = origin + position. The shift is
// chosen by the reader, shown to the user and added back by the writers.
// Optional attributes are either empty or exactly size() long.

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fenestra {

struct ScalarField {
    std::string name;
    std::vector<float> values;
};

struct PointCloud {
    glm::dvec3 origin{0.0};
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::u8vec3> colors;
    std::vector<float> intensity;
    std::vector<ScalarField> scalars;  // any further per-point properties (classification, gps time …)

    std::size_t size() const { return positions.size(); }
    bool empty() const { return positions.empty(); }
    bool hasNormals() const { return !normals.empty(); }
    bool hasColors() const { return !colors.empty(); }
    bool hasIntensity() const { return !intensity.empty(); }
    glm::dvec3 world(std::size_t i) const { return origin + glm::dvec3(positions[i]); }
    const ScalarField* scalar(const std::string& name) const {
        for (const auto& s : scalars)
            if (s.name == name) return &s;
        return nullptr;
    }
};

}  // namespace fenestra
