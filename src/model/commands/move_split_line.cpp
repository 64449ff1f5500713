#include "model/commands/move_split_line.h"

#include "model/commands/split_shape.h"
#include "model/error.h"

#include <cmath>
#include <sstream>

namespace fenestra {
namespace {

// Maps the interval [from0, from0+fromLen) onto [to0, to0+toLen) along one axis for a whole subtree.
void remapSubtree(ShapeTree& tree, NodeId root, SplitDirection axis, double from0, double fromLen, double to0, double toLen) {
    const double scale = toLen / fromLen;
    for (NodeId id : tree.subtree(root)) {
        Rect& r = tree.edit(id).rect;
        if (axis == SplitDirection::Horizontal) {
            const double y0 = to0 + (r.y - from0) * scale;
            const double y1 = to0 + (r.bottom() - from0) * scale;
            r.y = y0;
            r.h = y1 - y0;
        } else {
            const double x0 = to0 + (r.x - from0) * scale;
            const double x1 = to0 + (r.right() - from0) * scale;
            r.x = x0;
            r.w = x1 - x0;
        }
    }
}

}  // namespace

MoveSplitLine::MoveSplitLine(NodeId node, int index, double position) : m_node(node), m_index(index), m_position(position) {}

void MoveSplitLine::execute(Document& doc) {
    ShapeTree& tree = doc.tree();
    const Shape& s = tree.shape(m_node);
    const std::string where = "shape " + doc.pathOf(m_node);
    if (m_index < 0 || m_index + 1 >= static_cast<int>(s.children.size()))
        throw InvalidArgumentError(where + " has no split line " + std::to_string(m_index));
    const SplitDirection d = s.splitDirection;
    const NodeId a = s.children[static_cast<std::size_t>(m_index)];
    const NodeId b = s.children[static_cast<std::size_t>(m_index) + 1];
    const double a0 = tree.shape(a).rect.start(d);
    const double aLen = tree.shape(a).rect.extent(d);
    const double b1 = tree.shape(b).rect.start(d) + tree.shape(b).rect.extent(d);
    if (!std::isfinite(m_position) || m_position - a0 < kMinShapeExtent || b1 - m_position < kMinShapeExtent) {
        std::ostringstream msg;
        msg << where << ": split line " << m_index << " can only move between " << a0 << " and " << b1 << " (asked " << m_position << ")";
        throw InvalidArgumentError(msg.str());
    }
    m_oldRects.clear();
    for (NodeId n : tree.subtree(a)) m_oldRects.emplace_back(n, tree.shape(n).rect);
    for (NodeId n : tree.subtree(b)) m_oldRects.emplace_back(n, tree.shape(n).rect);
    const double oldLine = a0 + aLen;
    remapSubtree(tree, a, d, a0, oldLine - a0, a0, m_position - a0);
    remapSubtree(tree, b, d, oldLine, b1 - oldLine, m_position, b1 - m_position);
    // Pin the shared edge exactly, so children keep tiling their parent without float gaps.
    Rect& ra = tree.edit(a).rect;
    Rect& rb = tree.edit(b).rect;
    if (d == SplitDirection::Horizontal) {
        ra.h = m_position - ra.y;
        rb.y = m_position;
        rb.h = b1 - m_position;
    } else {
        ra.w = m_position - ra.x;
        rb.x = m_position;
        rb.w = b1 - m_position;
    }
}

void MoveSplitLine::undo(Document& doc) {
    for (const auto& [id, rect] : m_oldRects) doc.tree().edit(id).rect = rect;
}

}  // namespace fenestra
