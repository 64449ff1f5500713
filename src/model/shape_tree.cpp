#include "model/shape_tree.h"

#include "model/error.h"

#include <algorithm>
#include <string>

namespace fenestra {

const Shape& ShapeTree::shape(NodeId id) const {
    auto it = m_shapes.find(id);
    if (it == m_shapes.end()) throw InvalidArgumentError("no shape with id " + std::to_string(id));
    return it->second;
}

const Shape* ShapeTree::find(NodeId id) const {
    auto it = m_shapes.find(id);
    return it == m_shapes.end() ? nullptr : &it->second;
}

std::vector<double> ShapeTree::splitPositions(NodeId id) const {
    const Shape& s = shape(id);
    std::vector<double> out;
    for (std::size_t i = 1; i < s.children.size(); ++i) out.push_back(shape(s.children[i]).rect.start(s.splitDirection));
    return out;
}

NodeId ShapeTree::deepestAt(NodeId root, Vec2 p) const {
    const Shape* s = find(root);
    if (!s || !s->rect.contains(p)) return kNoNode;
    for (;;) {
        const Shape* next = nullptr;
        for (NodeId c : s->children) {
            const Shape& child = shape(c);
            if (child.rect.contains(p)) {
                next = &child;
                break;
            }
        }
        if (!next) return s->id;
        s = next;
    }
}

NodeId ShapeTree::rootOf(NodeId id) const {
    const Shape* s = &shape(id);
    while (s->parent != kNoNode) s = &shape(s->parent);
    return s->id;
}

int ShapeTree::depth(NodeId id) const {
    int d = 0;
    for (const Shape* s = &shape(id); s->parent != kNoNode; s = &shape(s->parent)) ++d;
    return d;
}

bool ShapeTree::isAncestorOrSelf(NodeId ancestor, NodeId id) const {
    for (NodeId cur = id; cur != kNoNode; cur = shape(cur).parent)
        if (cur == ancestor) return true;
    return false;
}

int ShapeTree::childIndex(NodeId id) const {
    const Shape& s = shape(id);
    if (s.parent == kNoNode) return 0;
    const auto& siblings = shape(s.parent).children;
    return static_cast<int>(std::find(siblings.begin(), siblings.end(), id) - siblings.begin());
}

std::vector<int> ShapeTree::pathFrom(NodeId ancestor, NodeId id) const {
    std::vector<int> path;
    NodeId cur = id;
    while (cur != ancestor) {
        const Shape& s = shape(cur);
        if (s.parent == kNoNode)
            throw InvalidArgumentError("shape " + std::to_string(ancestor) + " is not an ancestor of shape " +
                                       std::to_string(id));
        path.push_back(childIndex(cur));
        cur = s.parent;
    }
    std::reverse(path.begin(), path.end());
    return path;
}

NodeId ShapeTree::follow(NodeId from, const std::vector<int>& path) const {
    const Shape* s = find(from);
    for (int i : path) {
        if (!s || i < 0 || i >= static_cast<int>(s->children.size())) return kNoNode;
        s = find(s->children[static_cast<std::size_t>(i)]);
    }
    return s ? s->id : kNoNode;
}

std::vector<NodeId> ShapeTree::subtree(NodeId id) const {
    std::vector<NodeId> out;
    std::vector<NodeId> stack{id};
    while (!stack.empty()) {
        NodeId cur = stack.back();
        stack.pop_back();
        out.push_back(cur);
        const auto& ch = shape(cur).children;
        for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
    }
    return out;
}

std::vector<NodeId> ShapeTree::leaves(NodeId root) const {
    std::vector<NodeId> out;
    for (NodeId id : subtree(root))
        if (shape(id).isLeaf()) out.push_back(id);
    return out;
}

bool ShapeTree::sameTopology(NodeId a, NodeId b) const {
    const Shape& sa = shape(a);
    const Shape& sb = shape(b);
    if (sa.children.size() != sb.children.size()) return false;
    if (sa.children.empty()) return true;
    if (sa.splitDirection != sb.splitDirection) return false;
    for (std::size_t i = 0; i < sa.children.size(); ++i)
        if (!sameTopology(sa.children[i], sb.children[i])) return false;
    return true;
}

double ShapeTree::effectiveDepth(NodeId id) const {
    for (const Shape* s = &shape(id);; s = &shape(s->parent)) {
        if (s->attributes.depth) return *s->attributes.depth;
        if (s->parent == kNoNode) return 0.0;
    }
}

SemanticClass ShapeTree::effectiveSemantic(NodeId id) const {
    for (const Shape* s = &shape(id);; s = &shape(s->parent)) {
        if (s->attributes.semantic != SemanticClass::Unset) return s->attributes.semantic;
        if (s->parent == kNoNode) return SemanticClass::Unset;
    }
}

std::optional<int> ShapeTree::effectiveMaterial(NodeId id) const {
    for (const Shape* s = &shape(id);; s = &shape(s->parent)) {
        if (s->attributes.material) return s->attributes.material;
        if (s->parent == kNoNode) return std::nullopt;
    }
}

std::optional<Color> ShapeTree::effectiveColor(NodeId id) const {
    for (const Shape* s = &shape(id);; s = &shape(s->parent)) {
        if (s->attributes.color) return s->attributes.color;
        if (s->parent == kNoNode) return std::nullopt;
    }
}

void ShapeTree::insert(Shape s, int index) {
    if (s.id == kNoNode || contains(s.id)) throw InvalidArgumentError("shape id " + std::to_string(s.id) + " is taken");
    if (s.parent != kNoNode) {
        auto& siblings = edit(s.parent).children;
        index = std::clamp(index, 0, static_cast<int>(siblings.size()));
        siblings.insert(siblings.begin() + index, s.id);
    }
    m_nextId = std::max(m_nextId, s.id + 1);
    m_shapes.emplace(s.id, std::move(s));
}

std::vector<Shape> ShapeTree::extractSubtree(NodeId id) {
    std::vector<NodeId> ids = subtree(id);
    const NodeId parent = shape(id).parent;
    if (parent != kNoNode) {
        auto& siblings = edit(parent).children;
        siblings.erase(std::find(siblings.begin(), siblings.end(), id));
    }
    std::vector<Shape> out;
    out.reserve(ids.size());
    for (NodeId n : ids) {
        auto it = m_shapes.find(n);
        out.push_back(std::move(it->second));
        m_shapes.erase(it);
    }
    return out;
}

void ShapeTree::restoreSubtree(std::vector<Shape> shapes, int index) {
    if (shapes.empty()) return;
    // The subtree root is linked into its parent; descendants keep their own children lists.
    Shape root = std::move(shapes.front());
    std::vector<NodeId> rootChildren = std::move(root.children);
    root.children.clear();
    const NodeId rootId = root.id;
    insert(std::move(root), index);
    m_shapes.at(rootId).children = std::move(rootChildren);
    for (std::size_t i = 1; i < shapes.size(); ++i) {
        const NodeId nid = shapes[i].id;
        m_nextId = std::max(m_nextId, nid + 1);
        m_shapes.emplace(nid, std::move(shapes[i]));
    }
}

Shape& ShapeTree::edit(NodeId id) {
    auto it = m_shapes.find(id);
    if (it == m_shapes.end()) throw InvalidArgumentError("no shape with id " + std::to_string(id));
    ++it->second.version;
    return it->second;
}

void ShapeTree::forEach(const std::function<void(const Shape&)>& f) const {
    for (const auto& [id, s] : m_shapes) f(s);
}

}  // namespace fenestra
