#include "model/commands/polygon_commands.h"

#include "model/error.h"

#include <cmath>

namespace fenestra {
namespace {

Shape& leaf(Document& doc, NodeId node) {
    if (!doc.tree().shape(node).isLeaf())
        throw InvalidArgumentError("shape " + doc.pathOf(node) + " is not a leaf: polygons live at leaves only");
    return doc.tree().edit(node);
}

void checkIndex(const Document& doc, NodeId node, int index) {
    const auto n = static_cast<int>(doc.tree().shape(node).polygons.size());
    if (index < 0 || index >= n)
        throw InvalidArgumentError("shape " + doc.pathOf(node) + " has no polygon " + std::to_string(index));
}

}  // namespace

void validatePolygon(const Polygon& p) {
    if (p.points.size() < 3) throw InvalidArgumentError("a polygon needs at least 3 points");
    for (const Vec2& v : p.points)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || v.x < 0.0 || v.x > 1.0 || v.y < 0.0 || v.y > 1.0)
            throw InvalidArgumentError("polygon points are shape-relative and must lie in [0,1]x[0,1]");
}

void AddPolygon::execute(Document& doc) {
    validatePolygon(m_polygon);
    leaf(doc, m_node).polygons.push_back(m_polygon);
}

void AddPolygon::undo(Document& doc) { doc.tree().edit(m_node).polygons.pop_back(); }

void SetPolygon::execute(Document& doc) {
    validatePolygon(m_new);
    checkIndex(doc, m_node, m_index);
    auto& polys = leaf(doc, m_node).polygons;
    m_old = polys[static_cast<std::size_t>(m_index)];
    polys[static_cast<std::size_t>(m_index)] = m_new;
}

void SetPolygon::undo(Document& doc) { doc.tree().edit(m_node).polygons[static_cast<std::size_t>(m_index)] = m_old; }

void RemovePolygon::execute(Document& doc) {
    checkIndex(doc, m_node, m_index);
    auto& polys = doc.tree().edit(m_node).polygons;
    m_old = polys[static_cast<std::size_t>(m_index)];
    polys.erase(polys.begin() + m_index);
}

void RemovePolygon::undo(Document& doc) {
    auto& polys = doc.tree().edit(m_node).polygons;
    polys.insert(polys.begin() + m_index, m_old);
}

}  // namespace fenestra
