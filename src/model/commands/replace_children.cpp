#include "model/commands/replace_children.h"

#include "model/commands/split_shape.h"
#include "model/error.h"

#include <cmath>
#include <functional>
#include <sstream>

namespace fenestra {
namespace {

void validate(const Rect& r, const SplitLayout& l, const std::string& where) {
    const double start = r.start(l.direction), end = start + r.extent(l.direction);
    double prev = start;
    for (double p : l.positions) {
        if (!std::isfinite(p) || p - prev < kMinShapeExtent || p >= end) {
            std::ostringstream m;
            m << where << ": split line at " << p << " is outside " << start << " .. " << end << " or not increasing";
            throw InvalidArgumentError(m.str());
        }
        prev = p;
    }
    if (!l.positions.empty() && end - prev < kMinShapeExtent) throw InvalidArgumentError(where + ": the last split line would make an empty child");
    if (!l.children.empty() && l.children.size() != l.positions.size() + 1)
        throw InvalidArgumentError(where + ": need one child layout per child");
    for (std::size_t i = 0; i < l.children.size(); ++i) {
        const double a = i == 0 ? start : l.positions[i - 1], b = i == l.positions.size() ? end : l.positions[i];
        const Rect c = l.direction == SplitDirection::Horizontal ? Rect{r.x, a, r.w, b - a} : Rect{a, r.y, b - a, r.h};
        validate(c, l.children[i], where + "/" + std::to_string(i));
    }
}

}  // namespace

ReplaceChildren::ReplaceChildren(NodeId node, SplitLayout layout, std::string label)
    : m_node(node), m_layout(std::move(layout)), m_label(std::move(label)) {}

void ReplaceChildren::execute(Document& doc) {
    ShapeTree& tree = doc.tree();
    const Shape& s = tree.shape(m_node);
    const std::string where = "shape " + doc.pathOf(m_node);
    validate(s.rect, m_layout, where);
    for (NodeId c : s.children)
        for (NodeId n : tree.subtree(c))
            for (const Group& g : doc.groups())
                for (NodeId m : g.members)
                    if (m == n)
                        throw InvalidStateError(where + ": group '" + g.name + "' has a member in the split being replaced; delete or release it first");

    m_oldDirection = s.splitDirection;
    m_old.clear();
    const std::vector<NodeId> oldChildren = s.children;
    for (NodeId c : oldChildren) m_old.push_back(tree.extractSubtree(c));

    std::size_t next = 0;
    const bool fresh = m_ids.empty();
    auto idFor = [&]() {
        if (fresh) m_ids.push_back(tree.allocateId());
        return m_ids[next++];
    };
    // Pre-order creation, so redo hands out the same ids in the same order.
    std::function<void(NodeId, const SplitLayout&)> build = [&](NodeId parent, const SplitLayout& l) {
        if (l.positions.empty()) return;
        const Rect r = tree.shape(parent).rect;
        tree.edit(parent).splitDirection = l.direction;
        const double start = r.start(l.direction), end = start + r.extent(l.direction);
        for (std::size_t i = 0; i <= l.positions.size(); ++i) {
            const double a = i == 0 ? start : l.positions[i - 1], b = i == l.positions.size() ? end : l.positions[i];
            Shape child;
            child.id = idFor();
            child.parent = parent;
            child.rect = l.direction == SplitDirection::Horizontal ? Rect{r.x, a, r.w, b - a} : Rect{a, r.y, b - a, r.h};
            if (i < l.children.size())
                for (const auto& [k, v] : l.children[i].extra) child.attributes.extra[k] = v;
            const NodeId id = child.id;
            tree.insert(std::move(child), static_cast<int>(i));
            if (i < l.children.size()) build(id, l.children[i]);
        }
    };
    build(m_node, m_layout);
    m_newChildren = tree.shape(m_node).children;
}

void ReplaceChildren::undo(Document& doc) {
    ShapeTree& tree = doc.tree();
    for (auto it = m_newChildren.rbegin(); it != m_newChildren.rend(); ++it) tree.extractSubtree(*it);
    tree.edit(m_node).splitDirection = m_oldDirection;
    for (std::size_t i = 0; i < m_old.size(); ++i) tree.restoreSubtree(std::move(m_old[i]), static_cast<int>(i));
    m_old.clear();
}

std::size_t ReplaceChildren::memoryBytes() const {
    std::size_t n = sizeof(*this) + m_ids.capacity() * sizeof(NodeId);
    for (const auto& v : m_old) n += v.size() * sizeof(Shape);
    return n;
}

}  // namespace fenestra
