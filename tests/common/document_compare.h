#pragma once
// A structural comparison of two documents written for the tests (issue 15): field by field over
// the in-memory model — façades, every shape with its attributes and polygons, groups, templates,
// scan layers with their point states and transforms, the id counters — never through
// documentToJson/canonicalDump, which would share any blind spot of the project writer.

#include "model/document.h"

#include <map>
#include <string>

namespace fenestra::test {

struct CompareOptions {
    bool counters = true;         // next node / group / cluster ids
    bool layerIds = true;         // a reload allocates new layer ids
    bool selectionBits = true;    // point selection is view state, not saved
};

inline std::string str(const Vec2& v) { return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ")"; }

/// "" when equal, else the first difference found, e.g. "shape 7: children differ".
inline std::string firstDifference(const Document& a, const Document& b, const CompareOptions& o = {}) {
    if (a.facades().size() != b.facades().size()) return "façade count " + std::to_string(a.facades().size()) + " vs " + std::to_string(b.facades().size());
    for (std::size_t i = 0; i < a.facades().size(); ++i) {
        const Facade &x = a.facades()[i], &y = b.facades()[i];
        const std::string f = "façade " + std::to_string(i) + ": ";
        if (x.name != y.name) return f + "name";
        if (x.imagePath != y.imagePath) return f + "image path " + x.imagePath + " vs " + y.imagePath;
        if (x.imageWidth != y.imageWidth || x.imageHeight != y.imageHeight) return f + "image size";
        if (x.root != y.root) return f + "root";
        if (x.metresPerUnit != y.metresPerUnit) return f + "metres per unit";
        if (x.wallFrame.has_value() != y.wallFrame.has_value() || (x.wallFrame && !(*x.wallFrame == *y.wallFrame))) return f + "wall frame";
    }
    std::map<NodeId, const Shape*> sa, sb;
    a.tree().forEach([&](const Shape& s) { sa[s.id] = &s; });
    b.tree().forEach([&](const Shape& s) { sb[s.id] = &s; });
    if (sa.size() != sb.size()) return "shape count " + std::to_string(sa.size()) + " vs " + std::to_string(sb.size());
    for (const auto& [id, x] : sa) {
        const auto it = sb.find(id);
        const std::string s = "shape " + std::to_string(id) + ": ";
        if (it == sb.end()) return s + "missing";
        const Shape& y = *it->second;
        if (x->parent != y.parent) return s + "parent";
        if (!(x->rect == y.rect)) return s + "rect";
        if (x->children != y.children) return s + "children";
        if (!x->isLeaf() && x->splitDirection != y.splitDirection) return s + "split direction";
        if (x->clusterId != y.clusterId) return s + "cluster id " + std::to_string(x->clusterId) + " vs " + std::to_string(y.clusterId);
        const Attributes &p = x->attributes, &q = y.attributes;
        if (p.depth != q.depth) return s + "depth";
        if (p.material != q.material) return s + "material";
        if (p.color != q.color) return s + "color";
        if (p.semantic != q.semantic) return s + "semantic class";
        if (p.extra != q.extra) return s + "extra attributes";
        if (p.templateAssignment.has_value() != q.templateAssignment.has_value()) return s + "template assignment present";
        if (p.templateAssignment) {
            const TemplateAssignment &t = *p.templateAssignment, &u = *q.templateAssignment;
            if (t.name != u.name) return s + "template name";
            if (!(t.offset == u.offset)) return s + "template offset " + str(t.offset) + " vs " + str(u.offset);
            if (t.weight != u.weight) return s + "template weight";
            if (t.score != u.score) return s + "template score";
        }
        if (x->polygons.size() != y.polygons.size()) return s + "polygon count";
        for (std::size_t k = 0; k < x->polygons.size(); ++k)
            if (x->polygons[k].points != y.polygons[k].points) return s + "polygon " + std::to_string(k);
    }
    if (a.groups().size() != b.groups().size()) return "group count";
    for (std::size_t i = 0; i < a.groups().size(); ++i) {
        const Group &x = a.groups()[i], &y = b.groups()[i];
        const std::string g = "group " + std::to_string(i) + ": ";
        if (x.id != y.id) return g + "id";
        if (x.name != y.name) return g + "name";
        if (x.members != y.members) return g + "members";
        if (x.sync != y.sync) return g + "sync flag";
    }
    if (a.templates().size() != b.templates().size()) return "template count";
    for (std::size_t i = 0; i < a.templates().size(); ++i) {
        const TemplateEntry &x = a.templates().all()[i], &y = b.templates().all()[i];
        const std::string t = "template " + x.name() + ": ";
        if (x.name() != y.name()) return t + "name " + y.name();
        if (x.weight != y.weight) return t + "weight";
        if (x.mesh.vertices != y.mesh.vertices) return t + "vertices";
        if (!(x.mesh.faces == y.mesh.faces)) return t + "faces or codes";
        if (!(x.mesh == y.mesh)) return t + "mesh";
    }
    if (a.scans().size() != b.scans().size()) return "scan layer count " + std::to_string(a.scans().size()) + " vs " + std::to_string(b.scans().size());
    for (std::size_t i = 0; i < a.scans().size(); ++i) {
        const ScanLayer &x = a.scans().all()[i], &y = b.scans().all()[i];
        const std::string l = "scan layer " + std::to_string(i) + ": ";
        if (o.layerIds && x.id != y.id) return l + "id";
        if (x.name != y.name) return l + "name";
        if (x.sourcePath != y.sourcePath) return l + "source";
        if (x.isCloud() != y.isCloud()) return l + "kind";
        if (x.isCloud() && x.cloud != y.cloud && x.cloud->positions != y.cloud->positions) return l + "points";
        if (x.isMesh() && x.mesh != y.mesh && (x.mesh->vertices != y.mesh->vertices || x.mesh->faces != y.mesh->faces)) return l + "mesh";
        if (x.visible != y.visible) return l + "visibility";
        if (x.transform != y.transform) return l + "transform";
        const std::uint8_t mask = o.selectionBits ? 0xff : static_cast<std::uint8_t>(~kPointSelected);
        for (std::size_t p = 0; p < x.pointCount(); ++p)
            if ((x.state(p) & mask) != (y.state(p) & mask))
                return l + "state of point " + std::to_string(p) + ": " + std::to_string(x.state(p)) + " vs " + std::to_string(y.state(p));
    }
    if (a.scans().pending().size() != b.scans().pending().size()) return "unresolved scan layer count";
    if (o.counters) {
        if (a.tree().nextId() != b.tree().nextId()) return "next node id";
        if (a.nextGroupId() != b.nextGroupId()) return "next group id";
        if (a.nextClusterId() != b.nextClusterId()) return "next cluster id";
    }
    return "";
}

}  // namespace fenestra::test
