// CityGML 1.0/2.0 through libcitygml. Only citygml.h and the object headers are included: the
// tesselator header needs GLU, and libcitygml.so carries its own GLU/xerces dependencies at run
// time (see src/io/CMakeLists.txt), so nothing GL leaks into Fenestra's build.

#include "io/citygml_io.h"
#include "io/city_formats.h"
#include "io/formats.h"
#include "io/io_detail.h"

#include <citygml/citygml.h>
#include <citygml/citygmllogger.h>
#include <citygml/citymodel.h>
#include <citygml/cityobject.h>
#include <citygml/geometry.h>
#include <citygml/linearring.h>
#include <citygml/polygon.h>

#include <map>
#include <mutex>

namespace fenestra::io_detail {
namespace {

class CollectingLogger : public citygml::CityGMLLogger {
public:
    CollectingLogger() : CityGMLLogger(LOGLEVEL::LL_ERROR) {}
    void log(LOGLEVEL level, const std::string& message, const char* file, int line) const override {
        if (level < LOGLEVEL::LL_ERROR) return;
        const std::lock_guard<std::mutex> lock(m_mutex);
        std::string m = message;
        while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
        (void)file;  // file/line are libcitygml's own source location, not the document's
        (void)line;
        m_errors = m;  // the last error is the one that stopped the parser
    }
    std::string lastError() const {
        const std::lock_guard<std::mutex> lock(m_mutex);
        return m_errors;
    }

private:
    mutable std::mutex m_mutex;
    mutable std::string m_errors;
};

bool isSurfaceType(citygml::CityObject::CityObjectsType t) {
    using T = citygml::CityObject::CityObjectsType;
    return t == T::COT_WallSurface || t == T::COT_RoofSurface || t == T::COT_GroundSurface || t == T::COT_ClosureSurface ||
           t == T::COT_FloorSurface || t == T::COT_InteriorWallSurface || t == T::COT_CeilingSurface ||
           t == T::COT_OuterCeilingSurface || t == T::COT_OuterFloorSurface;
}

std::string geometryLabel(citygml::Geometry::GeometryType t) {
    using G = citygml::Geometry::GeometryType;
    switch (t) {
        case G::GT_Roof: return "RoofSurface";
        case G::GT_Wall: return "WallSurface";
        case G::GT_Ground: return "GroundSurface";
        case G::GT_Closure: return "ClosureSurface";
        case G::GT_Floor: return "FloorSurface";
        case G::GT_InteriorWall: return "InteriorWallSurface";
        case G::GT_Ceiling: return "CeilingSurface";
        case G::GT_OuterCeiling: return "OuterCeilingSurface";
        case G::GT_OuterFloor: return "OuterFloorSurface";
        default: return {};
    }
}

struct Collected {
    unsigned lod;
    std::shared_ptr<const citygml::Polygon> polygon;
    std::string label;  // empty: no semantics, inferred later from the normal
};

void collectGeometry(const citygml::Geometry& g, const std::string& label, std::vector<Collected>& out) {
    const std::string own = geometryLabel(g.getType());
    const std::string l = label.empty() ? own : label;
    for (unsigned i = 0; i < g.getPolygonsCount(); ++i) out.push_back({g.getLOD(), g.getPolygon(i), l});
    for (unsigned i = 0; i < g.getGeometriesCount(); ++i) collectGeometry(g.getGeometry(i), l, out);
}

void collectObject(const citygml::CityObject& o, const std::string& parentLabel, std::vector<Collected>& out) {
    const std::string label = isSurfaceType(o.getType()) ? o.getTypeAsString() : parentLabel;
    for (unsigned i = 0; i < o.getGeometriesCount(); ++i) collectGeometry(o.getGeometry(i), label, out);
    for (unsigned i = 0; i < o.getChildCityObjectsCount(); ++i) collectObject(o.getChildCityObject(i), label, out);
}

glm::dvec3 newellNormal(const std::vector<glm::dvec3>& ring) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec3& a = ring[i];
        const glm::dvec3& b = ring[(i + 1) % ring.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    const double len = glm::length(n);
    return len > 0 ? n / len : n;
}

std::string labelFromNormal(const glm::dvec3& n) {
    if (n.z > 0.5) return "RoofSurface";
    if (n.z < -0.5) return "GroundSurface";
    return "WallSurface";
}

}  // namespace

Mesh readCityGmlMesh(const std::string& path, MeshFileInfo& info) {
    std::string version = "CityGML";
    std::string srsInText;
    {
        const MappedFile file(path);  // IoError for a missing file, and the version from the namespaces
        const std::string_view head = file.view().substr(0, std::min<std::size_t>(file.size(), 1 << 16));
        if (head.find("opengis.net/citygml/2.0") != std::string_view::npos)
            version = "CityGML 2.0";
        else if (head.find("opengis.net/citygml/1.0") != std::string_view::npos)
            version = "CityGML 1.0";
        else if (head.find("opengis.net/citygml/3.0") != std::string_view::npos)
            throw UnsupportedError(path, "CityGML 3.0 is not supported (1.0 and 2.0 are)");
        else if (head.find("CityModel") == std::string_view::npos)
            throw ParseError(path, "", "not a CityGML file (no CityModel element)");
        // Truncation is the common corruption; xerces reports it through an exception type we cannot
        // catch by name, so say it precisely here.
        const std::string_view tail = file.view().substr(file.size() > 512 ? file.size() - 512 : 0);
        if (tail.find("CityModel>") == std::string_view::npos)
            throw ParseError(path, byteWhere(file.size()), "file ends before the closing CityModel tag (truncated?)");
        const auto s = file.view().find("srsName=\"");
        if (s != std::string_view::npos) {
            const auto e = file.view().find('"', s + 9);
            if (e != std::string_view::npos && e - s < 200) srsInText = std::string(file.view().substr(s + 9, e - s - 9));
        }
    }
    checkWellFormedXml(path);  // libcitygml leaks its partial model on malformed XML (city_formats.h)
    citygml::ParserParams params;
    params.tesselate = false;  // holes are bridged below; libcitygml's tesselator needs GLU
    params.keepVertices = true;
    params.optimize = false;
    auto logger = std::make_shared<CollectingLogger>();
    std::shared_ptr<const citygml::CityModel> model;
    try {
        model = citygml::load(path, params, logger);
    } catch (const std::exception& e) {
        throw ParseError(path, "", std::string("CityGML: ") + e.what());
    } catch (...) {
        // xerces-c throws its own exception types (SAXParseException …), which we cannot name
        // without its headers; the logger usually holds the parser's message with the line.
        const std::string err = logger->lastError();
        throw ParseError(path, "", "CityGML: malformed XML" + (err.empty() ? std::string() : " (last parser message: " + err + ")"));
    }
    if (!model) {
        const std::string err = logger->lastError();
        throw ParseError(path, "", "CityGML: " + (err.empty() ? std::string("cannot parse the document") : err));
    }
    std::vector<Collected> polys;
    for (const auto& root : model->getRootCityObjects()) collectObject(*root, {}, polys);
    unsigned maxLod = 0;
    for (const auto& c : polys) maxLod = std::max(maxLod, c.lod);

    Mesh mesh;
    std::map<std::tuple<double, double, double>, std::uint32_t> index;  // exact duplicates share a vertex
    auto vertexId = [&](const TVec3d& v) {
        const auto key = std::make_tuple(v.x, v.y, v.z);
        const auto it = index.find(key);
        if (it != index.end()) return it->second;
        const auto id = static_cast<std::uint32_t>(mesh.vertices.size());
        mesh.vertices.emplace_back(v.x, v.y, v.z);
        index.emplace(key, id);
        return id;
    };
    std::size_t inferred = 0, bridged = 0, degenerate = 0;
    for (const auto& c : polys) {
        if (c.lod != maxLod || !c.polygon) continue;
        const auto& poly = *c.polygon;
        const auto ext = poly.exteriorRing();
        if (!ext) continue;
        std::vector<TVec3d> ring = ext->getVertices();
        if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
        std::vector<glm::dvec3> pts;
        for (const auto& v : ring) pts.emplace_back(v.x, v.y, v.z);
        if (pts.size() < 3) {
            ++degenerate;
            continue;
        }
        glm::dvec3 normal = newellNormal(pts);
        if (poly.negNormal()) normal = -normal;
        std::string label = c.label;
        if (label.empty()) {
            label = labelFromNormal(normal);
            ++inferred;
        }
        std::vector<std::uint32_t> f;
        if (poly.interiorRings().empty()) {
            for (const auto& v : ring) f.push_back(vertexId(v));
        } else {
            // One face per surface even with holes (courtyards): keyhole bridges, see polygon_holes.cpp.
            std::vector<glm::dvec3> all = pts;
            std::vector<std::size_t> outer(pts.size());
            for (std::size_t k = 0; k < pts.size(); ++k) outer[k] = k;
            std::vector<std::vector<std::size_t>> holes;
            for (const auto& inner : poly.interiorRings()) {
                std::vector<TVec3d> hr = inner->getVertices();
                if (hr.size() >= 2 && hr.front() == hr.back()) hr.pop_back();
                if (hr.size() < 3) continue;
                holes.emplace_back();
                for (const auto& v : hr) {
                    holes.back().push_back(all.size());
                    all.emplace_back(v.x, v.y, v.z);
                }
            }
            for (auto k : bridgeHoles(all, outer, holes)) f.push_back(vertexId(TVec3d(all[k].x, all[k].y, all[k].z)));
            ++bridged;
        }
        if (poly.negNormal()) std::reverse(f.begin(), f.end());
        mesh.faces.push_back(std::move(f));
        mesh.faceLabels.push_back(label);
    }
    for (const auto& v : mesh.vertices)
        if (!isFinite(v)) throw ParseError(path, "", "a vertex has a non-finite coordinate");
    if (mesh.faces.empty()) throw ParseError(path, "", "CityGML file contains no polygons");
    info.format = version + " (LoD" + std::to_string(maxLod) + ")";
    info.crs = model->getSRSName();
    if (info.crs.empty()) info.crs = srsInText;  // libcitygml keeps only the model envelope's srsName
    if (inferred) info.notes.push_back(std::to_string(inferred) + " polygons without semantics labelled from their normal");
    if (bridged) info.notes.push_back(std::to_string(bridged) + " polygons with holes joined into keyhole faces");
    if (degenerate) info.notes.push_back(std::to_string(degenerate) + " degenerate polygons dropped");
    applyMeshOrigin(mesh);
    return mesh;
}

}  // namespace fenestra::io_detail

// The module's single export (citygml_io.h): the table the host's cityGmlModule() hands out.
extern "C" __attribute__((visibility("default"))) const fenestra::CityGmlModule* fenestra_citygml_module() {
    static const fenestra::CityGmlModule table = [] {
        fenestra::CityGmlModule t;
        t.abi = fenestra::kCityGmlModuleAbi;
        t.size = sizeof(fenestra::CityGmlModule);
        t.readMesh = &fenestra::io_detail::readCityGmlMesh;
        t.readModel = &fenestra::io_detail::readCityGmlModel;
        return t;
    }();
    return &table;
}
