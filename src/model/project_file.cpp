#include "model/project_file.h"

#include "model/atomic_file.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <unordered_set>

namespace fenestra {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---- writing ---------------------------------------------------------------------------------

json attributesToJson(const Attributes& a) {
    json j = json::object();
    if (a.depth) j["depth"] = *a.depth;
    if (a.material) j["material"] = *a.material;
    if (a.color) j["color"] = {a.color->r, a.color->g, a.color->b, a.color->a};
    if (a.semantic != SemanticClass::Unset) j["class"] = toString(a.semantic);
    if (!a.extra.empty()) j["extra"] = a.extra;
    if (a.templateAssignment) {
        const TemplateAssignment& t = *a.templateAssignment;
        j["template"] = {{"name", t.name}, {"offset", {t.offset.x, t.offset.y}}, {"weight", t.weight}};
        if (t.score) j["template"]["score"] = *t.score;
    }
    return j;
}

// The template library, embedded so a project is self-contained (format version 2).
json templatesToJson(const TemplateLibrary& lib) {
    json out = json::array();
    for (const TemplateEntry& e : lib.all()) {
        json verts = json::array();
        for (const Vec2& v : e.mesh.vertices) verts.push_back({v.x, v.y});
        json faces = json::array();
        for (const CodedFace& f : e.mesh.faces) faces.push_back({{"vertices", f.vertices}, {"codes", formatFaceCodes(f.codes)}});
        out.push_back({{"name", e.name()}, {"weight", e.weight}, {"vertices", std::move(verts)}, {"faces", std::move(faces)}});
    }
    return out;
}

json shapeToJson(const ShapeTree& tree, NodeId id) {
    const Shape& s = tree.shape(id);
    json j;
    j["id"] = s.id;
    j["rect"] = {s.rect.x, s.rect.y, s.rect.w, s.rect.h};
    if (s.clusterId != kNoCluster) j["cluster"] = s.clusterId;
    json attrs = attributesToJson(s.attributes);
    if (!attrs.empty()) j["attributes"] = std::move(attrs);
    if (!s.polygons.empty()) {
        json polys = json::array();
        for (const Polygon& p : s.polygons) {
            json pts = json::array();
            for (const Vec2& v : p.points) pts.push_back({v.x, v.y});
            polys.push_back(std::move(pts));
        }
        j["polygons"] = std::move(polys);
    }
    if (!s.children.empty()) {
        j["split"] = toString(s.splitDirection);
        json ch = json::array();
        for (NodeId c : s.children) ch.push_back(shapeToJson(tree, c));
        j["children"] = std::move(ch);
    }
    return j;
}

json vec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

std::string relativeImagePath(const std::string& image, const std::string& baseDir) {
    if (image.empty() || baseDir.empty()) return image;
    std::error_code ec;
    fs::path rel = fs::proximate(fs::path(image), fs::path(baseDir), ec);
    return ec ? image : rel.generic_string();
}

// ---- reading ---------------------------------------------------------------------------------

class Reader {
public:
    Reader(std::string path) : m_path(std::move(path)) {}

    [[noreturn]] void fail(const std::string& where, const std::string& problem) const { throw ParseError(m_path, where, problem); }

    const json& field(const json& obj, const char* key, const std::string& where) const {
        if (!obj.is_object()) fail(where, "expected an object");
        auto it = obj.find(key);
        if (it == obj.end()) fail(where, std::string("missing \"") + key + "\"");
        return *it;
    }
    double number(const json& v, const std::string& where) const {
        if (!v.is_number()) fail(where, "expected a number");
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(where, "number is not finite");
        return d;
    }
    long long integer(const json& v, const std::string& where) const {
        if (!v.is_number_integer()) fail(where, "expected an integer");
        return v.get<long long>();
    }
    std::string string(const json& v, const std::string& where) const {
        if (!v.is_string()) fail(where, "expected a string");
        return v.get<std::string>();
    }
    const json& array(const json& v, const std::string& where, std::size_t minSize = 0) const {
        if (!v.is_array()) fail(where, "expected an array");
        if (v.size() < minSize) fail(where, "expected at least " + std::to_string(minSize) + " elements");
        return v;
    }
    glm::dvec3 vec3(const json& v, const std::string& where) const {
        const json& a = array(v, where, 3);
        return {number(a[0], where + "[0]"), number(a[1], where + "[1]"), number(a[2], where + "[2]")};
    }

    Attributes attributes(const json& j, const std::string& where) const {
        Attributes a;
        if (!j.is_object()) fail(where, "expected an object");
        if (j.contains("depth")) a.depth = number(j["depth"], where + "/depth");
        if (j.contains("material")) a.material = static_cast<int>(integer(j["material"], where + "/material"));
        if (j.contains("color")) {
            const json& c = array(j["color"], where + "/color", 4);
            a.color = Color{static_cast<float>(number(c[0], where)), static_cast<float>(number(c[1], where)),
                            static_cast<float>(number(c[2], where)), static_cast<float>(number(c[3], where))};
        }
        if (j.contains("class")) {
            try {
                a.semantic = semanticClassFromString(string(j["class"], where + "/class"));
            } catch (const InvalidArgumentError& e) {
                fail(where + "/class", e.what());
            }
        }
        if (j.contains("extra")) {
            if (!j["extra"].is_object()) fail(where + "/extra", "expected an object of strings");
            for (auto& [k, v] : j["extra"].items()) a.extra[k] = string(v, where + "/extra/" + k);
        }
        if (j.contains("template")) {
            const std::string tw = where + "/template";
            const json& t = j["template"];
            TemplateAssignment ta;
            ta.name = string(field(t, "name", tw), tw + "/name");
            if (t.contains("offset")) {
                const json& o = array(t["offset"], tw + "/offset", 2);
                ta.offset = {number(o[0], tw + "/offset"), number(o[1], tw + "/offset")};
            }
            if (t.contains("weight")) ta.weight = number(t["weight"], tw + "/weight");
            if (!(ta.weight > 0.0)) fail(tw + "/weight", "must be positive");
            if (t.contains("score")) ta.score = number(t["score"], tw + "/score");
            a.templateAssignment = std::move(ta);
        }
        return a;
    }

    // Templates are checked as the library checks them; a face-code error names the JSON location
    // and the column inside the code string.
    void templates(const json& j, TemplateLibrary& lib) const {
        const json& arr = array(j, "/templates");
        for (std::size_t i = 0; i < arr.size(); ++i) {
            const std::string w = "/templates/" + std::to_string(i);
            TemplateEntry e;
            e.mesh.name = string(field(arr[i], "name", w), w + "/name");
            if (arr[i].contains("weight")) e.weight = number(arr[i]["weight"], w + "/weight");
            for (const json& v : array(field(arr[i], "vertices", w), w + "/vertices", 3)) {
                const json& xy = array(v, w + "/vertices", 2);
                e.mesh.vertices.push_back({number(xy[0], w + "/vertices"), number(xy[1], w + "/vertices")});
            }
            const json& faces = array(field(arr[i], "faces", w), w + "/faces", 1);
            for (std::size_t k = 0; k < faces.size(); ++k) {
                const std::string fw = w + "/faces/" + std::to_string(k);
                CodedFace f;
                for (const json& v : array(field(faces[k], "vertices", fw), fw + "/vertices", 3))
                    f.vertices.push_back(static_cast<int>(integer(v, fw + "/vertices")));
                // parseFaceCodes' ParseError then reads "PATH /templates/0/faces/1/codes: line 1, column 7: …".
                if (faces[k].contains("codes")) f.codes = parseFaceCodes(string(faces[k]["codes"], fw + "/codes"), m_path + " " + fw + "/codes");
                e.mesh.faces.push_back(std::move(f));
            }
            try {
                lib.insert(std::move(e), lib.size());
            } catch (const InvalidArgumentError& err) {
                fail(w, err.what());
            }
        }
    }

    void shape(const json& j, NodeId parent, const std::string& where, ShapeTree& tree, std::unordered_set<NodeId>& ids) const {
        Shape s;
        const long long id = integer(field(j, "id", where), where + "/id");
        if (id <= 0) fail(where + "/id", "ids are positive");
        s.id = static_cast<NodeId>(id);
        if (!ids.insert(s.id).second) fail(where + "/id", "id " + std::to_string(id) + " is used twice");
        s.parent = parent;
        const json& r = array(field(j, "rect", where), where + "/rect", 4);
        s.rect = Rect{number(r[0], where + "/rect"), number(r[1], where + "/rect"), number(r[2], where + "/rect"), number(r[3], where + "/rect")};
        if (s.rect.empty()) fail(where + "/rect", "shape has no area");
        if (j.contains("cluster")) s.clusterId = static_cast<int>(integer(j["cluster"], where + "/cluster"));
        if (j.contains("attributes")) s.attributes = attributes(j["attributes"], where + "/attributes");
        if (j.contains("polygons")) {
            const json& ps = array(j["polygons"], where + "/polygons");
            for (std::size_t i = 0; i < ps.size(); ++i) {
                Polygon p;
                const std::string pw = where + "/polygons/" + std::to_string(i);
                for (const json& pt : array(ps[i], pw, 3)) {
                    const json& xy = array(pt, pw, 2);
                    p.points.push_back({number(xy[0], pw), number(xy[1], pw)});
                }
                s.polygons.push_back(std::move(p));
            }
        }
        const json* children = nullptr;
        if (j.contains("children")) {
            children = &array(j["children"], where + "/children", 2);
            const std::string d = string(field(j, "split", where), where + "/split");
            if (d != "h" && d != "v") fail(where + "/split", "expected \"h\" or \"v\"");
            s.splitDirection = d == "h" ? SplitDirection::Horizontal : SplitDirection::Vertical;
        }
        const Rect rect = s.rect;
        const SplitDirection dir = s.splitDirection;
        const NodeId self = s.id;
        tree.insert(std::move(s), std::numeric_limits<int>::max());
        if (!children) return;
        // Children must tile the parent along the split axis and span it across.
        double cursor = rect.start(dir);
        for (std::size_t i = 0; i < children->size(); ++i) {
            const std::string cw = where + "/children/" + std::to_string(i);
            shape((*children)[i], self, cw, tree, ids);
            const Rect& c = tree.shape(tree.shape(self).children.back()).rect;
            const double tol = 1e-6 * std::max(1.0, rect.extent(dir));
            const bool along = std::abs(c.start(dir) - cursor) <= tol;
            const SplitDirection other = dir == SplitDirection::Horizontal ? SplitDirection::Vertical : SplitDirection::Horizontal;
            const bool across = std::abs(c.start(other) - rect.start(other)) <= tol && std::abs(c.extent(other) - rect.extent(other)) <= tol;
            if (!along || !across) fail(cw + "/rect", "children do not tile their parent");
            cursor = c.start(dir) + c.extent(dir);
        }
        if (std::abs(cursor - (rect.start(dir) + rect.extent(dir))) > 1e-6 * std::max(1.0, rect.extent(dir)))
            fail(where + "/children", "children do not cover their parent");
    }

private:
    std::string m_path;
};

}  // namespace

json documentToJson(const Document& doc, const std::string& baseDir) {
    json j;
    j["format"] = "fenestra-project";
    j["version"] = kProjectFormatVersion;
    json facades = json::array();
    for (const Facade& f : doc.facades()) {
        json jf;
        jf["name"] = f.name;
        jf["image"] = relativeImagePath(f.imagePath, baseDir);
        jf["image_size"] = {f.imageWidth, f.imageHeight};
        jf["metres_per_unit"] = f.metresPerUnit;
        if (f.wallFrame) {
            const WallFrame& w = *f.wallFrame;
            jf["wall_frame"] = {{"origin", vec3(w.origin)}, {"u", vec3(w.u)}, {"v", vec3(w.v)}, {"normal", vec3(w.normal)}, {"height", w.heightMetres}};
        }
        jf["root"] = shapeToJson(doc.tree(), f.root);
        facades.push_back(std::move(jf));
    }
    j["facades"] = std::move(facades);
    json groups = json::array();
    for (const Group& g : doc.groups()) groups.push_back({{"id", g.id}, {"name", g.name}, {"sync", g.sync}, {"members", g.members}});
    j["groups"] = std::move(groups);
    if (!doc.templates().empty()) j["templates"] = templatesToJson(doc.templates());
    json scans = json::array();
    auto writeRef = [&](const ScanLayerRef& r) {
        scans.push_back({{"name", r.name},
                         {"source", relativeImagePath(r.sourcePath, baseDir)},
                         {"kind", r.mesh ? "mesh" : "cloud"},
                         {"visible", r.visible},
                         {"hidden", r.hiddenRanges},
                         {"deleted", r.deletedRanges}});
        if (r.transform != glm::dmat4(1.0)) {
            // Row-major 4 × 4 (rows as read on paper), written only when the layer was registered.
            json rows = json::array();
            for (int row = 0; row < 4; ++row) rows.push_back({r.transform[0][row], r.transform[1][row], r.transform[2][row], r.transform[3][row]});
            scans.back()["transform"] = std::move(rows);
        }
    };
    for (const ScanLayer& l : doc.scans().all())
        if (!l.sourcePath.empty()) writeRef(scanLayerRef(l));  // generated layers have no file to name
    for (const ScanLayerRef& r : doc.scans().pending()) writeRef(r);
    if (!scans.empty()) j["scans"] = std::move(scans);
    j["next_node_id"] = doc.tree().nextId();
    j["next_group_id"] = doc.nextGroupId();
    j["next_cluster_id"] = doc.nextClusterId();
    const OperationLog& log = doc.log();
    j["operation_log"] = {{"split_ops", log.splitOps},         {"selection_ops", log.selectionOps}, {"attribute_ops", log.attributeOps},
                          {"undo_ops", log.undoOps},           {"modeling_seconds", log.modelingSeconds}};
    return j;
}

std::unique_ptr<Document> documentFromJson(const json& j, const std::string& baseDir, const std::string& path) {
    Reader rd(path);
    if (!j.is_object()) rd.fail("", "not a Fenestra project (expected a JSON object)");
    if (!j.contains("format") || j["format"] != "fenestra-project") rd.fail("", "not a Fenestra project (no \"format\": \"fenestra-project\")");
    const long long version = rd.integer(rd.field(j, "version", "/"), "/version");
    if (version > kProjectFormatVersion)
        throw UnsupportedError(path, "written by a newer Fenestra (project format " + std::to_string(version) + "; this build reads up to " +
                                         std::to_string(kProjectFormatVersion) + ")");
    if (version < 1) rd.fail("/version", "unknown project format version " + std::to_string(version));

    auto doc = std::make_unique<Document>();
    if (j.contains("templates")) rd.templates(j["templates"], doc->templates());
    std::unordered_set<NodeId> ids;
    const json& facades = rd.array(rd.field(j, "facades", "/"), "/facades");
    for (std::size_t i = 0; i < facades.size(); ++i) {
        const std::string w = "/facades/" + std::to_string(i);
        const json& jf = facades[i];
        Facade f;
        f.name = jf.contains("name") ? rd.string(jf["name"], w + "/name") : std::string();
        f.imagePath = rd.string(rd.field(jf, "image", w), w + "/image");
        if (!f.imagePath.empty() && fs::path(f.imagePath).is_relative() && !baseDir.empty())
            f.imagePath = (fs::path(baseDir) / f.imagePath).lexically_normal().string();
        const json& size = rd.array(rd.field(jf, "image_size", w), w + "/image_size", 2);
        f.imageWidth = static_cast<int>(rd.integer(size[0], w + "/image_size"));
        f.imageHeight = static_cast<int>(rd.integer(size[1], w + "/image_size"));
        if (f.imageWidth <= 0 || f.imageHeight <= 0) rd.fail(w + "/image_size", "image size must be positive");
        if (jf.contains("metres_per_unit")) f.metresPerUnit = rd.number(jf["metres_per_unit"], w + "/metres_per_unit");
        if (!(f.metresPerUnit > 0.0)) rd.fail(w + "/metres_per_unit", "must be positive");
        if (jf.contains("wall_frame")) {
            const json& wf = jf["wall_frame"];
            const std::string ww = w + "/wall_frame";
            f.wallFrame = WallFrame{rd.vec3(rd.field(wf, "origin", ww), ww + "/origin"), rd.vec3(rd.field(wf, "u", ww), ww + "/u"),
                                    rd.vec3(rd.field(wf, "v", ww), ww + "/v"), rd.vec3(rd.field(wf, "normal", ww), ww + "/normal"),
                                    rd.number(rd.field(wf, "height", ww), ww + "/height")};
        }
        const json& root = rd.field(jf, "root", w);
        rd.shape(root, kNoNode, w + "/root", doc->tree(), ids);
        f.root = static_cast<NodeId>(root["id"].get<long long>());
        const Rect& rr = doc->tree().shape(f.root).rect;
        if (rr != Rect{0, 0, static_cast<double>(f.imageWidth), static_cast<double>(f.imageHeight)})
            rd.fail(w + "/root/rect", "the root shape must cover the whole image");
        doc->facades().push_back(std::move(f));
    }
    GroupId maxGroup = 0;
    if (j.contains("groups")) {
        const json& groups = rd.array(j["groups"], "/groups");
        for (std::size_t i = 0; i < groups.size(); ++i) {
            const std::string w = "/groups/" + std::to_string(i);
            Group g;
            const long long gid = rd.integer(rd.field(groups[i], "id", w), w + "/id");
            if (gid <= 0) rd.fail(w + "/id", "ids are positive");
            g.id = static_cast<GroupId>(gid);
            if (doc->findGroup(g.id)) rd.fail(w + "/id", "group id used twice");
            g.name = rd.string(rd.field(groups[i], "name", w), w + "/name");
            g.sync = groups[i].contains("sync") && groups[i]["sync"].is_boolean() && groups[i]["sync"].get<bool>();
            for (const json& m : rd.array(rd.field(groups[i], "members", w), w + "/members")) {
                const long long mid = rd.integer(m, w + "/members");
                if (mid <= 0 || !doc->tree().contains(static_cast<NodeId>(mid))) rd.fail(w + "/members", "no shape with id " + std::to_string(mid));
                g.members.push_back(static_cast<NodeId>(mid));
            }
            if (g.sync)
                for (std::size_t m = 1; m < g.members.size(); ++m)
                    if (!doc->tree().sameTopology(g.members[0], g.members[m])) rd.fail(w, "sync-group members differ in topology");
            maxGroup = std::max(maxGroup, g.id);
            doc->groups().push_back(std::move(g));
        }
    }
    if (j.contains("scans")) {
        const json& scans = rd.array(j["scans"], "/scans");
        for (std::size_t i = 0; i < scans.size(); ++i) {
            const std::string w = "/scans/" + std::to_string(i);
            ScanLayerRef r;
            r.name = scans[i].contains("name") ? rd.string(scans[i]["name"], w + "/name") : std::string();
            r.sourcePath = rd.string(rd.field(scans[i], "source", w), w + "/source");
            if (fs::path(r.sourcePath).is_relative() && !baseDir.empty()) r.sourcePath = (fs::path(baseDir) / r.sourcePath).lexically_normal().string();
            const std::string kind = scans[i].contains("kind") ? rd.string(scans[i]["kind"], w + "/kind") : std::string("cloud");
            if (kind != "cloud" && kind != "mesh") rd.fail(w + "/kind", "expected \"cloud\" or \"mesh\"");
            r.mesh = kind == "mesh";
            r.visible = !scans[i].contains("visible") || !scans[i]["visible"].is_boolean() || scans[i]["visible"].get<bool>();
            if (scans[i].contains("transform")) {  // absent in files before scan registration: identity
                const json& rows = rd.array(scans[i]["transform"], w + "/transform", 4);
                if (rows.size() != 4) rd.fail(w + "/transform", "expected 4 rows of 4 numbers");
                for (int row = 0; row < 4; ++row) {
                    const std::string wr = w + "/transform/" + std::to_string(row);
                    const json& v = rd.array(rows[static_cast<std::size_t>(row)], wr, 4);
                    if (v.size() != 4) rd.fail(wr, "expected 4 numbers");
                    for (int col = 0; col < 4; ++col) r.transform[col][row] = rd.number(v[static_cast<std::size_t>(col)], wr);
                }
                if (r.transform[0][3] != 0.0 || r.transform[1][3] != 0.0 || r.transform[2][3] != 0.0 || r.transform[3][3] != 1.0)
                    rd.fail(w + "/transform/3", "the last row must be 0 0 0 1");
            }
            for (const char* key : {"hidden", "deleted"}) {
                if (!scans[i].contains(key)) continue;
                std::vector<std::uint32_t>& out = std::string(key) == "hidden" ? r.hiddenRanges : r.deletedRanges;
                const json& a = rd.array(scans[i][key], w + "/" + key);
                if (a.size() % 2 != 0) rd.fail(w + "/" + key, "expected begin, end pairs");
                for (const json& v : a) {
                    const long long x = rd.integer(v, w + "/" + key);
                    if (x < 0 || x > 0xFFFFFFFFll) rd.fail(w + "/" + key, "point index out of range");
                    out.push_back(static_cast<std::uint32_t>(x));
                }
                for (std::size_t k = 0; k + 1 < out.size(); k += 2)
                    if (out[k] >= out[k + 1] || (k >= 2 && out[k] < out[k - 1])) rd.fail(w + "/" + key, "ranges must be increasing and non-empty");
            }
            doc->scans().pending().push_back(std::move(r));
        }
    }
    doc->tree().forEach([&](const Shape& s) {
        if (s.attributes.templateAssignment && !doc->templates().find(s.attributes.templateAssignment->name))
            rd.fail("shape " + std::to_string(s.id) + "/attributes/template", "names '" + s.attributes.templateAssignment->name + "', which is not in \"templates\"");
    });
    if (j.contains("next_node_id")) doc->tree().setNextId(std::max<NodeId>(doc->tree().nextId(), j["next_node_id"].get<NodeId>()));
    doc->setNextGroupId(std::max<GroupId>(maxGroup + 1, j.value("next_group_id", GroupId{1})));
    int maxCluster = -1;
    doc->tree().forEach([&](const Shape& s) { maxCluster = std::max(maxCluster, s.clusterId); });
    doc->setNextClusterId(std::max(maxCluster + 1, j.value("next_cluster_id", 0)));
    if (j.contains("operation_log") && j["operation_log"].is_object()) {
        const json& l = j["operation_log"];
        OperationLog& log = doc->log();
        log.splitOps = l.value("split_ops", 0);
        log.selectionOps = l.value("selection_ops", 0);
        log.attributeOps = l.value("attribute_ops", 0);
        log.undoOps = l.value("undo_ops", 0);
        log.modelingSeconds = l.value("modeling_seconds", 0.0);
    }
    return doc;
}

void saveProject(const Document& doc, const std::string& path) {
    // documentToJson names a layer by its file; a layer generated in memory has none and would be
    // dropped without a word (found by tests/io/test_undo_structural.cpp, issue 15).
    for (const ScanLayer& l : doc.scans().all())
        if (l.sourcePath.empty())
            throw InvalidStateError(path + ": scan layer '" + l.name +
                                    "' was generated in memory and has no file to name; write it to a file first, or it would be lost");
    const std::string base = fs::absolute(fs::path(path)).parent_path().string();
    writeFileAtomically(path, documentToJson(doc, base).dump(1) + "\n");
}

std::unique_ptr<Document> loadProject(const std::string& path) {
    const std::string text = readFile(path);
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        throw ParseError(path, "byte " + std::to_string(e.byte), "invalid JSON");
    }
    try {
        return documentFromJson(j, fs::absolute(fs::path(path)).parent_path().string(), path);
    } catch (const json::exception& e) {
        throw ParseError(path, "", std::string("unexpected value: ") + e.what());
    }
}

std::string canonicalDump(const Document& doc) {
    json j = documentToJson(doc, "");
    j.erase("next_node_id");
    j.erase("next_group_id");
    j.erase("next_cluster_id");
    j.erase("operation_log");
    return j.dump();
}

}  // namespace fenestra
