#include "model/city_model.h"

#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

namespace fenestra {

double CityGeometry::lodValue() const {
    char* end = nullptr;
    const double v = std::strtod(lod.c_str(), &end);
    return end == lod.c_str() ? 0.0 : v;
}

void CityGeometry::validate(const std::string& what) const {
    const std::size_t n = mesh.faces.size();
    auto sized = [&](std::size_t s, const char* name) {
        if (s != 0 && s != n)
            throw InvalidArgumentError(what + ": " + name + " has " + std::to_string(s) + " entries for " + std::to_string(n) + " faces");
    };
    sized(mesh.faceLabels.size(), "faceLabels");
    sized(faceHoles.size(), "faceHoles");
    sized(faceSurface.size(), "faceSurface");
    sized(faceIds.size(), "faceIds");
    sized(faceShell.size(), "faceShell");
    sized(faceSolid.size(), "faceSolid");
    const std::size_t nv = mesh.vertices.size();
    auto ringOk = [&](const std::vector<std::uint32_t>& r, std::size_t f) {
        if (r.size() < 3) throw InvalidArgumentError(what + ": face " + std::to_string(f) + " has a ring of fewer than 3 vertices");
        for (auto v : r)
            if (v >= nv) throw InvalidArgumentError(what + ": face " + std::to_string(f) + " uses vertex " + std::to_string(v) + " of " + std::to_string(nv));
    };
    for (std::size_t f = 0; f < n; ++f) {
        ringOk(mesh.faces[f], f);
        if (!faceHoles.empty())
            for (const auto& h : faceHoles[f]) ringOk(h, f);
        if (!faceSurface.empty()) {
            const int s = faceSurface[f];
            if (s < -1 || s >= static_cast<int>(surfaces.size()))
                throw InvalidArgumentError(what + ": face " + std::to_string(f) + " names semantic surface " + std::to_string(s) + " of " +
                                           std::to_string(surfaces.size()));
            if (s >= 0 && !mesh.faceLabels.empty() && mesh.faceLabels[f] != surfaces[static_cast<std::size_t>(s)].type)
                throw InvalidArgumentError(what + ": face " + std::to_string(f) + " is labelled '" + mesh.faceLabels[f] + "' but its surface is a " +
                                           surfaces[static_cast<std::size_t>(s)].type);
        }
    }
    for (std::size_t s = 0; s < surfaces.size(); ++s) {
        const int p = surfaces[s].parent;
        if (p < -1 || p >= static_cast<int>(surfaces.size()) || p == static_cast<int>(s))
            throw InvalidArgumentError(what + ": semantic surface " + std::to_string(s) + " has parent " + std::to_string(p));
    }
}

const CityGeometry* CityObject::highestLod() const {
    const CityGeometry* best = nullptr;
    for (const auto& g : geometries)
        if (!best || g.lodValue() > best->lodValue()) best = &g;
    return best;
}

const CityGeometry* CityObject::geometryAt(double lod) const {
    for (const auto& g : geometries)
        if (g.lodValue() == lod) return &g;
    return nullptr;
}

CityObject* CityModel::find(const std::string& id) {
    for (auto& o : objects)
        if (o.id == id) return &o;
    return nullptr;
}

const CityObject* CityModel::find(const std::string& id) const { return const_cast<CityModel*>(this)->find(id); }

std::vector<std::string> CityModel::buildingIds() const {
    std::vector<std::string> ids;
    for (const auto& o : objects)
        if (o.isBuilding() && o.parents.empty()) ids.push_back(o.id);
    return ids;
}

std::vector<std::string> CityModel::selectBuildings(const std::vector<std::string>& ids) const {
    if (ids.empty() || (ids.size() == 1 && ids[0] == "all")) return buildingIds();
    std::unordered_map<std::string, const CityObject*> byId;
    for (const auto& o : objects) byId.emplace(o.id, &o);
    for (const auto& id : ids) {
        if (byId.count(id)) continue;
        std::string known;
        const auto b = buildingIds();
        for (std::size_t i = 0; i < b.size() && i < 3; ++i) known += (i ? ", " : "") + b[i];
        if (b.size() > 3) known += ", … (" + std::to_string(b.size()) + " buildings)";
        throw InvalidArgumentError("no city object with id '" + id + "'" + (known.empty() ? std::string(" (the model has no buildings)") : " (buildings: " + known + ")"));
    }
    return ids;
}

std::vector<std::string> CityModel::withDescendants(const std::string& id) const {
    std::unordered_map<std::string, const CityObject*> byId;
    for (const auto& o : objects) byId.emplace(o.id, &o);
    std::vector<std::string> out;
    std::set<std::string> seen;
    std::function<void(const std::string&)> visit = [&](const std::string& i) {
        if (!seen.insert(i).second) return;  // a cycle in a malformed file must not recurse forever
        const auto it = byId.find(i);
        if (it == byId.end()) return;
        out.push_back(i);
        for (const auto& c : it->second->children) visit(c);
    };
    visit(id);
    return out;
}

CityModel CityModel::subset(const std::vector<std::string>& ids) const {
    std::set<std::string> keep;
    for (const auto& id : ids)
        for (const auto& d : withDescendants(id)) keep.insert(d);
    CityModel m;
    m.crs = crs;
    m.transform = transform;
    m.metadata = metadata;
    m.extra = extra;
    m.sourceFormat = sourceFormat;
    m.notes = notes;
    for (const auto& o : objects)
        if (keep.count(o.id)) {
            m.objects.push_back(o);
            auto& p = m.objects.back().parents;
            p.erase(std::remove_if(p.begin(), p.end(), [&](const std::string& x) { return !keep.count(x); }), p.end());
        }
    return m;
}

int crsEpsgCode(const std::string& crs) {
    auto digitsAfter = [&](std::size_t pos) {
        while (pos < crs.size() && !std::isdigit(static_cast<unsigned char>(crs[pos]))) {
            if (crs[pos] != ':' && crs[pos] != '/' && crs[pos] != '0' && !std::isalpha(static_cast<unsigned char>(crs[pos])) && crs[pos] != '.')
                return 0;
            ++pos;
        }
        int v = 0;
        while (pos < crs.size() && std::isdigit(static_cast<unsigned char>(crs[pos])) && v < 10000000) v = v * 10 + (crs[pos++] - '0');
        return v;
    };
    // OGC URLs: …/def/crs/EPSG/0/7415 (the 0 is the version); urns: urn:ogc:def:crs:EPSG::25833 or
    // urn:ogc:def:crs:EPSG:6.12:25833; plain "EPSG:25832".
    auto p = crs.find("EPSG/0/");
    if (p != std::string::npos) return digitsAfter(p + 7);
    p = crs.find("EPSG");
    if (p != std::string::npos) {
        const auto last = crs.find_last_of(':');
        if (last != std::string::npos && last > p) return digitsAfter(last + 1);
        return digitsAfter(p + 4);
    }
    if (crs.find("urn:adv:crs:ETRS89_UTM32") == 0) return 25832;
    if (crs.find("urn:adv:crs:ETRS89_UTM33") == 0) return 25833;
    return 0;
}

bool isOpeningClass(const std::string& c) { return c == "Window" || c == "Door"; }

namespace {

glm::dvec3 newellSum(const Mesh& m, const std::vector<std::uint32_t>& ring) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec3& a = m.vertices[ring[i]];
        const glm::dvec3& b = m.vertices[ring[(i + 1) % ring.size()]];
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return n;  // length = 2 * area
}

struct Dsu {
    std::vector<std::size_t> p;
    explicit Dsu(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), std::size_t{0}); }
    std::size_t find(std::size_t x) {
        while (p[x] != x) x = p[x] = p[p[x]];
        return x;
    }
    void unite(std::size_t a, std::size_t b) { p[find(a)] = find(b); }
};

/// Components of faces joined across shared (undirected) edges; `join(a, b)` decides whether two
/// faces sharing an edge may be in one component.
std::vector<std::size_t> edgeComponents(const Mesh& m, const std::function<bool(std::size_t, std::size_t)>& join) {
    Dsu d(m.faces.size());
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> firstFace;
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        const auto& r = m.faces[f];
        for (std::size_t i = 0; i < r.size(); ++i) {
            auto a = r[i], b = r[(i + 1) % r.size()];
            if (a > b) std::swap(a, b);
            const auto [it, fresh] = firstFace.emplace(std::make_pair(a, b), f);
            if (!fresh && join(it->second, f)) d.unite(it->second, f);
        }
    }
    std::vector<std::size_t> comp(m.faces.size());
    for (std::size_t f = 0; f < m.faces.size(); ++f) comp[f] = d.find(f);
    return comp;
}

std::string classByNormal(const glm::dvec3& n) {
    const double l = glm::length(n);
    if (l > 0 && n.z / l > 0.5) return "OuterFloorSurface";
    if (l > 0 && n.z / l < -0.5) return "OuterCeilingSurface";
    return "WallSurface";
}

}  // namespace

void assignSemanticSurfaces(CityGeometry& g) {
    const Mesh& m = g.mesh;
    const std::size_t n = m.faces.size();
    g.surfaces.clear();
    g.faceSurface.assign(n, -1);
    if (m.faceLabels.size() != n) return;
    // One surface per planar region: faces join across an edge when their labels are equal and
    // their normals within 10 degrees (a wall cut into strips around its openings is one
    // WallSurface; each reveal and each side wall is its own).
    std::vector<glm::dvec3> normal(n);
    for (std::size_t f = 0; f < n; ++f) {
        const glm::dvec3 nn = newellSum(m, m.faces[f]);
        normal[f] = glm::length(nn) > 0 ? glm::normalize(nn) : nn;
    }
    const double cosJoin = std::cos(glm::radians(10.0));
    const auto comp = edgeComponents(
        m, [&](std::size_t a, std::size_t b) { return m.faceLabels[a] == m.faceLabels[b] && glm::dot(normal[a], normal[b]) >= cosJoin; });
    std::map<std::size_t, int> surfaceOfComp;
    for (std::size_t f = 0; f < n; ++f) {
        if (m.faceLabels[f].empty()) continue;
        const auto [it, fresh] = surfaceOfComp.emplace(comp[f], static_cast<int>(g.surfaces.size()));
        if (fresh) g.surfaces.push_back({m.faceLabels[f], {}, -1, nlohmann::json::object()});
        g.faceSurface[f] = it->second;
    }
    // Openings find their wall: the nearest parallel non-opening face plane whose surface's
    // extent (in that plane) contains the opening's centroid.
    struct Planar {
        glm::dvec3 normal, point;
        int surface;
        std::size_t face;
    };
    std::vector<Planar> hosts;
    for (std::size_t f = 0; f < n; ++f) {
        const int s = g.faceSurface[f];
        if (s < 0 || isOpeningClass(g.surfaces[static_cast<std::size_t>(s)].type)) continue;
        const glm::dvec3 nn = newellSum(m, m.faces[f]);
        if (glm::length(nn) < 1e-12) continue;
        hosts.push_back({glm::normalize(nn), m.vertices[m.faces[f][0]], s, f});
    }
    for (std::size_t s = 0; s < g.surfaces.size(); ++s) {
        if (!isOpeningClass(g.surfaces[s].type)) continue;
        glm::dvec3 nsum(0.0), c(0.0);
        double area = 0.0;
        for (std::size_t f = 0; f < n; ++f) {
            if (g.faceSurface[f] != static_cast<int>(s)) continue;
            const glm::dvec3 nn = newellSum(m, m.faces[f]);
            glm::dvec3 fc(0.0);
            for (auto v : m.faces[f]) fc += m.vertices[v];
            fc /= static_cast<double>(m.faces[f].size());
            const double a = glm::length(nn) / 2;
            nsum += nn;
            c += fc * a;
            area += a;
        }
        if (area <= 0 || glm::length(nsum) < 1e-12) continue;
        c /= area;
        const glm::dvec3 on = glm::normalize(nsum);
        double best = 3.0;  // metres: deeper than any reveal, shallower than the next wall of a building
        int bestSurface = -1;
        for (const auto& h : hosts) {
            if (glm::dot(h.normal, on) < std::cos(glm::radians(10.0))) continue;
            const double d = std::abs(glm::dot(c - h.point, h.normal));
            if (d >= best) continue;
            // The centroid, projected onto the host plane, must lie in the bounding rectangle of
            // the host surface's faces in that plane (holes are where openings are, so a
            // point-in-polygon test would reject exactly the wall we want).
            const glm::dvec3 u = glm::normalize(std::abs(h.normal.z) < 0.9 ? glm::cross(glm::dvec3(0, 0, 1), h.normal) : glm::cross(glm::dvec3(1, 0, 0), h.normal));
            const glm::dvec3 v = glm::cross(h.normal, u);
            double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
            for (std::size_t f = 0; f < n; ++f) {
                if (g.faceSurface[f] != h.surface) continue;
                const glm::dvec3 fnn = newellSum(m, m.faces[f]);
                if (glm::length(fnn) < 1e-12 || glm::dot(glm::normalize(fnn), h.normal) < std::cos(glm::radians(10.0))) continue;
                if (std::abs(glm::dot(m.vertices[m.faces[f][0]] - h.point, h.normal)) > 0.01) continue;
                for (auto vi : m.faces[f]) {
                    const double a = glm::dot(m.vertices[vi], u), b = glm::dot(m.vertices[vi], v);
                    lo[0] = std::min(lo[0], a), hi[0] = std::max(hi[0], a);
                    lo[1] = std::min(lo[1], b), hi[1] = std::max(hi[1], b);
                }
            }
            const double cu = glm::dot(c, u), cv = glm::dot(c, v), eps = 1e-6;
            if (cu < lo[0] - eps || cu > hi[0] + eps || cv < lo[1] - eps || cv > hi[1] + eps) continue;
            best = d;
            bestSurface = h.surface;
        }
        g.surfaces[s].parent = bestSurface;
    }
}

CityGeometry& setLod3Solid(CityModel& model, const std::string& id, Mesh mesh) {
    CityObject* building = model.find(id);
    if (!building) throw InvalidArgumentError("setLod3Solid: no city object with id '" + id + "'");
    if (mesh.faceLabels.size() != mesh.faces.size())
        throw InvalidArgumentError("setLod3Solid: the mesh for '" + id + "' has " + std::to_string(mesh.faceLabels.size()) +
                                   " face labels for " + std::to_string(mesh.faces.size()) + " faces");
    // Balconies: components made only of BuildingInstallation faces become their own objects.
    const auto comp = edgeComponents(mesh, [](std::size_t, std::size_t) { return true; });
    std::map<std::size_t, bool> allInstallation;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        const bool inst = mesh.faceLabels[f] == "BuildingInstallation";
        const auto [it, fresh] = allInstallation.emplace(comp[f], inst);
        if (!fresh) it->second = it->second && inst;
    }
    // Drop installations made by an earlier call.
    const std::string prefix = id + "-installation-";
    auto& kids = building->children;
    kids.erase(std::remove_if(kids.begin(), kids.end(), [&](const std::string& c) { return c.rfind(prefix, 0) == 0; }), kids.end());
    model.objects.erase(std::remove_if(model.objects.begin(), model.objects.end(),
                                       [&](const CityObject& o) { return o.type == "BuildingInstallation" && o.id.rfind(prefix, 0) == 0; }),
                        model.objects.end());
    building = model.find(id);

    auto extract = [&](const std::function<bool(std::size_t)>& take) {
        Mesh out;
        out.origin = mesh.origin;
        std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
        for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
            if (!take(f)) continue;
            std::vector<std::uint32_t> r;
            for (auto v : mesh.faces[f]) {
                if (remap[v] == UINT32_MAX) {
                    remap[v] = static_cast<std::uint32_t>(out.vertices.size());
                    out.vertices.push_back(mesh.vertices[v]);
                }
                r.push_back(remap[v]);
            }
            out.faces.push_back(std::move(r));
            std::string l = mesh.faceLabels[f];
            if (l == "BuildingInstallation") l = classByNormal(newellSum(mesh, mesh.faces[f]));
            out.faceLabels.push_back(l);
        }
        return out;
    };
    std::vector<std::size_t> installationComps;
    for (const auto& [c, inst] : allInstallation)
        if (inst) installationComps.push_back(c);
    std::vector<CityObject> installations;
    for (std::size_t k = 0; k < installationComps.size(); ++k) {
        CityObject o;
        o.id = prefix + std::to_string(k + 1);
        o.type = "BuildingInstallation";
        o.parents = {id};
        CityGeometry g;
        g.lod = "3";
        g.mesh = extract([&](std::size_t f) { return comp[f] == installationComps[k]; });
        // Closed when every undirected edge is used exactly twice.
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
        for (const auto& r : g.mesh.faces)
            for (std::size_t i = 0; i < r.size(); ++i) ++uses[std::minmax(r[i], r[(i + 1) % r.size()])];
        const bool closed = std::all_of(uses.begin(), uses.end(), [](const auto& e) { return e.second == 2; });
        g.type = closed ? "Solid" : "MultiSurface";
        assignSemanticSurfaces(g);
        o.geometries.push_back(std::move(g));
        installations.push_back(std::move(o));
    }
    CityGeometry g;
    g.type = "Solid";
    g.lod = "3";
    g.mesh = extract([&](std::size_t f) { return !allInstallation[comp[f]]; });
    assignSemanticSurfaces(g);
    auto& geoms = building->geometries;
    geoms.erase(std::remove_if(geoms.begin(), geoms.end(), [](const CityGeometry& x) { return x.lodValue() >= 3.0 && x.lodValue() < 4.0; }),
                geoms.end());
    geoms.push_back(std::move(g));
    for (auto& o : installations) {
        building->children.push_back(o.id);
        model.objects.push_back(std::move(o));
        building = model.find(id);  // push_back may have moved the objects
    }
    return building->geometries.back();
}

}  // namespace fenestra
