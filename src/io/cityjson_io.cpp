// CityJSON 1.0–2.0 with nlohmann-json: "transform" (scale/translate), MultiSurface,
// CompositeSurface, Solid, MultiSolid and CompositeSolid boundaries, semantics → face labels.

#include "io/formats.h"
#include "io/io_detail.h"

#include <nlohmann/json.hpp>

namespace fenestra::io_detail {
namespace {

using nlohmann::json;

glm::dvec3 newell(const std::vector<glm::dvec3>& ring) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec3& a = ring[i];
        const glm::dvec3& b = ring[(i + 1) % ring.size()];
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    const double l = glm::length(n);
    return l > 0 ? n / l : n;
}

double lodOf(const json& g) {
    const auto it = g.find("lod");
    if (it == g.end()) return 0.0;
    if (it->is_number()) return it->get<double>();
    if (it->is_string()) {
        double v = 0.0;
        const std::string s = it->get<std::string>();
        parseDouble(s.data(), s.data() + s.size(), v);
        return v;
    }
    return 0.0;
}

struct Context {
    const std::string& path;
    const std::vector<glm::dvec3>& vertices;
    Mesh& mesh;
    std::size_t holes = 0, inferred = 0, degenerate = 0;
};

/// One surface: [outer ring, inner rings…]; `semantic` is the surface's index into `surfaces` or null.
void addSurface(Context& c, const json& surface, const json* semantic, const json* surfaces, const std::string& objectType,
                const std::string& where) {
    if (!surface.is_array() || surface.empty() || !surface[0].is_array())
        throw ParseError(c.path, "", where + ": a surface must be an array of rings");
    auto ringOf = [&](const json& r, std::vector<std::uint32_t>& ids) {
        if (!r.is_array()) throw ParseError(c.path, "", where + ": a ring must be an array of vertex indices");
        for (const auto& idx : r) {
            if (!idx.is_number_integer() || idx.get<long long>() < 0 || idx.get<std::size_t>() >= c.vertices.size())
                throw ParseError(c.path, "", where + ": vertex index " + idx.dump() + " is out of range (" +
                                                 std::to_string(c.vertices.size()) + " vertices)");
            ids.push_back(idx.get<std::uint32_t>());
        }
        if (ids.size() >= 2 && ids.front() == ids.back()) ids.pop_back();
    };
    std::vector<std::uint32_t> f;
    ringOf(surface[0], f);
    std::vector<glm::dvec3> pts;
    for (auto v : f) pts.push_back(c.vertices[v]);
    if (f.size() < 3) {
        ++c.degenerate;
        return;
    }
    if (surface.size() > 1) {
        // Inner rings: one keyhole face per surface, as for CityGML (polygon_holes.cpp).
        std::vector<std::uint32_t> all = f;
        std::vector<std::size_t> outer(f.size());
        for (std::size_t k = 0; k < f.size(); ++k) outer[k] = k;
        std::vector<std::vector<std::size_t>> holes;
        for (std::size_t r = 1; r < surface.size(); ++r) {
            std::vector<std::uint32_t> h;
            ringOf(surface[r], h);
            if (h.size() < 3) continue;
            holes.emplace_back();
            for (auto v : h) {
                holes.back().push_back(all.size());
                all.push_back(v);
            }
        }
        std::vector<glm::dvec3> allPts;
        for (auto v : all) allPts.push_back(c.vertices[v]);
        std::vector<std::uint32_t> keyhole;
        for (auto k : bridgeHoles(allPts, outer, holes)) keyhole.push_back(all[k]);
        f = std::move(keyhole);
        ++c.holes;
    }
    std::string label;
    if (semantic && semantic->is_number_integer() && surfaces && surfaces->is_array()) {
        const auto k = semantic->get<long long>();
        if (k >= 0 && static_cast<std::size_t>(k) < surfaces->size()) {
            const auto& s = (*surfaces)[static_cast<std::size_t>(k)];
            if (s.contains("type") && s["type"].is_string()) label = s["type"].get<std::string>();
        }
    }
    if (label.empty()) {
        // Buildings without semantics: walls, roofs and ground told apart by the normal, as for CityGML.
        const glm::dvec3 n = newell(pts);
        label = objectType.starts_with("Building") || objectType.empty()
                    ? (n.z > 0.5 ? "RoofSurface" : (n.z < -0.5 ? "GroundSurface" : "WallSurface"))
                    : objectType;
        ++c.inferred;
    }
    c.mesh.faces.push_back(std::move(f));
    c.mesh.faceLabels.push_back(label);
}

/// Walks `boundaries` down `depth` levels of shells/solids to the surfaces, with `values` alongside.
void walk(Context& c, const json& boundaries, const json* values, const json* surfaces, int depth, const std::string& type,
          const std::string& where) {
    if (!boundaries.is_array()) throw ParseError(c.path, "", where + ": boundaries must be an array");
    for (std::size_t i = 0; i < boundaries.size(); ++i) {
        const json* v = (values && values->is_array() && i < values->size()) ? &(*values)[i] : nullptr;
        const std::string w = where + "[" + std::to_string(i) + "]";
        if (depth == 0)
            addSurface(c, boundaries[i], v, surfaces, type, w);
        else
            walk(c, boundaries[i], v, surfaces, depth - 1, type, w);
    }
}

}  // namespace

Mesh readCityJsonMeshUnchecked(const std::string& path, MeshFileInfo& info);

Mesh readCityJsonMesh(const std::string& path, MeshFileInfo& info) {
    try {
        return readCityJsonMeshUnchecked(path, info);
    } catch (const json::exception& e) {
        // A member of the wrong JSON type ("type": 5, "lod": [] …) somewhere not checked explicitly.
        throw ParseError(path, "", std::string("unexpected CityJSON content (") + e.what() + ")");
    }
}

Mesh readCityJsonMeshUnchecked(const std::string& path, MeshFileInfo& info) {
    const MappedFile file(path);
    json doc;
    try {
        doc = json::parse(file.data(), file.data() + file.size());
    } catch (const json::parse_error& e) {
        throw ParseError(path, byteWhere(e.byte), std::string("invalid JSON (") + e.what() + ")");
    }
    if (!doc.is_object() || doc.value("type", std::string()) != "CityJSON")
        throw ParseError(path, "", "not a CityJSON file (no \"type\": \"CityJSON\")");
    if (!doc.contains("vertices") || !doc["vertices"].is_array()) throw ParseError(path, "", "CityJSON has no \"vertices\" array");
    if (!doc.contains("CityObjects") || !doc["CityObjects"].is_object()) throw ParseError(path, "", "CityJSON has no \"CityObjects\"");
    glm::dvec3 scale(1.0), translate(0.0);
    if (doc.contains("transform")) {
        const auto& t = doc["transform"];
        try {
            for (int k = 0; k < 3; ++k) {
                scale[k] = t.at("scale").at(k).get<double>();
                translate[k] = t.at("translate").at(k).get<double>();
            }
        } catch (const json::exception&) {
            throw ParseError(path, "", "CityJSON \"transform\" needs numeric scale and translate arrays of 3");
        }
    }
    std::vector<glm::dvec3> vertices;
    vertices.reserve(doc["vertices"].size());
    for (std::size_t i = 0; i < doc["vertices"].size(); ++i) {
        const auto& v = doc["vertices"][i];
        if (!v.is_array() || v.size() < 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
            throw ParseError(path, "", "vertices[" + std::to_string(i) + "] is not an array of 3 numbers");
        const glm::dvec3 p(v[0].get<double>() * scale.x + translate.x, v[1].get<double>() * scale.y + translate.y,
                           v[2].get<double>() * scale.z + translate.z);
        vertices.push_back(p);
    }
    Mesh mesh;
    mesh.vertices = vertices;
    Context c{path, vertices, mesh};
    double maxLodSeen = 0.0;
    std::size_t skippedTypes = 0;
    for (const auto& [id, obj] : doc["CityObjects"].items()) {
        if (!obj.contains("geometry") || !obj["geometry"].is_array()) continue;
        const std::string type = obj.value("type", std::string());
        // The highest LoD of this object only (files often carry LoD1 and LoD2 of the same building).
        double best = -1.0;
        for (const auto& g : obj["geometry"]) {
            const std::string gt = g.value("type", std::string());
            if (gt == "MultiSurface" || gt == "CompositeSurface" || gt == "Solid" || gt == "MultiSolid" || gt == "CompositeSolid")
                best = std::max(best, lodOf(g));
        }
        for (std::size_t gi = 0; gi < obj["geometry"].size(); ++gi) {
            const auto& g = obj["geometry"][gi];
            const std::string gt = g.value("type", std::string());
            int depth;
            if (gt == "MultiSurface" || gt == "CompositeSurface")
                depth = 0;
            else if (gt == "Solid")
                depth = 1;
            else if (gt == "MultiSolid" || gt == "CompositeSolid")
                depth = 2;
            else {
                ++skippedTypes;
                continue;
            }
            if (lodOf(g) != best) continue;
            maxLodSeen = std::max(maxLodSeen, best);
            const json* values = nullptr;
            const json* surfaces = nullptr;
            if (g.contains("semantics") && g["semantics"].is_object()) {
                const auto& s = g["semantics"];
                if (s.contains("values")) values = &s["values"];
                if (s.contains("surfaces")) surfaces = &s["surfaces"];
            }
            if (!g.contains("boundaries")) throw ParseError(path, "", "CityObjects/" + id + "/geometry/" + std::to_string(gi) + " has no boundaries");
            walk(c, g["boundaries"], values, surfaces, depth, type, "CityObjects/" + id + "/geometry/" + std::to_string(gi) + "/boundaries");
        }
    }
    if (mesh.faces.empty()) throw ParseError(path, "", "CityJSON file contains no surfaces");
    // Drop vertices no face uses (other LoDs), keeping the order of the rest.
    std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
    std::vector<glm::dvec3> used;
    for (auto& f : mesh.faces)
        for (auto& v : f) {
            if (remap[v] == UINT32_MAX) {
                remap[v] = static_cast<std::uint32_t>(used.size());
                used.push_back(mesh.vertices[v]);
            }
            v = remap[v];
        }
    mesh.vertices = std::move(used);
    for (const auto& v : mesh.vertices)
        if (!isFinite(v)) throw ParseError(path, "", "a vertex has a non-finite coordinate");
    char lodText[32];
    std::snprintf(lodText, sizeof lodText, "%g", maxLodSeen);
    info.format = "CityJSON " + doc.value("version", std::string("?")) + " (LoD" + lodText + ")";
    if (doc.contains("metadata") && doc["metadata"].is_object() && doc["metadata"].contains("referenceSystem") &&
        doc["metadata"]["referenceSystem"].is_string()) {
        const std::string rs = doc["metadata"]["referenceSystem"].get<std::string>();
        const auto p = rs.find("EPSG");
        const auto slash = rs.rfind('/');
        info.crs = (p != std::string::npos && slash != std::string::npos) ? "EPSG:" + rs.substr(slash + 1) : rs;
    }
    if (c.holes) info.notes.push_back(std::to_string(c.holes) + " surfaces with holes joined into keyhole faces");
    if (c.inferred) info.notes.push_back(std::to_string(c.inferred) + " surfaces without semantics labelled from their normal");
    if (c.degenerate) info.notes.push_back(std::to_string(c.degenerate) + " degenerate surfaces dropped");
    if (skippedTypes) info.notes.push_back(std::to_string(skippedTypes) + " geometries of other types (points, lines, instances) skipped");
    applyMeshOrigin(mesh);
    return mesh;
}

}  // namespace fenestra::io_detail
