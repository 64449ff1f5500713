// CityGML 1.0/2.0 as a CityModel through libcitygml. Thematic surfaces (WallSurface, …) and
// openings (Window, Door) become SemanticSurfaces of their building's geometry at their LoD;
// Buildings, BuildingParts, BuildingInstallations and other features become CityObjects.
//
// libcitygml does not say whether a building's polygons came from lodNSolid or lodNMultiSurface;
// a geometry is called a "Solid" when its polygons form a closed surface (every edge used twice
// after welding equal vertices), else a "MultiSurface".
//
// Leaks: libcitygml 2.4 leaks the model, objects and polygons it has built, and xerces' reader,
// whenever citygml::load gives up by throwing (its element parsers hold them in raw pointers):
// on malformed XML, and on well-formed documents whose structure its parsers do not expect (an
// empty <bldg:boundedBy/>, a <gml:LinearRing> where a surface belongs, … — 60-140 kB a file).
// Malformed XML is refused first by libxml2's streaming reader, which also gives the line and
// column. Which well-formed structures make libcitygml throw is its parser's grammar, not
// CityGML's schema, so instead of mirroring it, libcitygml first parses the document in a forked
// child that only reports whether a model came back (probeInChild): a leak, or a crash, dies
// with the child, and only a document the child read is parsed again in this process, where the
// same deterministic parse then succeeds. The price is a second parse of every file.

#include "io/city_formats.h"
#include "io/io_detail.h"
#include "model/error.h"

#include <citygml/address.h>
#include <citygml/citygml.h>
#include <citygml/citygmllogger.h>
#include <citygml/citymodel.h>
#include <citygml/cityobject.h>
#include <citygml/geometry.h>
#include <citygml/implictgeometry.h>
#include <citygml/linearring.h>
#include <citygml/polygon.h>

#include <libxml/xmlreader.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

namespace fenestra::io_detail {
namespace {

class CollectingLogger final : public citygml::CityGMLLogger {
public:
    CollectingLogger() : CityGMLLogger(LOGLEVEL::LL_ERROR) {}
    void log(LOGLEVEL level, const std::string& message, const char*, int) const override {
        if (level < LOGLEVEL::LL_ERROR) return;
        const std::lock_guard<std::mutex> lock(m_mutex);
        std::string m = message;
        while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
        m_last = m;  // the last error is the one that stopped the parser
    }
    std::string lastError() const {
        const std::lock_guard<std::mutex> lock(m_mutex);
        return m_last;
    }

private:
    mutable std::mutex m_mutex;
    mutable std::string m_last;
};

}  // namespace

/// Throws ParseError with line and column when the file is not well-formed XML. No network, no
/// entity expansion, no DTD loading.
void checkWellFormedXml(const std::string& path) {
    struct Err {
        std::string message;
        int line = 0, column = 0;
    } err;
    xmlTextReaderPtr reader = xmlReaderForFile(path.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_HUGE);
    if (!reader) throw IoError(path, "cannot open the file");
    xmlTextReaderSetStructuredErrorHandler(
        reader,
        [](void* arg, xmlErrorPtr e) {
            auto* out = static_cast<Err*>(arg);
            if (!e || e->level < XML_ERR_ERROR || !out->message.empty()) return;
            out->message = e->message ? e->message : "malformed XML";
            while (!out->message.empty() && (out->message.back() == '\n' || out->message.back() == ' ')) out->message.pop_back();
            out->line = e->line;
            out->column = e->int2;
        },
        &err);
    int r = 1;
    while ((r = xmlTextReaderRead(reader)) == 1) {
    }
    xmlFreeTextReader(reader);
    if (r != 0 || !err.message.empty())
        throw ParseError(path, err.line ? lineWhere(static_cast<std::size_t>(err.line)) + (err.column ? ", column " + std::to_string(err.column) : "") : "",
                         "malformed XML: " + (err.message.empty() ? std::string("the parser stopped") : err.message));
}

namespace {

using COT = citygml::CityObject::CityObjectsType;

bool isBoundarySurface(COT t) {
    return t == COT::COT_WallSurface || t == COT::COT_RoofSurface || t == COT::COT_GroundSurface || t == COT::COT_ClosureSurface ||
           t == COT::COT_FloorSurface || t == COT::COT_InteriorWallSurface || t == COT::COT_CeilingSurface || t == COT::COT_OuterCeilingSurface ||
           t == COT::COT_OuterFloorSurface;
}
bool isOpening(COT t) { return t == COT::COT_Window || t == COT::COT_Door; }

std::string geometryClass(citygml::Geometry::GeometryType t) {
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

/// libcitygml's type names → CityJSON 2.0 city object types.
std::string objectType(const citygml::CityObject& o) {
    switch (o.getType()) {
        case COT::COT_Room: return "BuildingRoom";
        case COT::COT_IntBuildingInstallation: return "BuildingInstallation";
        case COT::COT_BridgeConstructionElement: return "BridgeConstructiveElement";
        case COT::COT_Track: return "Railway";
        default: return o.getTypeAsString();
    }
}

/// The element's gml:id, or empty when it has none (libcitygml then makes up "genID_<path>_<n>",
/// which names the file it was read from and must not be written back as if it were the model's).
std::string ownId(const std::string& id) { return id.rfind("genID_", 0) == 0 ? std::string() : id; }

/// libcitygml keeps the typed bldg: properties as string attributes named "bldg:measuredheight"
/// (lower case); they get CityJSON's names and JSON types, as the writer expects them back.
struct TypedProperty {
    const char* gml;
    const char* name;
    char kind;  // 's' string, 'd' double, 'i' integer
};
const TypedProperty kTypedProperties[] = {{"bldg:class", "class", 's'},
                                          {"bldg:function", "function", 's'},
                                          {"bldg:usage", "usage", 's'},
                                          {"bldg:yearofconstruction", "yearOfConstruction", 'i'},
                                          {"bldg:yearofdemolition", "yearOfDemolition", 'i'},
                                          {"bldg:rooftype", "roofType", 's'},
                                          {"bldg:measuredheight", "measuredHeight", 'd'},
                                          {"bldg:storeysaboveground", "storeysAboveGround", 'i'},
                                          {"bldg:storeysbelowground", "storeysBelowGround", 'i'}};

nlohmann::json attributesOf(const citygml::Object& o) {
    nlohmann::json a = nlohmann::json::object();
    for (const auto& [name, value] : o.getAttributes()) {
        const TypedProperty* typed = nullptr;
        for (const auto& t : kTypedProperties)
            if (name == t.gml) typed = &t;
        const std::string text = value.asString();
        if (typed) {
            char* end = nullptr;
            if (typed->kind == 'd') {
                const double v = std::strtod(text.c_str(), &end);
                if (end != text.c_str() && *end == '\0' && std::isfinite(v)) {
                    a[typed->name] = v;
                    continue;
                }
            } else if (typed->kind == 'i') {
                const long long v = std::strtoll(text.c_str(), &end, 10);
                if (end != text.c_str() && *end == '\0') {
                    a[typed->name] = v;
                    continue;
                }
            }
            a[typed->name] = text;
            continue;
        }
        switch (value.getType()) {
            case citygml::AttributeType::Integer: a[name] = value.asInteger(); break;
            case citygml::AttributeType::Double: a[name] = value.asDouble(); break;
            default: a[name] = text; break;
        }
    }
    return a;
}

/// Polygons of one object gathered per LoD, with their semantic surface (or -1).
struct LodGeometry {
    CityGeometry g;
    std::map<std::tuple<double, double, double>, std::uint32_t> index;
};

struct Builder {
    const std::string& path;
    CityModel& model;
    std::set<const citygml::Polygon*> seen;  // xlinked polygons appear under the surface and the solid
    std::size_t implicit = 0, degenerate = 0;

    std::uint32_t vertex(LodGeometry& lg, const TVec3d& v) {
        const auto key = std::make_tuple(v.x, v.y, v.z);
        const auto [it, fresh] = lg.index.emplace(key, static_cast<std::uint32_t>(lg.g.mesh.vertices.size()));
        if (fresh) {
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) throw ParseError(path, "", "a vertex has a non-finite coordinate");
            lg.g.mesh.vertices.emplace_back(v.x, v.y, v.z);
        }
        return it->second;
    }

    std::vector<std::uint32_t> ring(LodGeometry& lg, const citygml::LinearRing& r, bool reverse) {
        std::vector<TVec3d> vs = r.getVertices();
        if (vs.size() >= 2 && vs.front() == vs.back()) vs.pop_back();
        std::vector<std::uint32_t> out;
        for (const auto& v : vs) {
            const auto id = vertex(lg, v);
            if (out.empty() || out.back() != id) out.push_back(id);
        }
        while (out.size() >= 2 && out.front() == out.back()) out.pop_back();
        if (reverse) std::reverse(out.begin(), out.end());
        return out;
    }

    void polygon(std::map<unsigned, LodGeometry>& lods, unsigned lod, const std::shared_ptr<const citygml::Polygon>& p, int surface,
                 const std::string& label) {
        if (!p || !seen.insert(p.get()).second) return;
        if (!p->exteriorRing()) return;
        LodGeometry& lg = lods[lod];
        auto outer = ring(lg, *p->exteriorRing(), p->negNormal());
        if (outer.size() < 3) {
            ++degenerate;
            return;
        }
        std::vector<std::vector<std::uint32_t>> holes;
        for (const auto& h : p->interiorRings()) {
            auto hr = ring(lg, *h, p->negNormal());
            if (hr.size() >= 3) holes.push_back(std::move(hr));
        }
        lg.g.mesh.faces.push_back(std::move(outer));
        lg.g.faceHoles.push_back(std::move(holes));
        lg.g.faceSurface.push_back(surface);
        lg.g.mesh.faceLabels.push_back(label);
        lg.g.faceIds.push_back(ownId(p->getId()));
    }

    /// Polygons of `g` and its children; a typed geometry (GT_Wall …) under an object without
    /// thematic surfaces gets a surface of its own class.
    void geometry(std::map<unsigned, LodGeometry>& lods, const citygml::Geometry& g, int surface, const std::string& label) {
        int s = surface;
        std::string l = label;
        if (s < 0) {
            const std::string own = geometryClass(g.getType());
            if (!own.empty()) {
                LodGeometry& lg = lods[g.getLOD()];
                s = static_cast<int>(lg.g.surfaces.size());
                lg.g.surfaces.push_back({own, {}, -1, nlohmann::json::object()});
                l = own;
            }
        }
        for (unsigned i = 0; i < g.getPolygonsCount(); ++i) polygon(lods, g.getLOD(), g.getPolygon(i), s, l);
        for (unsigned i = 0; i < g.getGeometriesCount(); ++i) geometry(lods, g.getGeometry(i), s, l);
    }

    /// Every LoD at which `o` (a thematic surface or opening) has polygons.
    static void lodsOf(const citygml::CityObject& o, std::set<unsigned>& out) {
        std::function<void(const citygml::Geometry&)> walk = [&](const citygml::Geometry& g) {
            if (g.getPolygonsCount()) out.insert(g.getLOD());
            for (unsigned i = 0; i < g.getGeometriesCount(); ++i) walk(g.getGeometry(i));
        };
        for (unsigned i = 0; i < o.getGeometriesCount(); ++i) walk(o.getGeometry(i));
    }

    /// A thematic surface or opening: one SemanticSurface per LoD it has polygons at.
    void semanticSurface(std::map<unsigned, LodGeometry>& lods, const citygml::CityObject& s, const std::map<unsigned, int>& parentAt) {
        std::set<unsigned> lodSet;
        lodsOf(s, lodSet);
        std::map<unsigned, int> mine;
        const std::string type = s.getTypeAsString();
        for (unsigned lod : lodSet) {
            LodGeometry& lg = lods[lod];
            const int idx = static_cast<int>(lg.g.surfaces.size());
            const auto p = parentAt.find(lod);
            lg.g.surfaces.push_back({type, ownId(s.getId()), p == parentAt.end() ? -1 : p->second, attributesOf(s)});
            mine[lod] = idx;
        }
        std::function<void(const citygml::Geometry&)> walk = [&](const citygml::Geometry& g) {
            const auto it = mine.find(g.getLOD());
            const int idx = it == mine.end() ? -1 : it->second;
            for (unsigned i = 0; i < g.getPolygonsCount(); ++i) polygon(lods, g.getLOD(), g.getPolygon(i), idx, idx >= 0 ? type : std::string());
            for (unsigned i = 0; i < g.getGeometriesCount(); ++i) walk(g.getGeometry(i));
        };
        for (unsigned i = 0; i < s.getGeometriesCount(); ++i) walk(s.getGeometry(i));
        for (unsigned i = 0; i < s.getChildCityObjectsCount(); ++i) {
            const auto& c = s.getChildCityObject(i);
            if (isOpening(c.getType()) || isBoundarySurface(c.getType())) semanticSurface(lods, c, mine);
        }
    }

    static bool closed(const CityGeometry& g) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
        auto add = [&](const std::vector<std::uint32_t>& r) {
            for (std::size_t i = 0; i < r.size(); ++i) ++uses[std::minmax(r[i], r[(i + 1) % r.size()])];
        };
        for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) {
            add(g.mesh.faces[f]);
            if (!g.faceHoles.empty())
                for (const auto& h : g.faceHoles[f]) add(h);
        }
        if (uses.empty()) return false;
        for (const auto& [e, n] : uses)
            if (n != 2) return false;
        return true;
    }

    /// Adds `o` (and its parts/installations, recursively) to the model; returns its id.
    std::string object(const citygml::CityObject& o, const std::string& parent) {
        CityObject co;
        co.id = o.getId();
        co.type = objectType(o);
        co.attributes = attributesOf(o);
        if (!parent.empty()) co.parents.push_back(parent);
        if (const citygml::Address* a = o.address()) {
            nlohmann::json j = nlohmann::json::object();
            if (!a->country().empty()) j["CountryName"] = a->country();
            if (!a->locality().empty()) j["LocalityName"] = a->locality();
            if (!a->postalCode().empty()) j["PostalCode"] = a->postalCode();
            if (!a->thoroughfareName().empty()) j["ThoroughfareName"] = a->thoroughfareName();
            if (!a->thoroughfareNumber().empty()) j["ThoroughfareNumber"] = a->thoroughfareNumber();
            if (!j.empty()) co.extra["address"] = nlohmann::json::array({j});
        }
        implicit += o.getImplicitGeometryCount();
        std::map<unsigned, LodGeometry> lods;
        std::vector<const citygml::CityObject*> subObjects;
        // Thematic surfaces first, so polygons xlinked from a solid keep their semantics.
        for (unsigned i = 0; i < o.getChildCityObjectsCount(); ++i) {
            const auto& c = o.getChildCityObject(i);
            if (isBoundarySurface(c.getType()) || isOpening(c.getType()))
                semanticSurface(lods, c, {});
            else
                subObjects.push_back(&c);
        }
        for (unsigned i = 0; i < o.getGeometriesCount(); ++i) geometry(lods, o.getGeometry(i), -1, {});
        for (auto& [lod, lg] : lods) {
            CityGeometry& g = lg.g;
            if (g.mesh.faces.empty()) continue;
            g.lod = std::to_string(lod);
            g.type = closed(g) ? "Solid" : "MultiSurface";
            bool anyHoles = false;
            for (const auto& h : g.faceHoles) anyHoles = anyHoles || !h.empty();
            if (!anyHoles) g.faceHoles.clear();
            bool anyId = false;
            for (const auto& id : g.faceIds) anyId = anyId || !id.empty();
            if (!anyId) g.faceIds.clear();
            // Surfaces that got no polygon at this LoD (a Window only at LoD3) are dropped and the
            // indices renumbered.
            std::vector<int> used(g.surfaces.size(), 0), remap(g.surfaces.size(), -1);
            for (int s : g.faceSurface)
                if (s >= 0) used[static_cast<std::size_t>(s)] = 1;
            // Keep a parent whose child has polygons even when the parent has none itself.
            for (std::size_t s = 0; s < g.surfaces.size(); ++s)
                if (used[s] && g.surfaces[s].parent >= 0) used[static_cast<std::size_t>(g.surfaces[s].parent)] = 1;
            std::vector<SemanticSurface> kept;
            for (std::size_t s = 0; s < g.surfaces.size(); ++s)
                if (used[s]) remap[s] = static_cast<int>(kept.size()), kept.push_back(g.surfaces[s]);
            for (auto& s : kept)
                if (s.parent >= 0) s.parent = remap[static_cast<std::size_t>(s.parent)];
            for (auto& s : g.faceSurface)
                if (s >= 0) s = remap[static_cast<std::size_t>(s)];
            g.surfaces = std::move(kept);
            co.geometries.push_back(std::move(g));
        }
        const std::size_t at = model.objects.size();
        model.objects.push_back(std::move(co));
        std::vector<std::string> children;
        for (const auto* c : subObjects) children.push_back(object(*c, model.objects[at].id));
        model.objects[at].children = std::move(children);
        return model.objects[at].id;
    }
};

/// What libcitygml made of the document in a forked child (see the top of this file).
struct ProbeResult {
    bool ran = false;     // false: no child could be started; the caller parses in process as before
    bool parsed = false;  // citygml::load returned a model
    std::string error;    // otherwise why not: the parser's last message, or how the child died
};

/// Why citygml::load failed: the parser's last error (it names the element, line and column),
/// else its exception's text.
std::string loadFailure(const CollectingLogger& logger, const char* what) {
    const std::string err = logger.lastError();
    if (!err.empty()) return err;
    return what ? what : "cannot parse the document";
}

ProbeResult probeInChild(const std::string& path, const citygml::ParserParams& params) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) return {};
    const pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        return {};
    }
    if (pid == 0) {  // the child: one byte ('0' parsed, '1' not), then the reason; never returns
        close(fds[0]);
        std::string out = "1";
        try {
            auto logger = std::make_shared<CollectingLogger>();
            try {
                out = citygml::load(path, params, logger) ? "0" : "1" + loadFailure(*logger, nullptr);
            } catch (const std::exception& e) {
                out = "1" + loadFailure(*logger, e.what());
            } catch (...) {  // xerces-c's own exception types
                out = "1malformed document" + (logger->lastError().empty() ? std::string() : " (" + logger->lastError() + ")");
            }
        } catch (...) {
            out = "1cannot parse the document";
        }
        for (std::size_t at = 0; at < out.size();) {
            const ssize_t n = write(fds[1], out.data() + at, out.size() - at);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;
            at += static_cast<std::size_t>(n);
        }
        _exit(0);  // no atexit handlers, no LeakSanitizer pass: what libcitygml kept dies here
    }
    close(fds[1]);
    std::string in;
    char buf[512];
    for (;;) {
        const ssize_t n = read(fds[0], buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        in.append(buf, static_cast<std::size_t>(n));
    }
    close(fds[0]);
    int status = 0;
    pid_t w;
    while ((w = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    ProbeResult r;
    r.ran = true;
    if (!in.empty()) {
        r.parsed = in[0] == '0';
        r.error = in.substr(1);
    } else {  // the child died before it could answer
        r.error = w == pid && WIFSIGNALED(status) ? "libcitygml crashed on the document (" + std::string(strsignal(WTERMSIG(status))) + ")"
                                                  : "libcitygml stopped without an answer";
    }
    return r;
}

}  // namespace

CityModel readCityGmlModel(const std::string& path) {
    std::string version = "CityGML", srsInText;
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
        const std::string_view tail = file.view().substr(file.size() > 512 ? file.size() - 512 : 0);
        if (tail.find("CityModel>") == std::string_view::npos)
            throw ParseError(path, byteWhere(file.size()), "file ends before the closing CityModel tag (truncated?)");
        const auto s = file.view().find("srsName=\"");
        if (s != std::string_view::npos) {
            const auto e = file.view().find('"', s + 9);
            if (e != std::string_view::npos && e - s < 200) srsInText = std::string(file.view().substr(s + 9, e - s - 9));
        }
    }
    checkWellFormedXml(path);
    citygml::ParserParams params;
    params.tesselate = false;  // rings are kept as they are; libcitygml's tesselator needs GLU
    params.keepVertices = true;
    params.optimize = false;
    // No other thread of ours is inside libcitygml while the probe forks (a lock it held would
    // stay locked in the child), and the parse after it runs under the same lock.
    static std::mutex libcitygmlMutex;
    const std::lock_guard<std::mutex> libcitygmlLock(libcitygmlMutex);
    if (const ProbeResult probe = probeInChild(path, params); probe.ran && !probe.parsed)
        throw ParseError(path, "", "CityGML: " + probe.error);
    auto logger = std::make_shared<CollectingLogger>();
    std::shared_ptr<const citygml::CityModel> city;
    try {
        city = citygml::load(path, params, logger);
    } catch (const std::exception& e) {
        throw ParseError(path, "", std::string("CityGML: ") + e.what());
    } catch (...) {
        // xerces-c throws its own exception types, which we cannot name without its headers.
        const std::string err = logger->lastError();
        throw ParseError(path, "", "CityGML: malformed document" + (err.empty() ? std::string() : " (last parser message: " + err + ")"));
    }
    if (!city) {
        const std::string err = logger->lastError();
        throw ParseError(path, "", "CityGML: " + (err.empty() ? std::string("cannot parse the document") : err));
    }
    CityModel model;
    model.sourceFormat = version;
    model.crs = city->getSRSName();
    if (model.crs.empty()) model.crs = srsInText;  // libcitygml keeps only the model envelope's srsName
    Builder b{path, model, {}, 0, 0};
    for (const auto* root : city->getRootCityObjects()) b.object(*root, {});
    if (b.implicit) model.notes.push_back(std::to_string(b.implicit) + " implicit geometries skipped");
    if (b.degenerate) model.notes.push_back(std::to_string(b.degenerate) + " degenerate polygons dropped");
    return model;
}

}  // namespace fenestra::io_detail
