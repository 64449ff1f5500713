#include "model/commands/remove_split_line.h"

#include "model/error.h"

#include <algorithm>
#include <unordered_set>

namespace fenestra {

RemoveSplitLine::RemoveSplitLine(NodeId node, int index) : m_node(node), m_index(index) {}

void RemoveSplitLine::execute(Document& doc) {
    ShapeTree& tree = doc.tree();
    const Shape& s = tree.shape(m_node);
    if (m_index < 0 || m_index + 1 >= static_cast<int>(s.children.size()))
        throw InvalidArgumentError("shape " + doc.pathOf(m_node) + " has no split line " + std::to_string(m_index));
    const bool collapse = s.children.size() == 2;
    m_first = s.children[static_cast<std::size_t>(m_index)];
    const NodeId second = s.children[static_cast<std::size_t>(m_index) + 1];

    std::unordered_set<NodeId> removed;
    for (NodeId n : tree.subtree(m_first))
        if (n != m_first || collapse) removed.insert(n);
    for (NodeId n : tree.subtree(second)) removed.insert(n);

    m_memberships.clear();
    for (Group& g : doc.groups()) {
        for (std::size_t i = 0; i < g.members.size();) {
            if (removed.count(g.members[i])) {
                m_memberships.push_back({g.id, i, g.members[i]});
                g.members.erase(g.members.begin() + static_cast<long>(i));
            } else {
                ++i;
            }
        }
    }

    const Shape& first = tree.shape(m_first);
    m_firstRect = first.rect;
    m_firstDirection = first.splitDirection;
    const Rect secondRect = tree.shape(second).rect;
    m_firstChildren.clear();
    while (!tree.shape(m_first).children.empty()) m_firstChildren.push_back(tree.extractSubtree(tree.shape(m_first).children.front()));
    m_second = tree.extractSubtree(second);
    Rect& r = tree.edit(m_first).rect;
    r.w = std::max(r.right(), secondRect.right()) - r.x;
    r.h = std::max(r.bottom(), secondRect.bottom()) - r.y;
    m_collapsed.clear();
    if (collapse) m_collapsed = tree.extractSubtree(m_first);
}

void RemoveSplitLine::undo(Document& doc) {
    ShapeTree& tree = doc.tree();
    if (!m_collapsed.empty()) tree.restoreSubtree(std::move(m_collapsed), m_index);
    m_collapsed.clear();
    Shape& first = tree.edit(m_first);
    first.rect = m_firstRect;
    first.splitDirection = m_firstDirection;
    tree.restoreSubtree(std::move(m_second), m_index + 1);
    m_second.clear();
    for (std::size_t i = 0; i < m_firstChildren.size(); ++i) tree.restoreSubtree(std::move(m_firstChildren[i]), static_cast<int>(i));
    m_firstChildren.clear();
    for (auto it = m_memberships.rbegin(); it != m_memberships.rend(); ++it) {
        auto& members = doc.editGroup(it->group).members;
        members.insert(members.begin() + static_cast<long>(std::min(it->index, members.size())), it->node);
    }
}

std::size_t RemoveSplitLine::memoryBytes() const {
    std::size_t bytes = sizeof(*this) + (m_second.size() + m_collapsed.size()) * sizeof(Shape) + m_memberships.size() * sizeof(Membership);
    for (const auto& sub : m_firstChildren) bytes += sub.size() * sizeof(Shape);
    return bytes;
}

}  // namespace fenestra
