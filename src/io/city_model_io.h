#pragma once
// City model files, chosen by extension (case-insensitive):
//   read:  .gml/.xml (CityGML 1.0/2.0, libcitygml), .json/.city.json (CityJSON 1.0–2.0),
//          .jsonl/.city.jsonl (CityJSONSeq: a CityJSON header line, then one CityJSONFeature a line)
//   write: .json/.city.json (CityJSON 2.0), .jsonl/.city.jsonl (CityJSONSeq 2.0),
//          .gml/.xml (CityGML 2.0), .glb (glTF 2.0 binary, one node per building)
// The semantics, holes, ids and LoDs of model/city_model.h are kept in both directions; what a
// reader skips (appearances, geometry templates, implicit geometries) is counted in
// CityModel::notes. All writers are atomic (write, then rename).
//
// CityJSON writer: "version": "2.0", the model's transform reused when present (else scale 1 mm
// and translate = the minimum of all vertices), vertices deduplicated after quantisation,
// metadata kept with referenceSystem rewritten from CityModel::crs as an OGC URL when it has an
// EPSG code. CityGML writer: bldg:Building / bldg:BuildingPart (consistsOfBuildingPart) /
// bldg:BuildingInstallation (outerBuildingInstallation), lodNSolid or lodNMultiSurface whose
// polygons are xlinked from bldg:boundedBy thematic surfaces; Window/Door as bldg:opening of
// their parent surface (the opening polygons are part of the solid too); typed attributes as
// gen:*Attribute; srsName from CityModel::crs. glTF writer: y-up metres relative to the model's
// centre (translation in the root node's extras "fenestra_origin"), a material per semantic class.
//
// Errors: IoError (cannot open/write, naming the file), ParseError (malformed content, with line or
// byte where the parser says), UnsupportedError (CityGML 3.0, unknown extension),
// InvalidArgumentError from writers for an inconsistent model (CityGeometry::validate).

#include "model/city_model.h"

#include <string>
#include <vector>

namespace fenestra {

/// True when `path` has an extension readCityModel reads (gml xml json city.json jsonl city.jsonl).
bool isCityModelFile(const std::string& path);
/// True when `path` has an extension writeCityModel writes (… and glb).
bool isCityModelOutput(const std::string& path);

/// Reads a whole model. Throws as described above.
CityModel readCityModel(const std::string& path);

/// Writes `model` in the format of `path`'s extension. `notes`, when given, receives what the
/// format could not hold (CityGML: LoD0, non-building objects, a second geometry of one LoD, ids
/// that had to change). Throws as described above.
void writeCityModel(const CityModel& model, const std::string& path, std::vector<std::string>* notes = nullptr);

/// The geometry of object `id` and its descendants (BuildingParts, installations) as one Mesh in
/// the convention of io/mesh_io.h: each object's highest LoD (or `lod` when >= 0: geometries of
/// that lod value only), holes joined by keyhole bridges, faceLabels = semantic class (inferred
/// from the normal, Roof/Wall/Ground, when a face has none), exact duplicate vertices shared,
/// origin by the global-shift rule. Throws InvalidArgumentError for an unknown id or when the
/// selection has no faces.
Mesh cityObjectMesh(const CityModel& model, const std::string& id, double lod = -1.0);

/// Same for several objects merged into one mesh (e.g. all buildings of a single-building file).
Mesh cityObjectsMesh(const CityModel& model, const std::vector<std::string>& ids, double lod = -1.0);

}  // namespace fenestra
