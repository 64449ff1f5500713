#include "model/editing.h"

#include "model/commands/add_facade.h"
#include "model/commands/group_commands.h"
#include "model/commands/move_split_line.h"
#include "model/commands/polygon_commands.h"
#include "model/commands/remove_split_line.h"
#include "model/commands/set_attributes.h"
#include "model/commands/split_shape.h"
#include "model/error.h"

#include <algorithm>
#include <set>

namespace fenestra {
namespace {

/// Sync-groups above any of `nodes`, collected BEFORE an edit (the nodes may vanish with it).
std::set<GroupId> syncGroupsAboveAll(const Document& doc, const std::vector<NodeId>& nodes) {
    std::set<GroupId> out;
    for (NodeId n : nodes)
        for (GroupId g : doc.syncGroupsAbove(n)) out.insert(g);
    return out;
}

/// Releases each of `candidates` whose members no longer share one topology, or that has
/// fewer than two members left (Section 4.2, Fig. 4 b). Runs inside the gesture's transaction.
void releaseBrokenSyncGroups(Transaction& tx, const std::set<GroupId>& candidates) {
    const Document& doc = tx.document();
    for (GroupId id : candidates) {
        const Group* g = doc.findGroup(id);
        if (!g) continue;
        bool broken = g->members.size() < 2;
        for (std::size_t i = 1; !broken && i < g->members.size(); ++i)
            broken = !doc.tree().sameTopology(g->members[0], g->members[i]);
        if (broken) tx.add(std::make_unique<DeleteGroup>(id));
    }
}

double relativeIn(const Rect& r, SplitDirection d, double position) { return (position - r.start(d)) / r.extent(d); }
double absoluteIn(const Rect& r, SplitDirection d, double t) { return r.start(d) + t * r.extent(d); }

std::string countSuffix(std::size_t n) { return n > 1 ? " (" + std::to_string(n) + " shapes)" : std::string(); }

}  // namespace

std::vector<NodeId> correspondingShapes(const Document& doc, NodeId node, SyncScope scope) {
    const ShapeTree& tree = doc.tree();
    tree.shape(node);  // throws for an unknown id
    if (scope.syncGroup == kNoGroup) return {node};
    const Group& g = doc.group(scope.syncGroup);
    if (!g.sync) throw InvalidArgumentError("'" + g.name + "' is not a sync-group");
    NodeId member = kNoNode;
    for (NodeId m : g.members)
        if (tree.contains(m) && tree.isAncestorOrSelf(m, node)) member = m;
    if (member == kNoNode) return {node};
    const std::vector<int> path = tree.pathFrom(member, node);
    std::vector<NodeId> out{node};
    for (NodeId m : g.members) {
        if (m == member) continue;
        const NodeId other = tree.follow(m, path);
        // Members share a topology by construction; a missing twin means the document is corrupt.
        if (other == kNoNode) throw InvalidStateError("sync-group '" + g.name + "' has members of different topology");
        out.push_back(other);
    }
    return out;
}

void splitAt(UndoStack& stack, NodeId node, SplitDirection direction, double position, SyncScope scope) {
    Document& doc = stack.document();
    const std::vector<NodeId> targets = correspondingShapes(doc, node, scope);
    const double t = relativeIn(doc.tree().shape(node).rect, direction, position);
    const std::set<GroupId> watched = syncGroupsAboveAll(doc, targets);
    Transaction tx(stack, (targets.size() > 1 ? "Sync-split" : "Split") + countSuffix(targets.size()));
    for (NodeId target : targets) {
        const double p = target == node ? position : absoluteIn(doc.tree().shape(target).rect, direction, t);
        tx.add(std::make_unique<SplitShape>(target, direction, std::vector<double>{p}));
    }
    releaseBrokenSyncGroups(tx, watched);
    tx.commit();
}

void splitRelative(UndoStack& stack, const std::vector<NodeId>& nodes, SplitDirection direction,
                   const std::vector<double>& relative, const std::string& label) {
    Document& doc = stack.document();
    if (nodes.empty()) throw InvalidStateError("nothing selected to split");
    const std::set<GroupId> watched = syncGroupsAboveAll(doc, nodes);
    Transaction tx(stack, label + countSuffix(nodes.size()));
    for (NodeId n : nodes) {
        const Rect& r = doc.tree().shape(n).rect;
        std::vector<double> positions;
        for (double t : relative) positions.push_back(absoluteIn(r, direction, t));
        tx.add(std::make_unique<SplitShape>(n, direction, std::move(positions)));
    }
    releaseBrokenSyncGroups(tx, watched);
    tx.commit();
}

void applyAutoSplit(UndoStack& stack, const std::vector<AutoSplitApplication>& results, int k, const std::string& label) {
    Document& doc = stack.document();
    if (results.empty()) throw InvalidStateError("nothing selected to split");
    std::vector<NodeId> nodes;
    for (const auto& r : results) nodes.push_back(r.node);
    const std::set<GroupId> watched = syncGroupsAboveAll(doc, nodes);
    const int base = doc.allocateClusterIds(k);
    Transaction tx(stack, label + countSuffix(results.size()));
    for (const auto& r : results) {
        if (r.positions.empty()) continue;
        std::vector<int> clusters;
        for (int l : r.labels) clusters.push_back(base + l);
        tx.add(std::make_unique<SplitShape>(r.node, r.direction, r.positions, clusters));
    }
    releaseBrokenSyncGroups(tx, watched);
    tx.commit();
}

void moveSplitLine(UndoStack& stack, NodeId node, int index, double position, SyncScope scope) {
    Document& doc = stack.document();
    const std::vector<NodeId> targets = correspondingShapes(doc, node, scope);
    const Shape& s = doc.tree().shape(node);
    const double t = relativeIn(s.rect, s.splitDirection, position);
    const std::set<GroupId> watched = syncGroupsAboveAll(doc, targets);
    Transaction tx(stack, (targets.size() > 1 ? "Sync-move split line" : "Move split line") + countSuffix(targets.size()));
    for (NodeId target : targets) {
        const Shape& ts = doc.tree().shape(target);
        const double p = target == node ? position : absoluteIn(ts.rect, ts.splitDirection, t);
        tx.add(std::make_unique<MoveSplitLine>(target, index, p));
    }
    releaseBrokenSyncGroups(tx, watched);
    tx.commit();
}

void removeSplitLine(UndoStack& stack, NodeId node, int index, SyncScope scope) {
    Document& doc = stack.document();
    const std::vector<NodeId> targets = correspondingShapes(doc, node, scope);
    const std::set<GroupId> watched = syncGroupsAboveAll(doc, targets);
    Transaction tx(stack, (targets.size() > 1 ? "Sync-remove split line" : "Remove split line") + countSuffix(targets.size()));
    for (NodeId target : targets) tx.add(std::make_unique<RemoveSplitLine>(target, index));
    // Removing the line of a shape above the members may delete members: watch those groups too.
    std::set<GroupId> all = watched;
    for (const Group& g : doc.groups())
        if (g.sync) all.insert(g.id);
    releaseBrokenSyncGroups(tx, all);
    tx.commit();
}

void setAttributes(UndoStack& stack, const std::vector<NodeId>& nodes, const AttributeEdit& edit) {
    Document& doc = stack.document();
    if (nodes.empty()) throw InvalidStateError("nothing selected to set attributes on");
    Transaction tx(stack, "Set attributes" + countSuffix(nodes.size()));
    for (NodeId n : nodes) {
        Attributes a = doc.tree().shape(n).attributes;
        if (edit.depth) a.depth = *edit.depth;
        if (edit.material) a.material = *edit.material;
        if (edit.color) a.color = *edit.color;
        if (edit.semantic) a.semantic = *edit.semantic;
        for (const auto& [k, v] : edit.extraSet) a.extra[k] = v;
        for (const auto& k : edit.extraErase) a.extra.erase(k);
        tx.add(std::make_unique<SetAttributes>(n, std::move(a)));
    }
    tx.commit();
}

void addPolygon(UndoStack& stack, NodeId node, const Polygon& polygon, SyncScope scope) {
    const std::vector<NodeId> targets = correspondingShapes(stack.document(), node, scope);
    Transaction tx(stack, "Add polygon" + countSuffix(targets.size()));
    for (NodeId t : targets) tx.add(std::make_unique<AddPolygon>(t, polygon));
    tx.commit();
}

void setPolygon(UndoStack& stack, NodeId node, int index, const Polygon& polygon, SyncScope scope) {
    const std::vector<NodeId> targets = correspondingShapes(stack.document(), node, scope);
    Transaction tx(stack, "Edit polygon" + countSuffix(targets.size()));
    for (NodeId t : targets) tx.add(std::make_unique<SetPolygon>(t, index, polygon));
    tx.commit();
}

void removePolygon(UndoStack& stack, NodeId node, int index, SyncScope scope) {
    const std::vector<NodeId> targets = correspondingShapes(stack.document(), node, scope);
    Transaction tx(stack, "Remove polygon" + countSuffix(targets.size()));
    for (NodeId t : targets) tx.add(std::make_unique<RemovePolygon>(t, index));
    tx.commit();
}

GroupId createGroup(UndoStack& stack, const std::string& name, const std::vector<NodeId>& members) {
    auto cmd = std::make_unique<CreateGroup>(name, members, false);
    CreateGroup* raw = cmd.get();
    stack.push(std::move(cmd));
    return raw->groupId();
}

GroupId createSyncGroup(UndoStack& stack, const std::string& name, const std::vector<NodeId>& members) {
    auto cmd = std::make_unique<CreateGroup>(name, members, true);
    CreateGroup* raw = cmd.get();
    stack.push(std::move(cmd));
    return raw->groupId();
}

void deleteGroup(UndoStack& stack, GroupId id) { stack.push(std::make_unique<DeleteGroup>(id)); }

void renameGroup(UndoStack& stack, GroupId id, const std::string& name) { stack.push(std::make_unique<RenameGroup>(id, name)); }

void addToGroup(UndoStack& stack, GroupId id, const std::vector<NodeId>& shapes) {
    const Group& g = stack.document().group(id);
    std::vector<NodeId> members = g.members;
    for (NodeId n : shapes)
        if (std::find(members.begin(), members.end(), n) == members.end()) members.push_back(n);
    stack.push(std::make_unique<SetGroupMembers>(id, std::move(members), "Add to group " + g.name));
}

void subtractFromGroup(UndoStack& stack, GroupId id, const std::vector<NodeId>& shapes) {
    const Group& g = stack.document().group(id);
    std::vector<NodeId> members;
    for (NodeId n : g.members)
        if (std::find(shapes.begin(), shapes.end(), n) == shapes.end()) members.push_back(n);
    stack.push(std::make_unique<SetGroupMembers>(id, std::move(members), "Subtract from group " + g.name));
}

GroupId unionGroups(UndoStack& stack, GroupId a, GroupId b, const std::string& name) {
    std::vector<NodeId> members = stack.document().group(a).members;
    for (NodeId n : stack.document().group(b).members)
        if (std::find(members.begin(), members.end(), n) == members.end()) members.push_back(n);
    return createGroup(stack, name, members);
}

NodeId addFacade(UndoStack& stack, const Facade& facade) {
    auto cmd = std::make_unique<AddFacade>(facade);
    AddFacade* raw = cmd.get();
    stack.push(std::move(cmd));
    return raw->root();
}

}  // namespace fenestra
