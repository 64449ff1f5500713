#pragma once
// A city model: many city objects (Buildings, BuildingParts, BuildingInstallations, …) with ids,
// attributes, a parent/child hierarchy and geometries per level of detail, each geometry a Mesh
// whose faces carry their semantic class. The in-memory form of CityGML 1.0/2.0, CityJSON
// 1.1/2.0 and CityJSONSeq files (io/city_model_io.h reads and writes them); nothing here knows a
// file format.
//
// Coordinates: every geometry's Mesh follows model/mesh.h — metres, up = +Z, world = origin +
// vertex, faces counter-clockwise seen from outside. Readers give all geometries of one model the
// same Mesh::origin (the global shift of io/mesh_io.h); writers only ever use world coordinates, so
// geometries added with another origin are fine.
//
// Semantics (CityJSON's model, which CityGML's thematic surfaces map onto one to one):
// - Mesh::faceLabels[f] is the face's semantic class ("WallSurface", "RoofSurface",
//   "GroundSurface", "ClosureSurface", "OuterFloorSurface", "OuterCeilingSurface", "Window",
//   "Door", …); empty label = no semantics. faceLabels is either empty or has one entry per face.
// - CityGeometry::surfaces are the semantic surface objects (one CityGML WallSurface/Window
//   element, one entry of CityJSON's "semantics.surfaces"), and faceSurface[f] says which surface
//   face f belongs to (-1: none). Several faces (polygons) can share one surface. An opening
//   (Window, Door) names its wall by SemanticSurface::parent, as CityJSON's "parent" and CityGML's
//   bldg:opening do. When faceSurface is empty, writers derive surfaces from faceLabels
//   (assignSemanticSurfaces below).
// - faceSurface[f] >= 0 implies faceLabels[f] == surfaces[faceSurface[f]].type.
//
// Polygons with holes: a face is its outer ring; its inner rings (holes) are in faceHoles[f]
// (vertex indices into the same Mesh, opposite orientation), so files round-trip ring by ring.
// Consumers that want single-ring faces use io's cityObjectMesh (keyhole bridges, as readMesh).

#include "model/mesh.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fenestra {

/// One semantic surface object. `type` is the class ("WallSurface", "Window", …).
struct SemanticSurface {
    std::string type;
    std::string id;                                      // gml:id of the CityGML element (empty when none)
    int parent = -1;                                     // index of the surface an opening lies in, or -1
    nlohmann::json attributes = nlohmann::json::object();  // other members/attributes, kept verbatim
};

/// One geometry of a city object at one level of detail.
struct CityGeometry {
    /// CityJSON geometry type: "MultiSurface", "CompositeSurface", "Solid", "MultiSolid",
    /// "CompositeSolid". CityGML lodNSolid → "Solid", lodNMultiSurface → "MultiSurface".
    std::string type = "MultiSurface";
    std::string lod = "2";  // CityJSON's lod string: "1", "2", "2.2", "3"; CityGML gives whole numbers
    Mesh mesh;              // faces + faceLabels (semantic class per face)
    std::vector<std::vector<std::vector<std::uint32_t>>> faceHoles;  // per face its inner rings; empty or faces.size()
    std::vector<int> faceSurface;               // per face an index into `surfaces` or -1; empty or faces.size()
    std::vector<SemanticSurface> surfaces;
    std::vector<std::string> faceIds;           // per face the polygon's gml:id (CityGML); empty or faces.size()
    /// For Solid/MultiSolid/CompositeSolid: per face the shell (0 = exterior) and the solid it
    /// belongs to; empty means all faces are in shell 0 of solid 0.
    std::vector<std::uint32_t> faceShell, faceSolid;

    /// The lod as a number (e.g. 2.2); 0 when it does not parse.
    double lodValue() const;
    /// Throws InvalidArgumentError (naming `what`) when the per-face arrays, indices into the mesh
    /// or into `surfaces`, or surface parents are inconsistent. Writers call it on every geometry.
    void validate(const std::string& what) const;
};

/// One city object ("Building", "BuildingPart", "BuildingInstallation", "WallSurface" is never an
/// object here: thematic surfaces are SemanticSurfaces of a geometry).
struct CityObject {
    std::string id;
    std::string type = "Building";
    std::vector<std::string> parents, children;      // ids (CityJSON "parents"/"children"; CityGML nesting)
    nlohmann::json attributes = nlohmann::json::object();  // CityJSON "attributes"; CityGML generic/typed attributes
    std::vector<CityGeometry> geometries;
    /// Other members of the object kept verbatim for round trips (CityJSON "address",
    /// "geographicalExtent"; CityGML xAL addresses as {"address": […]}).
    nlohmann::json extra = nlohmann::json::object();

    bool isBuilding() const { return type == "Building"; }
    /// The geometry with the highest lod (first of equals), or nullptr when there is none.
    const CityGeometry* highestLod() const;
    /// The first geometry whose lod value equals `lod` (e.g. 3), or nullptr.
    const CityGeometry* geometryAt(double lod) const;
};

/// CityJSON's quantisation: world = integer vertex * scale + translate.
struct CityJsonTransform {
    glm::dvec3 scale{0.001};
    glm::dvec3 translate{0.0};
};

struct CityModel {
    /// The coordinate reference system as the file names it ("EPSG:7415",
    /// "urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH", "https://www.opengis.net/def/crs/EPSG/0/7415");
    /// empty when the file names none. Writers re-express it in their own syntax (crsEpsgCode).
    std::string crs;
    std::optional<CityJsonTransform> transform;     // as read from CityJSON; writers reuse it when set
    nlohmann::json metadata = nlohmann::json::object();  // CityJSON "metadata" (referenceSystem lives in `crs`)
    nlohmann::json extra = nlohmann::json::object();     // other top-level CityJSON members kept ("extensions", …)
    std::vector<CityObject> objects;                // in file order; ids unique
    std::string sourceFormat;                       // "CityGML 2.0", "CityJSON 1.1", "CityJSONSeq 2.0" (readers)
    std::vector<std::string> notes;                 // what a reader simplified or skipped

    /// The object with this id, or nullptr.
    CityObject* find(const std::string& id);
    const CityObject* find(const std::string& id) const;
    /// Ids of the top-level objects of type Building (no parents), in file order.
    std::vector<std::string> buildingIds() const;
    /// Resolves a building selection: empty `ids` or {"all"} = every building; otherwise each id
    /// must name an object (a Building or a BuildingPart). Throws InvalidArgumentError naming the
    /// first unknown id and a few known ones.
    std::vector<std::string> selectBuildings(const std::vector<std::string>& ids) const;
    /// `id` and all its descendants (children, their children, …), depth first, id first.
    std::vector<std::string> withDescendants(const std::string& id) const;
    /// A model with only the selected objects and their descendants (same crs, transform, metadata).
    CityModel subset(const std::vector<std::string>& ids) const;
};

/// CRS as an EPSG code when one can be read from it ("EPSG:7415", "urn:ogc:def:crs:EPSG::25833",
/// "https://www.opengis.net/def/crs/EPSG/0/7415", and the AdV urns "urn:adv:crs:ETRS89_UTM32…" →
/// 25832, "…UTM33…" → 25833); 0 otherwise.
int crsEpsgCode(const std::string& crs);

/// True for the classes that are openings in a wall or roof ("Window", "Door").
bool isOpeningClass(const std::string& semanticClass);

/// Builds `surfaces` and `faceSurface` of `g` from its mesh's faceLabels (replacing any there):
/// edge-connected faces with the same label and normals within 10 degrees form one surface; each Window/Door surface gets as
/// parent the wall/roof surface it opens, found as the non-opening surface nearest to the
/// opening's centroid along the opening's normal whose faces are parallel to it (within 10°) and
/// contain the centroid's projection (the reveal depth of a sculpted opening is the distance).
/// An opening with no such surface keeps parent -1. Faces without a label get surface -1.
void assignSemanticSurfaces(CityGeometry& g);

/// Adds (or replaces) the LoD3 geometry of object `id`: a "Solid" of lod "3" with `mesh`
/// (faceLabels = semantic classes) and surfaces from assignSemanticSurfaces. Balconies: an
/// edge-connected part of `mesh` whose faces are all labelled "BuildingInstallation" becomes a
/// child object of type BuildingInstallation ("<id>-installation-<k>", a lod-3 Solid when closed,
/// else a MultiSurface) whose faces are OuterFloorSurface (facing up), OuterCeilingSurface (facing
/// down) or WallSurface, as CityJSON 2.0 and CityGML 2.0 model balconies; "BuildingInstallation"
/// faces that are part of the building's own shell get the same normal-based classes. Earlier
/// installations made this way are replaced. Returns the building's LoD3 geometry. Throws
/// InvalidArgumentError for an unknown id or when faceLabels is not one per face.
CityGeometry& setLod3Solid(CityModel& model, const std::string& id, Mesh mesh);

}  // namespace fenestra
