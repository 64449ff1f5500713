#pragma once
// A polygonal surface mesh (coarse building models, sculpted results).
//
// Vertices are double precision offsets from `origin` (world = origin + vertex), in metres, up = +Z
// after import. Faces are polygons given by vertex indices in counter-clockwise order seen from
// outside; coplanar triangles of a file may be merged into one polygon (mergeCoplanarFaces in io).

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra {

struct Mesh {
    glm::dvec3 origin{0.0};
    std::vector<glm::dvec3> vertices;
    std::vector<std::vector<std::uint32_t>> faces;
    /// Optional per-face label (e.g. CityGML WallSurface/RoofSurface/GroundSurface); empty or faces.size().
    std::vector<std::string> faceLabels;

    bool empty() const { return faces.empty(); }
    glm::dvec3 world(std::uint32_t v) const { return origin + vertices[v]; }
};

}  // namespace fenestra
