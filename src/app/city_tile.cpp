#include "app/city_tile.h"

#include "app/studio.h"
#include "io/city_model_io.h"
#include "io/scan_layer_io.h"
#include "model/commands/point_commands.h"
#include "model/error.h"
#include "model/undo_stack.h"

#include <filesystem>

namespace fenestra {
namespace {

// The object alone (its parts are objects of their own in the tile): a one-object model, so
// cityObjectMesh gives its own geometry with holes bridged and classes inferred where missing.
Mesh ownMesh(const CityModel& model, const CityObject& o) {
    CityModel solo;
    solo.crs = model.crs;
    CityObject copy = o;
    copy.parents.clear();
    copy.children.clear();
    solo.objects.push_back(std::move(copy));
    return cityObjectMesh(solo, o.id);
}

std::map<std::string, int> surfaceCounts(const CityGeometry& g, const Mesh& mesh) {
    std::map<std::string, int> out;
    if (!g.surfaces.empty()) {
        for (const SemanticSurface& s : g.surfaces) ++out[s.type];
    } else {
        for (const std::string& l : mesh.faceLabels) ++out[l.empty() ? "unclassified face" : l + " (inferred)"];
    }
    return out;
}

void showView(Studio& studio, const std::string& name) {
    View* v = studio.view(name);
    if (!v) return;  // no graphics (scripts, the CLI's run)
    const auto& views = studio.views();
    for (std::size_t i = 0; i < views.size(); ++i)
        if (views[i].get() == v) studio.setSecondaryView(static_cast<int>(i));
}

}  // namespace

void CityTile::open(const std::string& path) {
    CityModel model = readCityModel(path);
    std::vector<CityTileObject> objects;
    for (const CityObject& o : model.objects) {
        if (o.type != "Building" && o.type != "BuildingPart") continue;
        const CityGeometry* g = o.highestLod();
        if (!g || g->mesh.faces.empty()) continue;
        CityTileObject t;
        t.id = o.id;
        t.type = o.type;
        t.lod = g->lod;
        t.attributes = o.attributes.is_object() ? o.attributes : nlohmann::json::object();
        // The top-level Building: follow parents up (BuildingPart of a BuildingPart is allowed).
        const CityObject* top = &o;
        for (int guard = 0; guard < 16 && !top->parents.empty(); ++guard) {
            const CityObject* p = model.find(top->parents.front());
            if (!p) break;
            top = p;
        }
        t.building = top->id;
        auto mesh = std::make_shared<Mesh>(ownMesh(model, o));
        t.surfaces = surfaceCounts(*g, *mesh);
        t.mesh = std::move(mesh);
        objects.push_back(std::move(t));
    }
    if (objects.empty()) throw InvalidArgumentError(path + ": no Building or BuildingPart with geometry in this city model");
    m_path = path;
    m_model = std::move(model);
    m_objects = std::move(objects);
    m_selected = -1;
    ++m_version;
    ++m_selectionVersion;
}

int CityTile::indexOf(const std::string& id) const {
    for (std::size_t i = 0; i < m_objects.size(); ++i)
        if (m_objects[i].id == id) return static_cast<int>(i);
    return -1;
}

void CityTile::select(const std::string& id) {
    if (empty()) throw InvalidStateError("no city model tile is open (city-open PATH)");
    int index = -1;
    if (!id.empty() && id != "none") {
        index = indexOf(id);
        if (index < 0) {
            std::string known;
            for (std::size_t i = 0; i < m_objects.size() && i < 4; ++i) known += (i ? ", " : "") + m_objects[i].id;
            throw InvalidArgumentError(m_path + ": no Building or BuildingPart with geometry has the id '" + id + "' (e.g. " + known + ")");
        }
    }
    if (index == m_selected) return;
    m_selected = index;
    ++m_selectionVersion;
}

std::vector<std::string> CityTile::describe(const CityTileObject& o) const {
    std::vector<std::string> lines;
    lines.push_back("id " + o.id);
    lines.push_back("type " + o.type + ", LoD " + o.lod);
    if (o.building != o.id) lines.push_back("part of " + o.building);
    if (const CityObject* c = m_model.find(o.id); c && !c->children.empty()) {
        std::string parts;
        for (const auto& k : c->children) parts += (parts.empty() ? "" : ", ") + k;
        lines.push_back("parts " + parts);
    }
    for (const auto& [k, v] : o.attributes.items()) lines.push_back(k + " = " + (v.is_string() ? v.get<std::string>() : v.dump()));
    for (const auto& [cls, n] : o.surfaces) lines.push_back(cls + ": " + std::to_string(n));
    return lines;
}

Mesh CityTile::coarseModel(const CityTileObject& o) const { return cityBuildingMesh(m_model, o.building); }

void registerCityActions(ActionRegistry& r, Studio& studio) {
    r.add({"city-open", "Open city model tile…", "city-open PATH",
           "Reads a CityGML or CityJSON tile and shows all its buildings in the City view (click one to pick it).", "", OpCategory::None,
           nullptr, [&studio](Session&, const ActionArgs& a) {
               studio.cityTile().open(a.filePath(a.word(0, "city model path")));
               showView(studio, "City");
               studio.requestRedraw();
           }});
    r.add({"city-select", "Pick building", "city-select ID|none",
           "Picks a Building or BuildingPart of the open tile by id (a click in the City view does this).", "", OpCategory::None,
           [&studio](const Session&) { return !studio.cityTile().empty(); }, [&studio](Session&, const ActionArgs& a) {
               studio.cityTile().select(a.positional.empty() ? std::string() : a.positional.front());
               studio.requestRedraw();
           }});
    r.add({"city-lidar", "Start LiDAR workflow on building", "city-lidar [ID]",
           "Makes the picked (or given) building, with its parts, the coarse model of the scan workflow (facade-split, enhance, sculpt): "
           "it replaces the mesh layers, one undo step.",
           "Ctrl+L", OpCategory::None, [&studio](const Session&) { return studio.cityTile().selected() != nullptr; },
           [&studio](Session& s, const ActionArgs& a) {
               CityTile& tile = studio.cityTile();
               if (!a.positional.empty()) tile.select(a.positional.front());
               const CityTileObject* o = tile.selected();
               if (!o) throw InvalidStateError("no building picked: click one in the City view (or city-lidar ID)");
               ScanLayer layer;
               layer.name = o->building;
               layer.sourcePath = cityBuildingSource(tile.path(), o->building);
               layer.mesh = std::make_shared<const Mesh>(tile.coarseModel(*o));
               std::vector<ScanLayerId> meshes;
               for (const ScanLayer& l : s.document().scans().all())
                   if (l.isMesh()) meshes.push_back(l.id);
               Transaction tx(s.undoStack(), "LiDAR workflow on " + o->building);
               for (ScanLayerId id : meshes) tx.add(std::make_unique<RemoveScanLayer>(id));
               tx.add(std::make_unique<AddScanLayer>(std::move(layer)));
               tx.commit();
               studio.log(LogEntry::Info, "coarse model: building " + o->building + " of " + std::filesystem::path(tile.path()).filename().string() +
                                              " (" + std::to_string(s.document().scans().all().back().mesh->faces.size()) +
                                              " faces); open its scan and run facade-split or enhance");
               showView(studio, "Scan");
           }});
}

}  // namespace fenestra
