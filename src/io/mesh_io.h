#pragma once
// Mesh files, chosen by extension (case-insensitive): .obj (tinyobjloader), .off, .ply,
// .gml/.xml (CityGML 2.0 LoD1/LoD2 via libcitygml), .json/.city.json (CityJSON).
// Readers keep polygons as faces; mergeCoplanarFaces() merges coplanar triangles into polygons
// (the pre-processing of Peethambaran & Wang 2017, Section 3).
//
// Errors: IoError, ParseError (naming line or byte), UnsupportedError, as in point_cloud_io.h.

#include "model/mesh.h"

#include <string>

namespace fenestra {

struct MeshFileInfo {
    std::string format;  // e.g. "OBJ", "CityGML 2.0 (LoD2)"
};

/// Throws as described above.
Mesh readMesh(const std::string& path, MeshFileInfo* info = nullptr);

/// Writes .obj, .off or .ply (binary) in world coordinates (origin added back). Atomic.
/// Throws IoError or UnsupportedError.
void writeMesh(const std::string& path, const Mesh& mesh);

/// Merges edge-connected faces that are coplanar within `angleToleranceDeg` and `distanceTolerance`
/// (metres) into single polygons. Faces with holes after merging are kept as separate faces.
Mesh mergeCoplanarFaces(const Mesh& mesh, double angleToleranceDeg = 1.0, double distanceTolerance = 1e-3);

}  // namespace fenestra
