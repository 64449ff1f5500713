#pragma once
// The coarse model of the commands that take `--mesh` (enhance, facade-split): a mesh file (OBJ,
// PLY, OFF, read by readMesh) or a city model (CityGML, CityJSON, CityJSONSeq: io/city_model_io.h)
// with a building selection `--building ID[,ID…]|all` (default all). Coordinates: world metres
// (Mesh::origin + vertex), as the readers give them.
//
// Errors: as readMesh / readCityModel (IoError, ParseError naming the file); InvalidArgumentError
// for --building on a mesh file, an unknown building id (CityModel::selectBuildings names it) or a
// selection without geometry.

#include "model/city_model.h"
#include "model/mesh.h"
#include "model/point_cloud.h"

#include <optional>
#include <string>
#include <vector>

namespace fenestra::cli {

struct CoarseInput {
    std::string path;
    std::optional<CityModel> model;      // set when `path` is a city model file
    std::vector<std::string> buildings;  // the selected ids (city model only), file order
};

/// Splits "a,b,,c" into {"a", "b", "c"}.
std::vector<std::string> splitList(const std::string& s);

/// Reads `path` (see above); `building` is the --building option's text (empty = all).
CoarseInput readCoarseInput(const std::string& path, const std::string& building);

/// The coarse mesh of one building of a city model input: the building and its parts at their
/// highest LoD (cityObjectMesh), coplanar faces merged, faceLabels kept.
Mesh buildingMesh(const CoarseInput& input, const std::string& id);

/// Points of `cloud` whose world x, y lie within `margin` metres of the axis-aligned footprint of
/// `mesh` (same origin as `cloud`; attributes kept). Lets one scan of a street serve each of its
/// buildings: the mapping then only sees the building's own walls (and `margin` of its neighbours').
PointCloud cropToFootprint(const PointCloud& cloud, const Mesh& mesh, double margin);

}  // namespace fenestra::cli
