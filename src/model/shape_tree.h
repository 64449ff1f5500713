#pragma once
// The shape tree: every shape of a document (all façades' trees) in one store keyed by stable id.
//
// Queries are free to call. The mutating primitives keep the tree's own invariants (parent/child
// links, children tile their parent exactly) but not the document's (groups, sync-groups): only
// commands under src/model/commands/ call them, and record what undo needs.

#include "model/shape.h"

#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

namespace fenestra {

class ShapeTree {
public:
    // ---- queries ----------------------------------------------------------------------------
    bool contains(NodeId id) const { return m_shapes.count(id) != 0; }
    /// Throws InvalidArgumentError ("no shape with id N") for an unknown id.
    const Shape& shape(NodeId id) const;
    const Shape* find(NodeId id) const;
    std::size_t size() const { return m_shapes.size(); }

    /// Positions of the split lines of `id` (absolute, along its split axis); line i separates
    /// child i from child i+1. Empty for a leaf.
    std::vector<double> splitPositions(NodeId id) const;
    /// The deepest shape under `root` containing `p`, or kNoNode if `p` is outside `root`.
    NodeId deepestAt(NodeId root, Vec2 p) const;
    NodeId rootOf(NodeId id) const;
    int depth(NodeId id) const;  // root = 0
    bool isAncestorOrSelf(NodeId ancestor, NodeId id) const;
    /// Child indices leading from `ancestor` down to `id`. Throws InvalidArgumentError if
    /// `ancestor` is not an ancestor-or-self of `id`.
    std::vector<int> pathFrom(NodeId ancestor, NodeId id) const;
    /// Follows child indices from `from`; kNoNode if the path does not exist there.
    NodeId follow(NodeId from, const std::vector<int>& path) const;
    /// Index of `id` among its parent's children (0 for a root).
    int childIndex(NodeId id) const;
    /// Pre-order ids of the subtree rooted at `id` (including it).
    std::vector<NodeId> subtree(NodeId id) const;
    std::vector<NodeId> leaves(NodeId root) const;
    /// Same number of children, split direction and arrangement, recursively (Fig. 4); sizes ignored.
    bool sameTopology(NodeId a, NodeId b) const;

    /// Attribute values after inheritance from ancestors.
    double effectiveDepth(NodeId id) const;
    SemanticClass effectiveSemantic(NodeId id) const;
    std::optional<int> effectiveMaterial(NodeId id) const;
    std::optional<Color> effectiveColor(NodeId id) const;

    // ---- mutating primitives (commands only) ------------------------------------------------
    NodeId allocateId() { return m_nextId++; }
    NodeId nextId() const { return m_nextId; }
    void setNextId(NodeId next) { m_nextId = next; }
    /// Inserts a shape whose id is already allocated; links it into its parent's children at
    /// `childIndex` (ignored for roots). Throws InvalidArgumentError on a duplicate id.
    void insert(Shape shape, int childIndex);
    /// Removes the subtree rooted at `id` and returns it in pre-order, ready for restoreSubtree.
    std::vector<Shape> extractSubtree(NodeId id);
    /// Re-inserts a subtree returned by extractSubtree at the given child index of its parent.
    void restoreSubtree(std::vector<Shape> shapes, int childIndex);
    /// Writable access; bumps the shape's version.
    Shape& edit(NodeId id);
    void forEach(const std::function<void(const Shape&)>& f) const;

private:
    std::unordered_map<NodeId, Shape> m_shapes;
    NodeId m_nextId = 1;
};

}  // namespace fenestra
