// CityJSON 1.0–2.0 and CityJSONSeq as a CityModel (io/city_model_io.h), with nlohmann-json.
// The reader keeps what a round trip needs: ids, types, parents/children, attributes, the other
// object members, every geometry with its lod, rings (holes), shells and solids, semantic
// surfaces with parent and attributes. The writer writes CityJSON 2.0.

#include "io/city_formats.h"
#include "io/io_detail.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <cinttypes>
#include <cstdio>
#include <cmath>
#include <map>
#include <tuple>
#include <set>
#include <sstream>
#include <unordered_map>

namespace fenestra::io_detail {

using nlohmann::json;

std::string lodString(double lod) {
    char t[32];
    std::snprintf(t, sizeof t, "%g", lod);
    return t;
}

namespace {

bool isSurfaceType(const std::string& t) { return t == "MultiSurface" || t == "CompositeSurface"; }
bool isSolidType(const std::string& t) { return t == "Solid"; }
bool isMultiSolidType(const std::string& t) { return t == "MultiSolid" || t == "CompositeSolid"; }

struct Reader {
    const std::string& path;
    std::size_t skippedGeometries = 0, materials = 0, textures = 0, degenerateRings = 0;

    [[noreturn]] void fail(const std::string& where, const std::string& what) const { throw ParseError(path, "", where + ": " + what); }

    /// Geometry of one CityJSON object; `vertices` in world coordinates.
    CityGeometry geometry(const json& g, const std::vector<glm::dvec3>& vertices, const std::string& where) {
        CityGeometry out;
        if (!g.is_object()) fail(where, "a geometry must be an object");
        out.type = g.value("type", std::string());
        const auto lod = g.find("lod");
        if (lod != g.end() && lod->is_number())
            out.lod = lodString(lod->get<double>());
        else if (lod != g.end() && lod->is_string())
            out.lod = lod->get<std::string>();
        else
            out.lod = "0";
        if (!g.contains("boundaries")) fail(where, "has no boundaries");
        const json* values = nullptr;
        if (g.contains("semantics") && g["semantics"].is_object()) {
            const auto& s = g["semantics"];
            if (s.contains("values")) values = &s["values"];
            if (s.contains("surfaces")) {
                if (!s["surfaces"].is_array()) fail(where, "semantics.surfaces must be an array");
                for (const auto& sj : s["surfaces"]) {
                    SemanticSurface ss;
                    if (!sj.is_object()) fail(where, "a semantic surface must be an object");
                    ss.type = sj.value("type", std::string());
                    if (sj.contains("parent") && sj["parent"].is_number_integer()) ss.parent = sj["parent"].get<int>();
                    if (sj.contains("id") && sj["id"].is_string()) ss.id = sj["id"].get<std::string>();  // as our writer keeps gml:ids
                    for (const auto& [k, v] : sj.items())
                        if (k != "type" && k != "parent" && k != "children" && !(k == "id" && v.is_string())) ss.attributes[k] = v;
                    out.surfaces.push_back(std::move(ss));
                }
                for (auto& ss : out.surfaces)
                    if (ss.parent < -1 || ss.parent >= static_cast<int>(out.surfaces.size())) ss.parent = -1;
            }
        }
        if (g.contains("material")) ++materials;
        if (g.contains("texture")) ++textures;
        // Vertices are shared by position, not by index: files that repeat a coordinate under two
        // indices (CityJSONSeq features, unmerged exports) give the same geometry as merged ones.
        std::map<std::tuple<double, double, double>, std::uint32_t> byPosition;
        auto ring = [&](const json& r, const std::string& w) {
            if (!r.is_array()) fail(w, "a ring must be an array of vertex indices");
            std::vector<std::uint32_t> ids;
            for (const auto& idx : r) {
                if (!idx.is_number_integer() || idx.get<long long>() < 0 || idx.get<unsigned long long>() >= vertices.size())
                    fail(w, "vertex index " + idx.dump() + " is out of range (" + std::to_string(vertices.size()) + " vertices)");
                const glm::dvec3& p = vertices[idx.get<std::size_t>()];
                const auto [it, fresh] = byPosition.emplace(std::make_tuple(p.x, p.y, p.z), static_cast<std::uint32_t>(out.mesh.vertices.size()));
                if (fresh) out.mesh.vertices.push_back(p);
                if (ids.empty() || ids.back() != it->second) ids.push_back(it->second);  // repeated points add nothing
            }
            while (ids.size() >= 2 && ids.front() == ids.back()) ids.pop_back();
            return ids;
        };
        auto surface = [&](const json& s, const json* value, std::uint32_t shell, std::uint32_t solid, const std::string& w) {
            if (!s.is_array() || s.empty()) fail(w, "a surface must be a non-empty array of rings");
            auto outer = ring(s[0], w);
            if (outer.size() < 3) {
                ++degenerateRings;
                return;
            }
            std::vector<std::vector<std::uint32_t>> holes;
            for (std::size_t r = 1; r < s.size(); ++r) {
                auto h = ring(s[r], w + "[" + std::to_string(r) + "]");
                if (h.size() >= 3)
                    holes.push_back(std::move(h));
                else
                    ++degenerateRings;
            }
            int sem = -1;
            if (value && value->is_number_integer()) {
                const auto k = value->get<long long>();
                if (k < 0 || static_cast<std::size_t>(k) >= out.surfaces.size())
                    fail(w, "semantic value " + std::to_string(k) + " is out of range (" + std::to_string(out.surfaces.size()) + " surfaces)");
                sem = static_cast<int>(k);
            }
            out.mesh.faces.push_back(std::move(outer));
            out.faceHoles.push_back(std::move(holes));
            out.faceSurface.push_back(sem);
            out.mesh.faceLabels.push_back(sem >= 0 ? out.surfaces[static_cast<std::size_t>(sem)].type : std::string());
            out.faceShell.push_back(shell);
            out.faceSolid.push_back(solid);
        };
        auto at = [](const json* v, std::size_t i) -> const json* { return (v && v->is_array() && i < v->size()) ? &(*v)[i] : nullptr; };
        const json& b = g["boundaries"];
        if (!b.is_array()) fail(where, "boundaries must be an array");
        const std::string bw = where + "/boundaries";
        if (isSurfaceType(out.type)) {
            for (std::size_t i = 0; i < b.size(); ++i) surface(b[i], at(values, i), 0, 0, bw + "[" + std::to_string(i) + "]");
        } else if (isSolidType(out.type)) {
            for (std::size_t sh = 0; sh < b.size(); ++sh) {
                if (!b[sh].is_array()) fail(bw, "a shell must be an array of surfaces");
                for (std::size_t i = 0; i < b[sh].size(); ++i)
                    surface(b[sh][i], at(at(values, sh), i), static_cast<std::uint32_t>(sh), 0,
                            bw + "[" + std::to_string(sh) + "][" + std::to_string(i) + "]");
            }
        } else if (isMultiSolidType(out.type)) {
            for (std::size_t so = 0; so < b.size(); ++so) {
                if (!b[so].is_array()) fail(bw, "a solid must be an array of shells");
                for (std::size_t sh = 0; sh < b[so].size(); ++sh) {
                    if (!b[so][sh].is_array()) fail(bw, "a shell must be an array of surfaces");
                    for (std::size_t i = 0; i < b[so][sh].size(); ++i)
                        surface(b[so][sh][i], at(at(at(values, so), sh), i), static_cast<std::uint32_t>(sh), static_cast<std::uint32_t>(so),
                                bw + "[" + std::to_string(so) + "][" + std::to_string(sh) + "][" + std::to_string(i) + "]");
                }
            }
        } else {
            out.type.clear();  // points, lines, GeometryInstance: skipped by the caller
            return out;
        }
        if (!isSolidType(out.type) && !isMultiSolidType(out.type)) out.faceShell.clear(), out.faceSolid.clear();
        if (isSolidType(out.type)) out.faceSolid.clear();
        bool anyHoles = false;
        for (const auto& h : out.faceHoles) anyHoles = anyHoles || !h.empty();
        if (!anyHoles) out.faceHoles.clear();
        bool anySem = false;
        for (auto s : out.faceSurface) anySem = anySem || s >= 0;
        if (!anySem && out.surfaces.empty()) out.faceSurface.clear();
        return out;
    }

    /// The objects of a CityJSON "CityObjects" member, appended to `model`.
    void objects(const json& cos, const std::vector<glm::dvec3>& vertices, CityModel& model) {
        if (!cos.is_object()) throw ParseError(path, "", "\"CityObjects\" must be an object");
        for (const auto& [id, o] : cos.items()) {
            const std::string where = "CityObjects/" + id;
            if (!o.is_object()) fail(where, "a city object must be an object");
            CityObject co;
            co.id = id;
            co.type = o.value("type", std::string());
            if (co.type.empty()) fail(where, "has no type");
            for (const char* key : {"parents", "children"}) {
                if (!o.contains(key)) continue;
                if (!o[key].is_array()) fail(where, std::string(key) + " must be an array of ids");
                for (const auto& p : o[key]) {
                    if (!p.is_string()) fail(where, std::string(key) + " must be an array of ids");
                    (key[0] == 'p' ? co.parents : co.children).push_back(p.get<std::string>());
                }
            }
            if (o.contains("attributes")) {
                if (!o["attributes"].is_object()) fail(where, "attributes must be an object");
                co.attributes = o["attributes"];
            }
            if (o.contains("geometry")) {
                if (!o["geometry"].is_array()) fail(where, "geometry must be an array");
                for (std::size_t gi = 0; gi < o["geometry"].size(); ++gi) {
                    CityGeometry g = geometry(o["geometry"][gi], vertices, where + "/geometry/" + std::to_string(gi));
                    if (g.type.empty()) {
                        ++skippedGeometries;
                        continue;
                    }
                    co.geometries.push_back(std::move(g));
                }
            }
            for (const auto& [k, v] : o.items())
                if (k != "type" && k != "parents" && k != "children" && k != "attributes" && k != "geometry") co.extra[k] = v;
            model.objects.push_back(std::move(co));
        }
    }
};

glm::dvec3 vec3Of(const json& a, const std::string& path, const char* what) {
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
        throw ParseError(path, "", std::string("CityJSON \"transform\" needs a numeric ") + what + " array of 3");
    return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

std::optional<CityJsonTransform> transformOf(const json& doc, const std::string& path) {
    if (!doc.contains("transform")) return std::nullopt;
    const auto& t = doc["transform"];
    if (!t.is_object() || !t.contains("scale") || !t.contains("translate"))
        throw ParseError(path, "", "CityJSON \"transform\" needs numeric scale and translate arrays of 3");
    CityJsonTransform tr;
    tr.scale = vec3Of(t["scale"], path, "scale");
    tr.translate = vec3Of(t["translate"], path, "translate");
    return tr;
}

std::vector<glm::dvec3> verticesOf(const json& doc, const std::optional<CityJsonTransform>& t, const std::string& path,
                                   const std::string& where) {
    if (!doc.contains("vertices") || !doc["vertices"].is_array()) throw ParseError(path, "", where + "has no \"vertices\" array");
    const json& vs = doc["vertices"];
    std::vector<glm::dvec3> out;
    out.reserve(vs.size());
    const glm::dvec3 s = t ? t->scale : glm::dvec3(1.0), o = t ? t->translate : glm::dvec3(0.0);
    for (std::size_t i = 0; i < vs.size(); ++i) {
        const auto& v = vs[i];
        if (!v.is_array() || v.size() < 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
            throw ParseError(path, "", where + "vertices[" + std::to_string(i) + "] is not an array of 3 numbers");
        const glm::dvec3 p(v[0].get<double>() * s.x + o.x, v[1].get<double>() * s.y + o.y, v[2].get<double>() * s.z + o.z);
        if (!isFinite(p)) throw ParseError(path, "", where + "vertices[" + std::to_string(i) + "] has a non-finite coordinate");
        out.push_back(p);
    }
    return out;
}

json parseJson(const char* first, const char* last, const std::string& path, std::size_t offset, std::size_t line) {
    try {
        return json::parse(first, last);
    } catch (const json::parse_error& e) {
        const std::string where = line ? lineWhere(line) : byteWhere(offset + e.byte);
        throw ParseError(path, where, std::string("invalid JSON (") + e.what() + ")");
    }
}

/// Header members shared by CityJSON files and CityJSONSeq first lines.
void readHeader(const json& doc, CityModel& model, const std::string& path) {
    model.transform = transformOf(doc, path);
    if (doc.contains("metadata") && doc["metadata"].is_object()) {
        model.metadata = doc["metadata"];
        if (model.metadata.contains("referenceSystem") && model.metadata["referenceSystem"].is_string()) {
            model.crs = model.metadata["referenceSystem"].get<std::string>();
            model.metadata.erase("referenceSystem");
        }
    }
    for (const auto& [k, v] : doc.items())
        if (k != "type" && k != "version" && k != "CityObjects" && k != "vertices" && k != "transform" && k != "metadata" &&
            k != "appearance" && k != "geometry-templates")
            model.extra[k] = v;
    if (doc.contains("appearance")) model.notes.push_back("appearance (materials, textures) not kept");
    if (doc.contains("geometry-templates")) model.notes.push_back("geometry templates not kept");
}

void addReaderNotes(const Reader& r, CityModel& model) {
    if (r.skippedGeometries)
        model.notes.push_back(std::to_string(r.skippedGeometries) + " geometries of other types (points, lines, instances) skipped");
    if (r.degenerateRings)
        model.notes.push_back(std::to_string(r.degenerateRings) + " degenerate rings (fewer than 3 distinct vertices) dropped");
    if (r.materials || r.textures)
        model.notes.push_back(std::to_string(r.materials + r.textures) + " geometry material/texture references dropped");
}

template <class F>
CityModel guardJson(const std::string& path, F&& f) {
    try {
        return f();
    } catch (const json::exception& e) {
        // A member of the wrong JSON type somewhere not checked explicitly.
        throw ParseError(path, "", std::string("unexpected CityJSON content (") + e.what() + ")");
    }
}

}  // namespace

CityModel readCityJsonModel(const std::string& path) {
    return guardJson(path, [&] {
        const MappedFile file(path);
        const json doc = parseJson(file.data(), file.data() + file.size(), path, 0, 0);
        if (!doc.is_object() || doc.value("type", std::string()) != "CityJSON")
            throw ParseError(path, "", "not a CityJSON file (no \"type\": \"CityJSON\")");
        if (!doc.contains("CityObjects") || !doc["CityObjects"].is_object()) throw ParseError(path, "", "CityJSON has no \"CityObjects\"");
        CityModel model;
        model.sourceFormat = "CityJSON " + doc.value("version", std::string("?"));
        readHeader(doc, model, path);
        const auto vertices = verticesOf(doc, model.transform, path, "CityJSON ");
        Reader r{path};
        r.objects(doc["CityObjects"], vertices, model);
        addReaderNotes(r, model);
        return model;
    });
}

CityModel readCityJsonSeqModel(const std::string& path) {
    return guardJson(path, [&] {
        const MappedFile file(path);
        const char* p = file.data();
        const char* end = p + file.size();
        CityModel model;
        Reader r{path};
        std::size_t line = 0;
        bool header = false;
        while (p < end) {
            const char* e = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
            if (!e) e = end;
            ++line;
            const char* q = p;
            p = e < end ? e + 1 : end;
            bool blank = true;
            for (const char* c = q; c < e && blank; ++c) blank = std::isspace(static_cast<unsigned char>(*c)) != 0;
            if (blank) continue;
            const json doc = parseJson(q, e, path, 0, line);
            const std::string where = lineWhere(line) + ": ";
            if (!header) {
                if (!doc.is_object() || doc.value("type", std::string()) != "CityJSON")
                    throw ParseError(path, lineWhere(line), "not a CityJSONSeq file (the first line is not \"type\": \"CityJSON\")");
                model.sourceFormat = "CityJSONSeq " + doc.value("version", std::string("?"));
                readHeader(doc, model, path);
                header = true;
                continue;
            }
            if (!doc.is_object() || doc.value("type", std::string()) != "CityJSONFeature")
                throw ParseError(path, lineWhere(line), "expected a \"type\": \"CityJSONFeature\" line");
            if (!doc.contains("CityObjects")) throw ParseError(path, lineWhere(line), "CityJSONFeature has no \"CityObjects\"");
            const auto vertices = verticesOf(doc, model.transform, path, where);
            try {
                r.objects(doc["CityObjects"], vertices, model);
            } catch (const ParseError& pe) {
                throw ParseError(path, lineWhere(line), std::string(pe.what()).substr(path.size() + 2));
            }
        }
        if (!header) throw ParseError(path, "", "empty CityJSONSeq file");
        addReaderNotes(r, model);
        return model;
    });
}

// ---------------------------------------------------------------------------------------------
// Writer

namespace {

/// CityJSON 1.x metadata keys → 2.0 names (the values are kept; 2.0 allows extra members).
json migrateMetadata(json m) {
    if (!m.is_object()) return json::object();
    const std::pair<const char*, const char*> renames[] = {{"citymodelIdentifier", "identifier"},
                                                           {"datasetTitle", "title"},
                                                           {"datasetReferenceDate", "referenceDate"},
                                                           {"datasetPointOfContact", "pointOfContact"}};
    for (const auto& [from, to] : renames) {
        if (!m.contains(from)) continue;
        if (!m.contains(to)) m[to] = m[from];
        m.erase(from);
    }
    // 2.0: pointOfContact.address is an object and contactName/emailAddress are required.
    if (m.contains("pointOfContact")) {
        auto& c = m["pointOfContact"];
        if (!c.is_object() || !c.contains("contactName") || !c.contains("emailAddress"))
            m.erase("pointOfContact");
        else if (c.contains("address") && !c["address"].is_object())
            c["address"] = json{{"text", c["address"]}};
    }
    return m;
}

struct Quantiser {
    CityJsonTransform t;
    std::unordered_map<std::string, std::uint32_t> index;  // "x,y,z" integer key → vertex
    json vertices = json::array();

    std::uint32_t add(const glm::dvec3& w) {
        const long long q[3] = {std::llround((w.x - t.translate.x) / t.scale.x), std::llround((w.y - t.translate.y) / t.scale.y),
                                std::llround((w.z - t.translate.z) / t.scale.z)};
        char key[80];
        std::snprintf(key, sizeof key, "%lld,%lld,%lld", q[0], q[1], q[2]);
        const auto [it, fresh] = index.emplace(key, static_cast<std::uint32_t>(vertices.size()));
        if (fresh) vertices.push_back(json::array({q[0], q[1], q[2]}));
        return it->second;
    }
};

json surfacesJson(const CityGeometry& g) {
    json out = json::array();
    std::vector<std::vector<int>> children(g.surfaces.size());
    for (std::size_t s = 0; s < g.surfaces.size(); ++s)
        if (g.surfaces[s].parent >= 0) children[static_cast<std::size_t>(g.surfaces[s].parent)].push_back(static_cast<int>(s));
    for (std::size_t s = 0; s < g.surfaces.size(); ++s) {
        json j = g.surfaces[s].attributes.is_object() ? g.surfaces[s].attributes : json::object();
        j["type"] = g.surfaces[s].type;
        if (g.surfaces[s].parent >= 0) j["parent"] = g.surfaces[s].parent;
        if (!children[s].empty()) j["children"] = children[s];
        if (!g.surfaces[s].id.empty() && !j.contains("id")) j["id"] = g.surfaces[s].id;  // CityGML gml:id, kept as an attribute
        out.push_back(std::move(j));
    }
    return out;
}

/// A geometry's semantics when it has none of its own: one surface per distinct face label.
CityGeometry withSurfaces(const CityGeometry& g) {
    if (!g.faceSurface.empty() || g.mesh.faceLabels.empty()) return g;
    CityGeometry c = g;
    assignSemanticSurfaces(c);
    return c;
}

json geometryJson(const CityGeometry& in, Quantiser& q) {
    const CityGeometry g = withSurfaces(in);
    const std::size_t n = g.mesh.faces.size();
    auto ringJson = [&](const std::vector<std::uint32_t>& r) {
        json a = json::array();
        for (auto v : r) a.push_back(q.add(g.mesh.world(v)));
        return a;
    };
    auto surfaceJson = [&](std::size_t f) {
        json s = json::array({ringJson(g.mesh.faces[f])});
        if (!g.faceHoles.empty())
            for (const auto& h : g.faceHoles[f]) s.push_back(ringJson(h));
        return s;
    };
    auto value = [&](std::size_t f) { return (g.faceSurface.empty() || g.faceSurface[f] < 0) ? json(nullptr) : json(g.faceSurface[f]); };
    const bool semantic = !g.faceSurface.empty() && !g.surfaces.empty();
    json b = json::array(), v = json::array();
    std::string type = g.type;
    if (isSurfaceType(type)) {
        for (std::size_t f = 0; f < n; ++f) b.push_back(surfaceJson(f)), v.push_back(value(f));
    } else if (isSolidType(type) || isMultiSolidType(type)) {
        // Group faces by solid and shell, in order of first appearance.
        std::map<std::uint32_t, std::map<std::uint32_t, std::vector<std::size_t>>> groups;
        for (std::size_t f = 0; f < n; ++f)
            groups[g.faceSolid.empty() ? 0 : g.faceSolid[f]][g.faceShell.empty() ? 0 : g.faceShell[f]].push_back(f);
        json solidsB = json::array(), solidsV = json::array();
        for (const auto& [so, shells] : groups) {
            json sb = json::array(), sv = json::array();
            for (const auto& [sh, faces] : shells) {
                json fb = json::array(), fv = json::array();
                for (auto f : faces) fb.push_back(surfaceJson(f)), fv.push_back(value(f));
                sb.push_back(std::move(fb));
                sv.push_back(std::move(fv));
            }
            solidsB.push_back(std::move(sb));
            solidsV.push_back(std::move(sv));
        }
        if (isSolidType(type)) {
            b = solidsB.empty() ? json::array() : solidsB[0];
            v = solidsV.empty() ? json::array() : solidsV[0];
        } else {
            b = std::move(solidsB);
            v = std::move(solidsV);
        }
    } else {
        type = "MultiSurface";
        for (std::size_t f = 0; f < n; ++f) b.push_back(surfaceJson(f)), v.push_back(value(f));
    }
    json out = {{"type", type}, {"lod", g.lod.empty() ? std::string("0") : g.lod}, {"boundaries", std::move(b)}};
    if (semantic) out["semantics"] = {{"surfaces", surfacesJson(g)}, {"values", std::move(v)}};
    return out;
}

CityJsonTransform chooseTransform(const CityModel& model) {
    if (model.transform) return *model.transform;
    glm::dvec3 lo(std::numeric_limits<double>::infinity());
    for (const auto& o : model.objects)
        for (const auto& g : o.geometries)
            for (std::size_t v = 0; v < g.mesh.vertices.size(); ++v) lo = glm::min(lo, g.mesh.world(static_cast<std::uint32_t>(v)));
    CityJsonTransform t;
    t.translate = isFinite(lo) ? glm::floor(lo) : glm::dvec3(0.0);
    // Millimetres, CityJSON's usual precision; a model with finer coordinates (CityGML files
    // often carry them) gets 0.01 mm, so a round trip does not move its vertices.
    bool onMillimetres = true;
    for (const auto& o : model.objects)
        for (const auto& g : o.geometries)
            for (std::size_t v = 0; v < g.mesh.vertices.size() && onMillimetres; ++v) {
                const glm::dvec3 d = (g.mesh.world(static_cast<std::uint32_t>(v)) - t.translate) * 1000.0;
                onMillimetres = glm::length(d - glm::round(d)) < 1e-4;
            }
    t.scale = glm::dvec3(onMillimetres ? 0.001 : 0.00001);
    return t;
}

std::string referenceSystemUrl(const std::string& crs) {
    if (crs.rfind("http://www.opengis.net/def/crs/", 0) == 0 || crs.rfind("https://www.opengis.net/def/crs/", 0) == 0) return crs;
    const int code = crsEpsgCode(crs);
    return code ? "https://www.opengis.net/def/crs/EPSG/0/" + std::to_string(code) : std::string();
}

json objectJson(const CityObject& o, Quantiser& q) {
    json j = o.extra.is_object() ? o.extra : json::object();
    j["type"] = o.type;
    if (!o.attributes.empty()) j["attributes"] = o.attributes;
    if (!o.parents.empty()) j["parents"] = o.parents;
    if (!o.children.empty()) j["children"] = o.children;
    json geoms = json::array();
    for (std::size_t gi = 0; gi < o.geometries.size(); ++gi) {
        o.geometries[gi].validate(o.id + " geometry " + std::to_string(gi));
        if (o.geometries[gi].mesh.faces.empty()) continue;
        geoms.push_back(geometryJson(o.geometries[gi], q));
    }
    // CityJSON 2.0 requires "geometry" only for some types; an empty array is always valid.
    j["geometry"] = std::move(geoms);
    return j;
}

void recomputeExtent(json& target, const json& vertices, const CityJsonTransform& t) {
    if (vertices.empty()) return;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const auto& v : vertices)
        for (int k = 0; k < 3; ++k) {
            const double w = v[static_cast<std::size_t>(k)].get<double>() * t.scale[k] + t.translate[k];
            lo[k] = std::min(lo[k], w), hi[k] = std::max(hi[k], w);
        }
    // At the quantisation's precision, so 446948.339 is written as such and not 446948.33900000004.
    auto round = [&](double v, int k) {
        const double digits = std::pow(10.0, std::ceil(-std::log10(t.scale[k])));
        return std::round(v * digits) / digits;
    };
    target["geographicalExtent"] =
        json::array({round(lo[0], 0), round(lo[1], 1), round(lo[2], 2), round(hi[0], 0), round(hi[1], 1), round(hi[2], 2)});
}

json headerJson(const CityModel& model, const CityJsonTransform& t) {
    json doc = model.extra.is_object() ? model.extra : json::object();
    doc["type"] = "CityJSON";
    doc["version"] = "2.0";
    doc["transform"] = {{"scale", {t.scale.x, t.scale.y, t.scale.z}}, {"translate", {t.translate.x, t.translate.y, t.translate.z}}};
    json meta = migrateMetadata(model.metadata);
    const std::string rs = referenceSystemUrl(model.crs);
    if (!rs.empty()) meta["referenceSystem"] = rs;
    if (!meta.empty()) doc["metadata"] = std::move(meta);
    doc["CityObjects"] = json::object();
    doc["vertices"] = json::array();
    return doc;
}

}  // namespace

void writeCityJsonModel(const CityModel& model, const std::string& path) {
    Quantiser q;
    q.t = chooseTransform(model);
    json doc = headerJson(model, q.t);
    json cos = json::object();
    for (const auto& o : model.objects) cos[o.id] = objectJson(o, q);
    doc["CityObjects"] = std::move(cos);
    doc["vertices"] = std::move(q.vertices);
    if (doc.contains("metadata") && doc["metadata"].contains("geographicalExtent")) recomputeExtent(doc["metadata"], doc["vertices"], q.t);
    writeFileAtomically(path, doc.dump() + "\n");
}

void writeCityJsonSeqModel(const CityModel& model, const std::string& path) {
    const CityJsonTransform t = chooseTransform(model);
    std::string out = headerJson(model, t).dump() + "\n";
    // One feature per top-level object, carrying its descendants (CityJSONSeq's rule).
    std::set<std::string> written;
    for (const auto& o : model.objects) {
        if (!o.parents.empty() && model.find(o.parents[0])) continue;
        Quantiser q;
        q.t = t;
        json f = {{"type", "CityJSONFeature"}, {"id", o.id}, {"CityObjects", json::object()}};
        for (const auto& id : model.withDescendants(o.id)) {
            if (!written.insert(id).second) continue;
            f["CityObjects"][id] = objectJson(*model.find(id), q);
        }
        f["vertices"] = std::move(q.vertices);
        out += f.dump() + "\n";
    }
    writeFileAtomically(path, out);
}

}  // namespace fenestra::io_detail
