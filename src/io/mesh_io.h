#pragma once
// Mesh files, chosen by extension (case-insensitive): .obj (tinyobjloader), .off, .ply,
// .gml/.xml (CityGML 2.0 LoD1/LoD2 via libcitygml), .json/.city.json (CityJSON).
// Readers keep polygons as faces; mergeCoplanarFaces() merges coplanar triangles into polygons
// (the pre-processing of Peethambaran & Wang 2017, Section 3).
// Global shift: a model whose bounding-box minimum lies 10 km or more from 0 on some axis gets that
// minimum rounded to whole metres as Mesh::origin (vertices relative to it); writers add it back.
// Face labels: CityGML/CityJSON semantic surface types ("WallSurface", "RoofSurface",
// "GroundSurface", …; the city object's type when a surface has no semantics); OBJ group names.
// CityGML/CityJSON polygons with holes (courtyards) stay one face each: every inner ring is joined
// to the outline by a zero-width bridge ("keyhole" face, its bridge vertices appear twice);
// MeshFileInfo::notes counts them.
// Of several LoDs in one file the highest is read.
//
// Errors: IoError, ParseError (naming line or byte), UnsupportedError, as in point_cloud_io.h.

#include "model/mesh.h"

#include <string>
#include <vector>

namespace fenestra {

struct MeshFileInfo {
    std::string format;              // e.g. "OBJ", "CityGML 2.0 (LoD2)"
    std::vector<std::string> notes;  // what the reader simplified, e.g. "2 polygon holes dropped"
    std::string crs;                 // coordinate reference system when the file names one ("EPSG:25832")
};

/// Throws as described above.
Mesh readMesh(const std::string& path, MeshFileInfo* info = nullptr);

/// Writes .obj, .off or .ply (binary) in world coordinates (origin added back). Atomic.
/// Throws IoError or UnsupportedError.
void writeMesh(const std::string& path, const Mesh& mesh);

/// Merges edge-connected faces that are coplanar within `angleToleranceDeg` and `distanceTolerance`
/// (metres) into single polygons. Vertices closer than `distanceTolerance` are welded first (files
/// often repeat vertices per polygon). Faces join a region only when their normal is within the
/// angle of the region's first face and all their vertices lie within the distance of its plane, so
/// a slowly curving surface never collapses into one polygon. Only faces with equal labels merge.
/// A region whose outline is not one simple loop (it would have a hole, or touches itself at a
/// vertex) is kept as its original faces. Collinear outline vertices are removed. Throws nothing.
Mesh mergeCoplanarFaces(const Mesh& mesh, double angleToleranceDeg = 1.0, double distanceTolerance = 1e-3);

}  // namespace fenestra
