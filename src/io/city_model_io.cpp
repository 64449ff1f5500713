#include "io/city_model_io.h"

#include "io/city_formats.h"
#include "io/citygml_io.h"
#include "io/formats.h"
#include "io/file_format.h"
#include "io/io_detail.h"
#include "model/error.h"

#include <limits>
#include <map>
#include <tuple>

namespace fenestra {

namespace {

/// The model-wide global shift of io/mesh_io.h: one origin for every geometry, chosen from the
/// minimum over all of them, so buildings of one tile share a frame.
void applyModelOrigin(CityModel& model) {
    glm::dvec3 lo(std::numeric_limits<double>::infinity());
    for (const auto& o : model.objects)
        for (const auto& g : o.geometries)
            for (std::size_t v = 0; v < g.mesh.vertices.size(); ++v) lo = glm::min(lo, g.mesh.world(static_cast<std::uint32_t>(v)));
    if (!io_detail::isFinite(lo)) return;
    const glm::dvec3 origin = io_detail::chooseOrigin(lo);
    for (auto& o : model.objects)
        for (auto& g : o.geometries) {
            const glm::dvec3 d = g.mesh.origin - origin;
            for (auto& v : g.mesh.vertices) v += d;
            g.mesh.origin = origin;
        }
}

/// Children listed on one side only are made mutual (CityGML nesting gives both; CityJSON files
/// sometimes list only one side).
void linkHierarchy(CityModel& model) {
    std::map<std::string, CityObject*> byId;
    for (auto& o : model.objects) byId[o.id] = &o;
    auto has = [](const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); };
    for (auto& o : model.objects) {
        for (const auto& c : o.children) {
            const auto it = byId.find(c);
            if (it != byId.end() && !has(it->second->parents, o.id)) it->second->parents.push_back(o.id);
        }
        for (const auto& p : o.parents) {
            const auto it = byId.find(p);
            if (it != byId.end() && !has(it->second->children, o.id)) it->second->children.push_back(o.id);
        }
    }
}

}  // namespace

bool isCityModelFile(const std::string& path) {
    const std::string ext = lowerExtension(path);
    return ext == "gml" || ext == "xml" || ext == "json" || ext == "city.json" || ext == "jsonl";
}

bool isCityModelOutput(const std::string& path) { return isCityModelFile(path) || lowerExtension(path) == "glb"; }

CityModel readCityModel(const std::string& path) {
    const std::string ext = lowerExtension(path);
    CityModel model;
    if (ext == "gml" || ext == "xml")
        model = cityGmlModule(path).readModel(path);  // libcitygml is loaded only now
    else if (ext == "json" || ext == "city.json")
        model = io_detail::readCityJsonModel(path);
    else if (ext == "jsonl")
        model = io_detail::readCityJsonSeqModel(path);
    else
        throw UnsupportedError(path, "unknown city model extension '" + ext + "' (readable: .gml .xml .json .city.json .jsonl .city.jsonl)");
    // Unique ids: a later duplicate would make selection and writers ambiguous.
    std::map<std::string, int> seen;
    for (const auto& o : model.objects)
        if (++seen[o.id] == 2) throw ParseError(path, "", "city object id '" + o.id + "' appears more than once");
    linkHierarchy(model);
    applyModelOrigin(model);
    return model;
}

void writeCityModel(const CityModel& model, const std::string& path, std::vector<std::string>* notes) {
    const std::string ext = lowerExtension(path);
    if (ext == "json" || ext == "city.json")
        io_detail::writeCityJsonModel(model, path);
    else if (ext == "jsonl")
        io_detail::writeCityJsonSeqModel(model, path);
    else if (ext == "gml" || ext == "xml")
        io_detail::writeCityGmlModel(model, path, notes);
    else if (ext == "glb")
        io_detail::writeGlbModel(model, path);
    else
        throw UnsupportedError(path, "cannot write a city model as '" + ext + "' (writable: .city.json .json .jsonl .gml .xml .glb)");
}

Mesh cityObjectsMesh(const CityModel& model, const std::vector<std::string>& ids, double lod) {
    Mesh mesh;
    std::map<std::tuple<double, double, double>, std::uint32_t> index;  // exact duplicates share a vertex (world coordinates)
    auto vertexId = [&](const glm::dvec3& w) {
        const auto key = std::make_tuple(w.x, w.y, w.z);
        const auto [it, fresh] = index.emplace(key, static_cast<std::uint32_t>(mesh.vertices.size()));
        if (fresh) mesh.vertices.push_back(w);
        return it->second;
    };
    std::vector<std::string> all;
    for (const auto& id : ids) {
        if (!model.find(id)) throw InvalidArgumentError("no city object with id '" + id + "'");
        for (const auto& d : model.withDescendants(id))
            if (std::find(all.begin(), all.end(), d) == all.end()) all.push_back(d);
    }
    for (const auto& id : all) {
        const CityObject& o = *model.find(id);
        const CityGeometry* pick = lod >= 0 ? o.geometryAt(lod) : o.highestLod();
        if (!pick) continue;
        const CityGeometry& g = *pick;
        for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) {
            const auto& outer = g.mesh.faces[f];
            std::vector<glm::dvec3> pts;
            for (auto v : outer) pts.push_back(g.mesh.world(v));
            std::string label = g.mesh.faceLabels.empty() ? std::string() : g.mesh.faceLabels[f];
            if (label.empty()) {
                glm::dvec3 n(0.0);
                for (std::size_t i = 0; i < pts.size(); ++i) n += glm::cross(pts[i], pts[(i + 1) % pts.size()]);
                const double l = glm::length(n);
                const double nz = l > 0 ? n.z / l : 0.0;
                label = (o.type.rfind("Building", 0) == 0 || o.type.empty()) ? (nz > 0.5 ? "RoofSurface" : (nz < -0.5 ? "GroundSurface" : "WallSurface"))
                                                                           : o.type;
            }
            std::vector<std::uint32_t> face;
            if (g.faceHoles.empty() || g.faceHoles[f].empty()) {
                for (const auto& p : pts) face.push_back(vertexId(p));
            } else {
                std::vector<std::size_t> outerIdx(pts.size());
                for (std::size_t k = 0; k < pts.size(); ++k) outerIdx[k] = k;
                std::vector<std::vector<std::size_t>> holes;
                for (const auto& h : g.faceHoles[f]) {
                    holes.emplace_back();
                    for (auto v : h) {
                        holes.back().push_back(pts.size());
                        pts.push_back(g.mesh.world(v));
                    }
                }
                for (auto k : io_detail::bridgeHoles(pts, outerIdx, holes)) face.push_back(vertexId(pts[k]));
            }
            mesh.faces.push_back(std::move(face));
            mesh.faceLabels.push_back(label);
        }
    }
    if (mesh.faces.empty()) {
        std::string list;
        for (std::size_t i = 0; i < ids.size() && i < 3; ++i) list += (i ? ", " : "") + ids[i];
        throw InvalidArgumentError("city object(s) " + list + " have no surface geometry" + (lod >= 0 ? " at LoD " + io_detail::lodString(lod) : ""));
    }
    io_detail::applyMeshOrigin(mesh);
    return mesh;
}

Mesh cityObjectMesh(const CityModel& model, const std::string& id, double lod) { return cityObjectsMesh(model, {id}, lod); }

}  // namespace fenestra
