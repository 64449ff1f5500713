#pragma once
// glTF 2.0 binary (.glb) of textured triangle meshes: the 2.5-D photo models (algo/photo/
// facade_export.h exportFacadeModel), each mesh textured with its rectified façade image embedded
// as a PNG in the GLB's binary buffer (io/image_io.h encodePngBytes), so the file is self-contained
// for web viewers. One node and one material per mesh; the material is unlit-looking PBR
// (baseColorTexture, metallic 0, roughness 1), sampled linearly, clamped to the image's edges.
//
// Conventions (glTF's): positions in metres, y up, right-handed — the caller converts; texcoords
// with (0, 0) at the TOP-left of the image and (1, 1) at the bottom-right, i.e. pixel (px, py) of a
// W×H image is at (px / W, py / H). Normals are computed per vertex from the triangles that use
// it (the 2.5-D quads share no vertices, so they come out flat). Written atomically.
//
// Errors: InvalidArgumentError for a mesh whose arrays disagree (texcoords or positions missing,
// an index out of range, a triangle list not a multiple of 3) naming the mesh; IoError when the
// file cannot be written or tinygltf cannot encode it.

#include "model/image.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra {

struct TexturedGlbMesh {
    std::string name;                     // node, mesh and material name
    std::vector<glm::dvec3> positions;    // metres, glTF frame (y up)
    std::vector<glm::dvec2> texcoords;    // one per position, (0, 0) = top-left of `texture`
    std::vector<std::uint32_t> triangles; // counter-clockwise seen from outside, 3 indices each
    ImageRgb8 texture;                    // empty: the material has no texture (plain white)
    nlohmann::json extras = nlohmann::json::object();  // copied into the node's extras
};

/// Writes `meshes` to `path` (.glb). `sceneExtras` (a JSON object) goes into the scene's extras.
void writeTexturedGlb(const std::vector<TexturedGlbMesh>& meshes, const std::string& path,
                      const nlohmann::json& sceneExtras = nlohmann::json::object());

}  // namespace fenestra
