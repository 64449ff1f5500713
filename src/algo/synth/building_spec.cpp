#include "algo/synth/building_spec.h"

#include "model/atomic_file.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>

namespace fenestra::synth {

namespace {

using nlohmann::json;

const char* const kWallNames[4] = {"front", "right", "back", "left"};

std::string fmt(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

// Walks a JSON document keeping the path of the current field, so every error names the file and
// the field ("walls.front.windows[2].width"), and rejects unknown keys so a typo is not silently
// replaced by a default.
class SpecReader {
public:
    explicit SpecReader(std::string source) : m_source(std::move(source)) {}

    [[noreturn]] void typeError(const std::string& field, const std::string& expected) const {
        throw ParseError(m_source, "field " + field, "expected " + expected);
    }
    [[noreturn]] void rangeError(const std::string& field, const std::string& problem) const {
        throw InvalidArgumentError(m_source + ": field " + field + ": " + problem);
    }

    void requireObject(const json& j, const std::string& field, std::initializer_list<const char*> allowed) const {
        if (!j.is_object()) typeError(field.empty() ? "(top level)" : field, "an object");
        for (const auto& item : j.items()) {
            const std::string& key = item.key();  // not a structured binding: clang 14 cannot capture one in a lambda
            if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) == allowed.end())
                throw ParseError(m_source, "field " + join(field, key), "unknown field");
        }
    }

    static std::string join(const std::string& parent, const std::string& key) {
        return parent.empty() ? key : parent + "." + key;
    }

    double number(const json& obj, const std::string& parent, const char* key, double fallback) const {
        auto it = obj.find(key);
        if (it == obj.end()) return fallback;
        return numberValue(*it, join(parent, key));
    }
    double numberValue(const json& j, const std::string& field) const {
        if (!j.is_number()) typeError(field, "a number");
        const double v = j.get<double>();
        if (!std::isfinite(v)) typeError(field, "a finite number");
        return v;
    }
    int integer(const json& obj, const std::string& parent, const char* key, int fallback) const {
        auto it = obj.find(key);
        if (it == obj.end()) return fallback;
        if (!it->is_number_integer()) typeError(join(parent, key), "an integer");
        return it->get<int>();
    }
    std::string string(const json& obj, const std::string& parent, const char* key, const std::string& fallback) const {
        auto it = obj.find(key);
        if (it == obj.end()) return fallback;
        if (!it->is_string()) typeError(join(parent, key), "a string");
        return it->get<std::string>();
    }
    glm::dvec3 vec3(const json& obj, const std::string& parent, const char* key, glm::dvec3 fallback) const {
        auto it = obj.find(key);
        if (it == obj.end()) return fallback;
        const std::string field = join(parent, key);
        if (!it->is_array() || it->size() != 3) typeError(field, "an array of 3 numbers");
        return {numberValue((*it)[0], field + "[0]"), numberValue((*it)[1], field + "[1]"),
                numberValue((*it)[2], field + "[2]")};
    }
    std::vector<int> intList(const json& obj, const std::string& parent, const char* key) const {
        std::vector<int> out;
        auto it = obj.find(key);
        if (it == obj.end()) return out;
        const std::string field = join(parent, key);
        if (!it->is_array()) typeError(field, "an array of integers");
        for (std::size_t i = 0; i < it->size(); ++i) {
            if (!(*it)[i].is_number_integer()) typeError(field + "[" + std::to_string(i) + "]", "an integer");
            out.push_back((*it)[i].get<int>());
        }
        return out;
    }
    const json* array(const json& obj, const std::string& parent, const char* key) const {
        auto it = obj.find(key);
        if (it == obj.end()) return nullptr;
        if (!it->is_array()) typeError(join(parent, key), "an array");
        return &*it;
    }

    Opening opening(const json& j, const std::string& field, bool door) const {
        requireObject(j, field, {"u", "v", "width", "height", "depth"});
        Opening o;
        o.u = number(j, field, "u", 0.0);
        o.v = number(j, field, "v", 0.0);
        if (!j.contains("u")) typeError(join(field, "u"), "a number (required)");
        if (!door && !j.contains("v")) typeError(join(field, "v"), "a number (required)");
        if (!j.contains("width")) typeError(join(field, "width"), "a number (required)");
        if (!j.contains("height")) typeError(join(field, "height"), "a number (required)");
        o.width = number(j, field, "width", 0.0);
        o.height = number(j, field, "height", 0.0);
        o.depth = number(j, field, "depth", door ? 0.3 : 0.25);
        return o;
    }

    Balcony balcony(const json& j, const std::string& field) const {
        requireObject(j, field, {"u", "v", "width", "depth", "thickness", "railingHeight", "railingThickness"});
        for (const char* k : {"u", "v", "width"})
            if (!j.contains(k)) typeError(join(field, k), "a number (required)");
        Balcony b;
        b.u = number(j, field, "u", b.u);
        b.v = number(j, field, "v", b.v);
        b.width = number(j, field, "width", b.width);
        b.depth = number(j, field, "depth", b.depth);
        b.thickness = number(j, field, "thickness", b.thickness);
        b.railingHeight = number(j, field, "railingHeight", b.railingHeight);
        b.railingThickness = number(j, field, "railingThickness", b.railingThickness);
        return b;
    }

    WallSpec wall(const json& j, const std::string& field) const {
        requireObject(j, field, {"grid", "windows", "doors", "balconies", "cutouts"});
        WallSpec w;
        if (auto it = j.find("grid"); it != j.end()) {
            const std::string g = join(field, "grid");
            requireObject(*it, g, {"columns", "windowWidth", "windowHeight", "sill", "depth", "floors", "skipColumns"});
            if (!it->contains("columns")) typeError(join(g, "columns"), "an integer (required)");
            w.grid.columns = integer(*it, g, "columns", 0);
            w.grid.windowWidth = number(*it, g, "windowWidth", w.grid.windowWidth);
            w.grid.windowHeight = number(*it, g, "windowHeight", w.grid.windowHeight);
            w.grid.sill = number(*it, g, "sill", w.grid.sill);
            w.grid.depth = number(*it, g, "depth", w.grid.depth);
            w.grid.floors = intList(*it, g, "floors");
            w.grid.skipColumns = intList(*it, g, "skipColumns");
            if (w.grid.columns < 1) rangeError(join(g, "columns"), "must be at least 1");
        }
        if (const json* a = array(j, field, "windows"))
            for (std::size_t i = 0; i < a->size(); ++i)
                w.windows.push_back(opening((*a)[i], join(field, "windows") + "[" + std::to_string(i) + "]", false));
        if (const json* a = array(j, field, "doors"))
            for (std::size_t i = 0; i < a->size(); ++i)
                w.doors.push_back(opening((*a)[i], join(field, "doors") + "[" + std::to_string(i) + "]", true));
        if (const json* a = array(j, field, "balconies"))
            for (std::size_t i = 0; i < a->size(); ++i)
                w.balconies.push_back(balcony((*a)[i], join(field, "balconies") + "[" + std::to_string(i) + "]"));
        if (const json* a = array(j, field, "cutouts"))
            for (std::size_t i = 0; i < a->size(); ++i) {
                const std::string f = join(field, "cutouts") + "[" + std::to_string(i) + "]";
                const Opening o = opening((*a)[i], f, false);
                w.cutouts.push_back({o.u, o.v, o.width, o.height});
            }
        return w;
    }

    Occluder occluder(const json& j, const std::string& field) const {
        requireObject(j, field, {"shape", "center", "radius", "height", "min", "max", "kind"});
        Occluder o;
        const std::string shape = string(j, field, "shape", "");
        if (shape == "sphere") o.shape = OccluderShape::Sphere;
        else if (shape == "cylinder") o.shape = OccluderShape::Cylinder;
        else if (shape == "box") o.shape = OccluderShape::Box;
        else typeError(join(field, "shape"), "\"sphere\", \"cylinder\" or \"box\"");
        o.kind = string(j, field, "kind", "");
        if (o.shape == OccluderShape::Box) {
            if (!j.contains("min") || !j.contains("max")) typeError(join(field, "min/max"), "two arrays of 3 numbers");
            o.min = vec3(j, field, "min", {});
            o.max = vec3(j, field, "max", {});
        } else {
            if (!j.contains("center")) typeError(join(field, "center"), "an array of 3 numbers (required)");
            o.center = vec3(j, field, "center", {});
            o.radius = number(j, field, "radius", o.radius);
            o.height = number(j, field, "height", o.height);
        }
        return o;
    }

    ScannerSpec scanner(const json& j, const std::string& field) const {
        requireObject(j, field, {"mode", "distance", "height", "extend", "stationSpacing", "rangeMax",
                                 "elevationMinDeg", "elevationMaxDeg", "maxIncidenceDeg", "profileYawDeg",
                                 "crossedProfiles"});
        ScannerSpec s;
        const std::string mode = string(j, field, "mode", "mobile");
        if (mode == "mobile") s.mode = ScannerMode::Mobile;
        else if (mode == "stations") s.mode = ScannerMode::Stations;
        else typeError(join(field, "mode"), "\"mobile\" or \"stations\"");
        s.distance = number(j, field, "distance", s.distance);
        s.height = number(j, field, "height", s.height);
        s.extend = number(j, field, "extend", s.extend);
        s.stationSpacing = number(j, field, "stationSpacing", s.stationSpacing);
        s.rangeMax = number(j, field, "rangeMax", s.rangeMax);
        s.elevationMinDeg = number(j, field, "elevationMinDeg", s.elevationMinDeg);
        s.elevationMaxDeg = number(j, field, "elevationMaxDeg", s.elevationMaxDeg);
        s.maxIncidenceDeg = number(j, field, "maxIncidenceDeg", s.maxIncidenceDeg);
        s.profileYawDeg = number(j, field, "profileYawDeg", s.profileYawDeg);
        if (auto it = j.find("crossedProfiles"); it != j.end()) {
            if (!it->is_boolean()) typeError(join(field, "crossedProfiles"), "true or false");
            s.crossedProfiles = it->get<bool>();
        }
        return s;
    }

    BuildingSpec building(const json& j) const {
        requireObject(j, "", {"name", "origin", "yawDeg", "width", "depth", "floors", "parapet", "glass", "walls",
                              "occluders", "scanner"});
        BuildingSpec b;
        b.name = string(j, "", "name", b.name);
        b.origin = vec3(j, "", "origin", b.origin);
        b.yawDeg = number(j, "", "yawDeg", b.yawDeg);
        if (!j.contains("width")) typeError("width", "a number (required)");
        if (!j.contains("depth")) typeError("depth", "a number (required)");
        b.width = number(j, "", "width", b.width);
        b.depth = number(j, "", "depth", b.depth);
        const json* floors = array(j, "", "floors");
        if (!floors || floors->empty()) typeError("floors", "a non-empty array of floor heights (required)");
        for (std::size_t i = 0; i < floors->size(); ++i)
            b.floorHeights.push_back(numberValue((*floors)[i], "floors[" + std::to_string(i) + "]"));
        b.parapet = number(j, "", "parapet", b.parapet);
        const std::string glass = string(j, "", "glass", "open");
        if (glass == "open") b.glass = GlassMode::Open;
        else if (glass == "pane") b.glass = GlassMode::Pane;
        else typeError("glass", "\"open\" or \"pane\"");
        if (auto it = j.find("walls"); it != j.end()) {
            requireObject(*it, "walls", {"front", "right", "back", "left"});
            for (int w = 0; w < 4; ++w)
                if (auto wj = it->find(kWallNames[w]); wj != it->end())
                    b.walls[w] = wall(*wj, std::string("walls.") + kWallNames[w]);
        }
        if (const json* a = array(j, "", "occluders"))
            for (std::size_t i = 0; i < a->size(); ++i)
                b.occluders.push_back(occluder((*a)[i], "occluders[" + std::to_string(i) + "]"));
        if (auto it = j.find("scanner"); it != j.end()) b.scanner = scanner(*it, "scanner");
        return b;
    }

private:
    std::string m_source;
};

json vec3Json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

json openingJson(const Opening& o) {
    return {{"u", o.u}, {"v", o.v}, {"width", o.width}, {"height", o.height}, {"depth", o.depth}};
}

bool overlaps(const Opening& a, const Opening& b) {
    return a.u < b.u + b.width && b.u < a.u + a.width && a.v < b.v + b.height && b.v < a.v + a.height;
}

}  // namespace

const char* toString(GlassMode g) { return g == GlassMode::Open ? "open" : "pane"; }
const char* toString(ScannerMode m) { return m == ScannerMode::Mobile ? "mobile" : "stations"; }
const char* toString(OccluderShape s) {
    switch (s) {
        case OccluderShape::Sphere: return "sphere";
        case OccluderShape::Cylinder: return "cylinder";
        case OccluderShape::Box: return "box";
    }
    return "?";
}

double BuildingSpec::height() const {
    return std::accumulate(floorHeights.begin(), floorHeights.end(), 0.0) + parapet;
}

std::vector<double> BuildingSpec::floorLines() const {
    std::vector<double> lines{0.0};
    for (double h : floorHeights) lines.push_back(lines.back() + h);
    return lines;
}

BuildingSpec defaultBuilding() {
    BuildingSpec b;
    b.name = "default";
    b.width = 24.0;
    b.depth = 12.0;
    b.floorHeights = {4.0, 3.2, 3.2, 3.2, 3.2};
    b.parapet = 0.6;
    b.glass = GlassMode::Open;
    const std::vector<double> lines = b.floorLines();

    WallSpec& front = b.walls[0];
    front.grid.columns = 6;
    front.grid.windowWidth = 1.4;
    front.grid.windowHeight = 1.8;
    front.grid.sill = 0.9;
    front.grid.depth = 0.25;
    front.grid.floors = {1, 2, 3, 4};
    const double pitch = b.width / 6.0;
    for (int c : {0, 1, 3, 4, 5}) {
        Opening shop;
        shop.u = (c + 0.5) * pitch - 1.3;
        shop.v = 0.8;
        shop.width = 2.6;
        shop.height = 2.4;
        shop.depth = 0.15;
        shop.floor = 0;
        shop.column = c;
        front.windows.push_back(shop);
    }
    Opening door;
    door.u = 2.5 * pitch - 0.9;
    door.v = 0.0;
    door.width = 1.8;
    door.height = 2.7;
    door.depth = 0.4;
    door.floor = 0;
    door.column = 2;
    front.doors.push_back(door);
    for (int f : {2, 3, 4})
        for (int c : {1, 4}) {
            Balcony bal;
            bal.u = (c + 0.5) * pitch - 1.5;
            bal.v = lines[f];
            bal.width = 3.0;
            bal.depth = 1.2;
            front.balconies.push_back(bal);
        }

    WallSpec& right = b.walls[1];
    right.grid = {3, 1.2, 1.6, 1.0, 0.2, {1, 2, 3, 4}, {}};
    WallSpec& back = b.walls[2];
    back.grid = {6, 1.2, 1.6, 1.0, 0.2, {}, {}};
    WallSpec& left = b.walls[3];
    left.grid = {2, 1.0, 1.4, 1.0, 0.2, {1, 2, 3, 4}, {}};
    return b;
}

BuildingSpec tallGroundFloorBuilding() {
    BuildingSpec b;
    b.name = "tall-ground";
    b.width = 30.0;
    b.depth = 12.0;
    b.floorHeights = {6.6, 3.2, 3.2, 3.2, 3.2, 3.2};
    b.parapet = 0.6;
    b.glass = GlassMode::Open;
    b.walls[0].grid = {10, 1.3, 1.8, 0.7, 0.25, {1, 2, 3, 4, 5}, {}};
    b.walls[1].grid = {3, 1.2, 1.6, 0.8, 0.2, {1, 2, 3, 4, 5}, {}};
    b.walls[2].grid = {10, 1.2, 1.6, 0.8, 0.2, {1, 2, 3, 4, 5}, {}};
    b.walls[3].grid = {3, 1.2, 1.6, 0.8, 0.2, {1, 2, 3, 4, 5}, {}};
    return b;
}

BuildingSpec gabledShopsBuilding() {
    BuildingSpec b;
    b.name = "gabled-shops";
    b.width = 24.0;
    b.depth = 10.0;
    b.floorHeights = {4.0, 3.2, 3.2, 3.0};
    b.parapet = 0.0;
    b.glass = GlassMode::Open;
    WallSpec& front = b.walls[0];
    front.grid = {8, 1.2, 1.6, 0.8, 0.25, {1, 2, 3}, {}};
    const double pitch = 3.0;
    for (int c = 0; c < 8; ++c) {
        Opening o;
        o.floor = 0;
        o.column = c;
        if (c == 0 || c == 3 || c == 4 || c == 7) {  // shop doors down to the ground
            o.u = (c + 0.5) * pitch - 0.6;
            o.v = 0.0;
            o.width = 1.2;
            o.height = 2.5;
            o.depth = 0.3;
            front.doors.push_back(o);
        } else {  // shop windows
            o.u = (c + 0.5) * pitch - 1.1;
            o.v = 0.6;
            o.width = 2.2;
            o.height = 2.4;
            o.depth = 0.15;
            front.windows.push_back(o);
        }
    }
    // A two-storey house on the left, the gable of three storeys in the middle, a set-back on the right.
    front.cutouts = {{0.0, 7.2, 9.0, 6.2}, {15.0, 10.4, 9.0, 3.0}};
    b.walls[1].grid = {2, 1.2, 1.6, 0.8, 0.2, {1, 2}, {}};
    b.walls[2].grid = {8, 1.2, 1.6, 0.8, 0.2, {1, 2}, {}};
    b.walls[3].grid = {2, 1.2, 1.6, 0.8, 0.2, {1}, {}};
    return b;
}

BuildingSpec namedBuilding(const std::string& name) {
    if (name == "default") return defaultBuilding();
    if (name == "tall-ground") return tallGroundFloorBuilding();
    if (name == "gabled-shops") return gabledShopsBuilding();
    throw InvalidArgumentError("building '" + name + "': expected default, tall-ground or gabled-shops");
}

std::vector<WallSpec> expandedWalls(const BuildingSpec& spec) {
    const std::vector<double> lines = spec.floorLines();
    std::vector<WallSpec> out;
    for (int w = 0; w < 4; ++w) {
        const WallSpec& in = spec.walls[w];
        WallSpec e;
        const WindowGrid& g = in.grid;
        if (g.columns > 0) {
            const std::string field = std::string("walls.") + kWallNames[w] + ".grid";
            const double pitch = spec.wallWidth(w) / g.columns;
            if (!(g.windowWidth > 0.0) || !(g.windowHeight > 0.0) || !(g.depth > 0.0))
                throw InvalidArgumentError("building spec: field " + field +
                                           ": windowWidth, windowHeight and depth must be > 0");
            if (g.windowWidth >= pitch)
                throw InvalidArgumentError("building spec: field " + field + ".windowWidth: " + fmt(g.windowWidth) +
                                           " m does not fit a column of " + fmt(pitch) + " m");
            std::vector<int> floors = g.floors;
            if (floors.empty())
                for (int f = 0; f < static_cast<int>(spec.floorHeights.size()); ++f) floors.push_back(f);
            for (int f : floors) {
                if (f < 0 || f >= static_cast<int>(spec.floorHeights.size()))
                    throw InvalidArgumentError("building spec: field " + field + ".floors: floor " + std::to_string(f) +
                                               " does not exist (the building has " +
                                               std::to_string(spec.floorHeights.size()) + " floors)");
                if (g.sill < 0.0 || g.sill + g.windowHeight >= spec.floorHeights[f])
                    throw InvalidArgumentError("building spec: field " + field + ": sill + windowHeight (" +
                                               fmt(g.sill + g.windowHeight) + " m) does not fit floor " +
                                               std::to_string(f) + " (" + fmt(spec.floorHeights[f]) + " m)");
                for (int c = 0; c < g.columns; ++c) {
                    if (std::find(g.skipColumns.begin(), g.skipColumns.end(), c) != g.skipColumns.end()) continue;
                    Opening o;
                    o.u = (c + 0.5) * pitch - 0.5 * g.windowWidth;
                    o.v = lines[f] + g.sill;
                    o.width = g.windowWidth;
                    o.height = g.windowHeight;
                    o.depth = g.depth;
                    o.floor = f;
                    o.column = c;
                    e.windows.push_back(o);
                }
            }
        }
        // Grid windows in a cutout are not built: the outline decides where the grid has windows.
        auto inCutout = [&](const Opening& o) {
            for (const Cutout& c : in.cutouts)
                if (o.u < c.u + c.width && c.u < o.u + o.width && o.v < c.v + c.height && c.v < o.v + o.height) return true;
            return false;
        };
        e.windows.erase(std::remove_if(e.windows.begin(), e.windows.end(), inCutout), e.windows.end());
        e.windows.insert(e.windows.end(), in.windows.begin(), in.windows.end());
        e.cutouts = in.cutouts;
        e.doors = in.doors;
        e.balconies = in.balconies;
        e.grid = in.grid;
        out.push_back(std::move(e));
    }
    return out;
}

void validate(const BuildingSpec& spec, const std::string& source) {
    auto fail = [&](const std::string& field, const std::string& problem) {
        throw InvalidArgumentError(source + ": field " + field + ": " + problem);
    };
    if (!(spec.width > 0.0)) fail("width", "must be > 0");
    if (!(spec.depth > 0.0)) fail("depth", "must be > 0");
    if (spec.floorHeights.empty()) fail("floors", "at least one floor is needed");
    for (std::size_t i = 0; i < spec.floorHeights.size(); ++i)
        if (!(spec.floorHeights[i] > 0.0)) fail("floors[" + std::to_string(i) + "]", "must be > 0");
    if (!(spec.parapet >= 0.0)) fail("parapet", "must be >= 0");
    const double height = spec.height();
    const double maxDepth = 0.5 * std::min(spec.width, spec.depth);

    std::vector<WallSpec> walls;
    try {
        walls = expandedWalls(spec);
    } catch (const InvalidArgumentError& e) {
        std::string what = e.what();
        const std::string prefix = "building spec: ";
        if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
        throw InvalidArgumentError(source + ": " + what);
    }
    for (int w = 0; w < 4; ++w) {
        const std::string wallField = std::string("walls.") + kWallNames[w];
        const double ww = spec.wallWidth(w);
        std::vector<std::pair<const Opening*, std::string>> all;
        for (std::size_t i = 0; i < walls[w].windows.size(); ++i) {
            const Opening& o = walls[w].windows[i];
            all.emplace_back(&o, o.column >= 0 && i < walls[w].windows.size() - spec.walls[w].windows.size()
                                     ? wallField + ".grid (floor " + std::to_string(o.floor) + ", column " +
                                           std::to_string(o.column) + ")"
                                     : wallField + ".windows[" +
                                           std::to_string(i - (walls[w].windows.size() - spec.walls[w].windows.size())) +
                                           "]");
        }
        for (std::size_t i = 0; i < walls[w].doors.size(); ++i)
            all.emplace_back(&walls[w].doors[i], wallField + ".doors[" + std::to_string(i) + "]");
        for (const auto& [o, field] : all) {
            if (!(o->width > 0.0) || !(o->height > 0.0)) fail(field, "width and height must be > 0");
            if (!(o->depth > 0.0) || o->depth >= maxDepth)
                fail(field + ".depth", "must be > 0 and < " + fmt(maxDepth) + " m (half the footprint)");
            if (o->u < 0.0 || o->v < 0.0 || o->u + o->width > ww || o->v + o->height > height)
                fail(field, "the opening [" + fmt(o->u) + ", " + fmt(o->u + o->width) + "] x [" + fmt(o->v) + ", " +
                                fmt(o->v + o->height) + "] m lies outside the wall (" + fmt(ww) + " x " +
                                fmt(height) + " m)");
        }
        for (std::size_t a = 0; a < all.size(); ++a)
            for (std::size_t b = a + 1; b < all.size(); ++b)
                if (overlaps(*all[a].first, *all[b].first)) fail(all[b].second, "overlaps " + all[a].second);
        for (std::size_t c = 0; c < walls[w].cutouts.size(); ++c) {
            const Cutout& k = walls[w].cutouts[c];
            const std::string field = wallField + ".cutouts[" + std::to_string(c) + "]";
            if (!(k.width > 0.0) || !(k.height > 0.0)) fail(field, "width and height must be > 0");
            Opening box;
            box.u = k.u;
            box.v = k.v;
            box.width = k.width;
            box.height = k.height;
            for (const auto& [o, of] : all)
                if (overlaps(*o, box)) fail(of, "overlaps " + field + " (no wall there)");
        }
        for (std::size_t i = 0; i < walls[w].balconies.size(); ++i) {
            const Balcony& b = walls[w].balconies[i];
            const std::string field = wallField + ".balconies[" + std::to_string(i) + "]";
            if (!(b.width > 0.0) || !(b.depth > 0.0) || !(b.thickness > 0.0))
                fail(field, "width, depth and thickness must be > 0");
            if (b.railingHeight < 0.0 || (b.railingHeight > 0.0 && !(b.railingThickness > 0.0 && b.railingThickness < b.depth)))
                fail(field, "railingHeight must be >= 0 and railingThickness in (0, depth)");
            if (b.u < 0.0 || b.u + b.width > ww || b.v - b.thickness < 0.0 || b.v + b.railingHeight > height)
                fail(field, "the balcony lies outside the wall (" + fmt(ww) + " x " + fmt(height) + " m)");
        }
    }
    for (std::size_t i = 0; i < spec.occluders.size(); ++i) {
        const Occluder& o = spec.occluders[i];
        const std::string field = "occluders[" + std::to_string(i) + "]";
        if (o.shape == OccluderShape::Box) {
            if (!(o.min.x < o.max.x && o.min.y < o.max.y && o.min.z < o.max.z)) fail(field, "min must be < max");
        } else {
            if (!(o.radius > 0.0)) fail(field + ".radius", "must be > 0");
            if (o.shape == OccluderShape::Cylinder && !(o.height > 0.0)) fail(field + ".height", "must be > 0");
        }
    }
    const ScannerSpec& s = spec.scanner;
    if (!(s.distance > 0.0)) fail("scanner.distance", "must be > 0 (the path runs in front of wall 0)");
    if (!(s.height > 0.0)) fail("scanner.height", "must be > 0");
    if (!(s.extend >= 0.0)) fail("scanner.extend", "must be >= 0");
    if (!(s.stationSpacing > 0.0)) fail("scanner.stationSpacing", "must be > 0");
    if (!(s.rangeMax > 0.0)) fail("scanner.rangeMax", "must be > 0");
    if (!(s.elevationMinDeg >= -90.0 && s.elevationMinDeg < s.elevationMaxDeg && s.elevationMaxDeg <= 90.0))
        fail("scanner.elevationMinDeg/elevationMaxDeg", "need -90 <= min < max <= 90");
    if (!(s.maxIncidenceDeg > 0.0 && s.maxIncidenceDeg <= 90.0)) fail("scanner.maxIncidenceDeg", "must be in (0, 90]");
    if (!(std::abs(s.profileYawDeg) <= 75.0)) fail("scanner.profileYawDeg", "must be within -75 … 75 degrees");
}

BuildingSpec buildingSpecFromJson(const std::string& jsonText, const std::string& source) {
    json j;
    try {
        j = json::parse(jsonText);
    } catch (const json::parse_error& e) {
        throw ParseError(source, "byte " + std::to_string(e.byte), "malformed JSON");
    }
    SpecReader reader(source);
    BuildingSpec spec = reader.building(j);
    validate(spec, source);
    return spec;
}

BuildingSpec loadBuildingSpec(const std::string& path) { return buildingSpecFromJson(readFile(path), path); }

std::string buildingSpecToJson(const BuildingSpec& spec) {
    json j;
    j["name"] = spec.name;
    j["origin"] = vec3Json(spec.origin);
    j["yawDeg"] = spec.yawDeg;
    j["width"] = spec.width;
    j["depth"] = spec.depth;
    j["floors"] = spec.floorHeights;
    j["parapet"] = spec.parapet;
    j["glass"] = toString(spec.glass);
    json walls = json::object();
    for (int w = 0; w < 4; ++w) {
        const WallSpec& ws = spec.walls[w];
        json wj = json::object();
        if (ws.grid.columns > 0)
            wj["grid"] = {{"columns", ws.grid.columns},     {"windowWidth", ws.grid.windowWidth},
                          {"windowHeight", ws.grid.windowHeight}, {"sill", ws.grid.sill},
                          {"depth", ws.grid.depth},         {"floors", ws.grid.floors},
                          {"skipColumns", ws.grid.skipColumns}};
        if (!ws.windows.empty()) {
            wj["windows"] = json::array();
            for (const auto& o : ws.windows) wj["windows"].push_back(openingJson(o));
        }
        if (!ws.doors.empty()) {
            wj["doors"] = json::array();
            for (const auto& o : ws.doors) wj["doors"].push_back(openingJson(o));
        }
        if (!ws.cutouts.empty()) {
            wj["cutouts"] = json::array();
            for (const auto& c : ws.cutouts) wj["cutouts"].push_back({{"u", c.u}, {"v", c.v}, {"width", c.width}, {"height", c.height}});
        }
        if (!ws.balconies.empty()) {
            wj["balconies"] = json::array();
            for (const auto& b : ws.balconies)
                wj["balconies"].push_back({{"u", b.u},
                                           {"v", b.v},
                                           {"width", b.width},
                                           {"depth", b.depth},
                                           {"thickness", b.thickness},
                                           {"railingHeight", b.railingHeight},
                                           {"railingThickness", b.railingThickness}});
        }
        walls[kWallNames[w]] = wj;
    }
    j["walls"] = walls;
    j["occluders"] = json::array();
    for (const auto& o : spec.occluders) {
        json oj = {{"shape", toString(o.shape)}};
        if (!o.kind.empty()) oj["kind"] = o.kind;
        if (o.shape == OccluderShape::Box) {
            oj["min"] = vec3Json(o.min);
            oj["max"] = vec3Json(o.max);
        } else {
            oj["center"] = vec3Json(o.center);
            oj["radius"] = o.radius;
            if (o.shape == OccluderShape::Cylinder) oj["height"] = o.height;
        }
        j["occluders"].push_back(oj);
    }
    const ScannerSpec& s = spec.scanner;
    j["scanner"] = {{"mode", toString(s.mode)},
                    {"distance", s.distance},
                    {"height", s.height},
                    {"extend", s.extend},
                    {"stationSpacing", s.stationSpacing},
                    {"rangeMax", s.rangeMax},
                    {"elevationMinDeg", s.elevationMinDeg},
                    {"elevationMaxDeg", s.elevationMaxDeg},
                    {"maxIncidenceDeg", s.maxIncidenceDeg},
                    {"profileYawDeg", s.profileYawDeg},
                    {"crossedProfiles", s.crossedProfiles}};
    return j.dump(2) + "\n";
}

}  // namespace fenestra::synth
