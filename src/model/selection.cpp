#include "model/selection.h"

#include "model/error.h"

#include <algorithm>

namespace fenestra {
namespace {

bool has(const Selection& s, NodeId n) { return std::find(s.begin(), s.end(), n) != s.end(); }

NodeId clusteredAncestorOrSelf(const ShapeTree& tree, NodeId n) {
    for (NodeId cur = n; cur != kNoNode; cur = tree.shape(cur).parent)
        if (tree.shape(cur).clusterId != kNoCluster) return cur;
    return kNoNode;
}

}  // namespace

Selection singleSelect(const Document& doc, const Selection& current, NodeId clicked) {
    const ShapeTree& tree = doc.tree();
    tree.shape(clicked);
    if (current.size() == 1 && tree.contains(current[0]) && tree.isAncestorOrSelf(current[0], clicked)) {
        const NodeId parent = tree.shape(current[0]).parent;
        if (parent != kNoNode) return {parent};
    }
    return {clicked};
}

Selection toggleSelect(const Document& doc, const Selection& current, NodeId clicked) {
    const ShapeTree& tree = doc.tree();
    tree.shape(clicked);
    Selection out = current;
    for (auto it = out.begin(); it != out.end(); ++it)
        if (tree.contains(*it) && tree.isAncestorOrSelf(*it, clicked)) {
            out.erase(it);
            return out;
        }
    out.push_back(clicked);
    return out;
}

int clusterSelectMaxLevel(const Document& doc, NodeId clicked) {
    const ShapeTree& tree = doc.tree();
    const NodeId s = clusteredAncestorOrSelf(tree, clicked);
    return s == kNoNode ? 0 : tree.depth(s);
}

Selection clusterSelect(const Document& doc, NodeId clicked, int level) {
    const ShapeTree& tree = doc.tree();
    const NodeId s = clusteredAncestorOrSelf(tree, clicked);
    if (s == kNoNode)
        throw InvalidArgumentError("shape " + doc.pathOf(clicked) + " has no cluster id: it was not made by an automatic split");
    const int cluster = tree.shape(s).clusterId;
    const int depth = tree.depth(s);
    Selection out;
    if (level + 1 > depth) {
        // Above the root: every shape with this cluster id, in document order.
        for (const Facade& f : doc.facades())
            for (NodeId n : tree.subtree(f.root))
                if (tree.shape(n).clusterId == cluster) out.push_back(n);
        return out;
    }
    NodeId ancestor = s;
    for (int i = 0; i <= level; ++i) ancestor = tree.shape(ancestor).parent;
    const int ancestorDepth = depth - level - 1;
    for (NodeId n : tree.subtree(ancestor))
        if (tree.shape(n).clusterId == cluster && tree.depth(n) == ancestorDepth + level + 1) out.push_back(n);
    return out;
}

Selection syncSelect(const Document& doc, GroupId syncGroup, NodeId clicked) {
    const ShapeTree& tree = doc.tree();
    const Group& g = doc.group(syncGroup);
    if (!g.sync) throw InvalidArgumentError("'" + g.name + "' is not a sync-group");
    NodeId member = kNoNode;
    for (NodeId m : g.members)
        if (tree.contains(m) && tree.isAncestorOrSelf(m, clicked)) member = m;
    if (member == kNoNode) throw InvalidArgumentError("shape " + doc.pathOf(clicked) + " is not inside sync-group '" + g.name + "'");
    const std::vector<int> path = tree.pathFrom(member, clicked);
    Selection out{clicked};
    for (NodeId m : g.members) {
        if (m == member) continue;
        const NodeId other = tree.follow(m, path);
        if (other != kNoNode) out.push_back(other);
    }
    return out;
}

Selection addGroupToSelection(const Document& doc, const Selection& current, GroupId group) {
    Selection out = current;
    for (NodeId n : doc.group(group).members)
        if (!has(out, n)) out.push_back(n);
    return out;
}

Selection subtractGroupFromSelection(const Document& doc, const Selection& current, GroupId group) {
    const Group& g = doc.group(group);
    Selection out;
    for (NodeId n : current)
        if (!g.contains(n)) out.push_back(n);
    return out;
}

Selection pruneSelection(const Document& doc, const Selection& current) {
    Selection out;
    for (NodeId n : current)
        if (doc.tree().contains(n)) out.push_back(n);
    return out;
}

}  // namespace fenestra
