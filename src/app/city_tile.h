#pragma once
// A city model tile in the studio (issue 13): every Building and BuildingPart of a CityGML or
// CityJSON file (io/city_model_io.h) shown in the City view (app/city_view.h), one of them picked
// with the mouse through Embree, its id, type, attributes and semantic surface counts in the City
// panel, and the LiDAR workflow started on it.
//
// The tile is what the user looks at, not part of the document: opening one or picking a building
// changes no document and takes no undo step. Starting the LiDAR workflow does edit the document:
// the building (with its parts, at its highest LoD, coplanar faces merged — the coarse model
// `enhance --mesh TILE --building ID` uses) becomes the document's only mesh layer, which is the
// coarse model facade-split, fit-templates, sculpt, enhance and the sculpt view take, as ONE undo
// step that also closes the mesh layers there were (point clouds stay). The layer's file is
// "TILE#ID" (io/scan_layer_io.h cityBuildingSource), so a saved project reopens it.
//
// Actions (in the studio's one registry):
//   city-open PATH          read a tile (.gml .xml .json .city.json .jsonl) and show the City view
//   city-select ID|none     pick a Building or BuildingPart by id (what a click in the view runs)
//   city-lidar [ID]         Ctrl+L: the picked (or given) object's building becomes the coarse model
// Errors: what readCityModel throws (naming the file) for city-open; InvalidArgumentError for an
// unknown id; InvalidStateError for city-select / city-lidar without a tile or a selection.

#include "model/actions/action_registry.h"
#include "model/city_model.h"
#include "model/mesh.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fenestra {

class Studio;

/// One pickable object of the tile: a Building or a BuildingPart with geometry of its own.
struct CityTileObject {
    std::string id;
    std::string type;      // "Building" or "BuildingPart"
    std::string building;  // the top-level Building it belongs to (its own id for a Building)
    std::string lod;       // of the geometry shown (its highest)
    nlohmann::json attributes = nlohmann::json::object();
    /// Semantic surfaces of the shown geometry by class ("WallSurface" → 4); a geometry without
    /// semantics counts its faces by inferred class (Roof/Wall/Ground from the normal).
    std::map<std::string, int> surfaces;
    /// The object's own geometry (not its parts'), world = origin + vertex: drawn and picked.
    std::shared_ptr<const Mesh> mesh;
};

class CityTile {
public:
    /// Reads `path`; on success replaces the tile and clears the selection. Throws what
    /// readCityModel throws, InvalidArgumentError when the file has no building with geometry
    /// (the previous tile is then kept).
    void open(const std::string& path);
    bool empty() const { return m_objects.empty(); }
    const std::string& path() const { return m_path; }
    const CityModel& model() const { return m_model; }
    const std::vector<CityTileObject>& objects() const { return m_objects; }
    /// Index into objects() of `id`, or -1.
    int indexOf(const std::string& id) const;
    /// Selects by id ("" or "none" clears). Throws InvalidArgumentError for an id that is not a
    /// pickable object of the tile, InvalidStateError without a tile.
    void select(const std::string& id);
    /// The selected object, or nullptr.
    const CityTileObject* selected() const { return m_selected >= 0 ? &m_objects[static_cast<std::size_t>(m_selected)] : nullptr; }
    int selectedIndex() const { return m_selected; }
    /// Incremented by open() (views rebuild their buffers and picking scene) and by select().
    std::uint64_t version() const { return m_version; }
    std::uint64_t selectionVersion() const { return m_selectionVersion; }
    /// What the City panel shows for `o`: "id", "type …", "part of …", one line per attribute
    /// ("name = value", JSON values as written), one per surface class ("WallSurface: 4").
    std::vector<std::string> describe(const CityTileObject& o) const;
    /// The coarse model of `o`'s building: the building and its parts at their highest LoD, holes
    /// bridged, coplanar faces merged, faceLabels kept (what `enhance --mesh TILE --building ID` uses).
    Mesh coarseModel(const CityTileObject& o) const;

private:
    std::string m_path;
    CityModel m_model;
    std::vector<CityTileObject> m_objects;
    int m_selected = -1;
    std::uint64_t m_version = 0;
    std::uint64_t m_selectionVersion = 0;
};

/// Registers city-open, city-select and city-lidar (see above) on `registry`; they act on
/// `studio.cityTile()` and show the City view (city-open) or the Scan view (city-lidar).
void registerCityActions(ActionRegistry& registry, Studio& studio);

}  // namespace fenestra
