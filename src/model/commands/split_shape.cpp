#include "model/commands/split_shape.h"

#include "model/error.h"

#include <cmath>
#include <sstream>

namespace fenestra {

SplitShape::SplitShape(NodeId node, SplitDirection direction, std::vector<double> positions, std::vector<int> clusterIds)
    : m_node(node), m_direction(direction), m_positions(std::move(positions)), m_clusterIds(std::move(clusterIds)) {}

void SplitShape::execute(Document& doc) {
    ShapeTree& tree = doc.tree();
    const Shape& s = tree.shape(m_node);
    const std::string where = "shape " + doc.pathOf(m_node);
    if (!s.isLeaf()) throw InvalidArgumentError(where + " is already split; split one of its children or remove its split lines first");
    if (m_positions.empty()) throw InvalidArgumentError(where + ": a split needs at least one split line");
    if (!m_clusterIds.empty() && m_clusterIds.size() != m_positions.size() + 1)
        throw InvalidArgumentError(where + ": need one cluster id per child");
    const double start = s.rect.start(m_direction);
    const double end = start + s.rect.extent(m_direction);
    double prev = start;
    for (double p : m_positions) {
        if (!std::isfinite(p) || p <= start || p >= end) {
            std::ostringstream msg;
            msg << where << ": split line at " << p << " is outside the shape (" << start << " .. " << end << ")";
            throw InvalidArgumentError(msg.str());
        }
        if (p - prev < kMinShapeExtent) {
            std::ostringstream msg;
            msg << where << ": split line at " << p << " would make an empty child";
            throw InvalidArgumentError(msg.str());
        }
        prev = p;
    }
    if (end - prev < kMinShapeExtent) throw InvalidArgumentError(where + ": the last split line would make an empty child");

    if (m_children.empty())
        for (std::size_t i = 0; i <= m_positions.size(); ++i) m_children.push_back(tree.allocateId());

    const Rect r = s.rect;
    m_oldDirection = s.splitDirection;
    tree.edit(m_node).splitDirection = m_direction;
    for (std::size_t i = 0; i < m_children.size(); ++i) {
        const double a = i == 0 ? start : m_positions[i - 1];
        const double b = i == m_positions.size() ? end : m_positions[i];
        Shape child;
        child.id = m_children[i];
        child.parent = m_node;
        child.rect = m_direction == SplitDirection::Horizontal ? Rect{r.x, a, r.w, b - a} : Rect{a, r.y, b - a, r.h};
        child.clusterId = m_clusterIds.empty() ? kNoCluster : m_clusterIds[i];
        tree.insert(std::move(child), static_cast<int>(i));
    }
}

void SplitShape::undo(Document& doc) {
    ShapeTree& tree = doc.tree();
    for (auto it = m_children.rbegin(); it != m_children.rend(); ++it) tree.extractSubtree(*it);
    tree.edit(m_node).splitDirection = m_oldDirection;
}

std::string SplitShape::label() const {
    std::ostringstream out;
    out << "Split " << (m_direction == SplitDirection::Horizontal ? "horizontally" : "vertically") << " into "
        << m_positions.size() + 1;
    return out.str();
}

std::size_t SplitShape::memoryBytes() const {
    return sizeof(*this) + m_positions.capacity() * sizeof(double) + m_clusterIds.capacity() * sizeof(int) +
           m_children.capacity() * sizeof(NodeId);
}

}  // namespace fenestra
