#pragma once
// User gestures on the document. Each function is ONE undo step: it builds the commands of the
// gesture in a Transaction, so either all of them apply or none does (the document is unchanged
// after any exception). This is where the coherence rules of Musialski et al. 2012 live:
//
//  - Synchronized editing (Section 4.2): when `sync` names a sync-group and the target shape lies
//    in the subtree of one of its members, the edit is applied to the corresponding shape (same
//    child-index path) of EVERY member, at the same relative position.
//  - An individual edit inside a sync-group member keeps the group if all members still have the
//    same topology afterwards (moving a line), and releases it otherwise (Fig. 4); the release is
//    part of the same undo step.
//  - Group splits: one split applied to every shape of a list at the same relative position.
//
// All functions throw InvalidArgumentError / InvalidStateError with a message for the user.

#include "model/undo_stack.h"

#include <optional>
#include <string>
#include <vector>

namespace fenestra {

/// Where an edit applies: the target shape alone, or every corresponding shape of a sync-group.
struct SyncScope {
    GroupId syncGroup = kNoGroup;
};

/// The shapes an edit of `node` acts on under `scope`: the corresponding shapes of all members
/// (node first) when the scope is a sync-group above `node`, otherwise just `node`.
std::vector<NodeId> correspondingShapes(const Document& doc, NodeId node, SyncScope scope);

/// Manual split of `node` at absolute `position` (y for Horizontal, x for Vertical).
void splitAt(UndoStack& stack, NodeId node, SplitDirection direction, double position, SyncScope scope = {});
/// k split lines at relative positions t ∈ (0,1) in every shape of `nodes` (a group split).
void splitRelative(UndoStack& stack, const std::vector<NodeId>& nodes, SplitDirection direction,
                   const std::vector<double>& relative, const std::string& label);

/// The result of an automatic split on one shape: absolute split positions and a cluster label
/// per child (0..k-1, consistent across all shapes of one call).
struct AutoSplitApplication {
    NodeId node = kNoNode;
    SplitDirection direction = SplitDirection::Horizontal;
    std::vector<double> positions;
    std::vector<int> labels;
};
/// Applies automatic-split results as one step; allocates k document-wide cluster ids for the
/// call. Shapes with no split lines are left as they are.
void applyAutoSplit(UndoStack& stack, const std::vector<AutoSplitApplication>& results, int k, const std::string& label);

void moveSplitLine(UndoStack& stack, NodeId node, int index, double position, SyncScope scope = {});
void removeSplitLine(UndoStack& stack, NodeId node, int index, SyncScope scope = {});

/// Changes to attributes; unset fields are left alone.
struct AttributeEdit {
    std::optional<std::optional<double>> depth;  // set to nullopt-in-optional to clear (inherit)
    std::optional<std::optional<int>> material;
    std::optional<std::optional<Color>> color;
    std::optional<SemanticClass> semantic;
    std::vector<std::pair<std::string, std::string>> extraSet;
    std::vector<std::string> extraErase;
};
void setAttributes(UndoStack& stack, const std::vector<NodeId>& nodes, const AttributeEdit& edit);

void addPolygon(UndoStack& stack, NodeId node, const Polygon& polygon, SyncScope scope = {});
void setPolygon(UndoStack& stack, NodeId node, int index, const Polygon& polygon, SyncScope scope = {});
void removePolygon(UndoStack& stack, NodeId node, int index, SyncScope scope = {});

GroupId createGroup(UndoStack& stack, const std::string& name, const std::vector<NodeId>& members);
GroupId createSyncGroup(UndoStack& stack, const std::string& name, const std::vector<NodeId>& members);
void deleteGroup(UndoStack& stack, GroupId id);
void renameGroup(UndoStack& stack, GroupId id, const std::string& name);
/// Group algebra (Section 4.3 (e)): members ∪ shapes, members \ shapes.
void addToGroup(UndoStack& stack, GroupId id, const std::vector<NodeId>& shapes);
void subtractFromGroup(UndoStack& stack, GroupId id, const std::vector<NodeId>& shapes);
/// A new plain group holding the union of two groups.
GroupId unionGroups(UndoStack& stack, GroupId a, GroupId b, const std::string& name);

/// Adds an empty façade for an image; returns its root shape.
NodeId addFacade(UndoStack& stack, const Facade& facade);

}  // namespace fenestra
