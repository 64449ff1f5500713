#pragma once
// Selection operations of Musialski et al. 2012, Section 4.3 (Fig. 7), as plain functions over
// the document, so the studio, scripts and tests share them. A selection is an ordered list of
// shape ids without repeats. None of these changes the document, and none is undoable (a
// selection is view state); the studio counts each click as a selection-op (OperationLog).

#include "model/document.h"

#include <vector>

namespace fenestra {

using Selection = std::vector<NodeId>;

/// (a) Single select: clicking `clicked` (the deepest shape under the cursor) selects it; clicking
/// again inside the single selected shape selects its parent, and so on up to the root, after which
/// the next click starts again at `clicked`.
Selection singleSelect(const Document& doc, const Selection& current, NodeId clicked);

/// (b) Multi select: toggles `clicked` — or, when an ancestor of it is selected, that ancestor —
/// in the selection.
Selection toggleSelect(const Document& doc, const Selection& current, NodeId clicked);

/// (c) Cluster-id select. `level` 0: the siblings of `clicked` (itself included) with its cluster
/// id; level L: every shape at the same depth under the ancestor L+1 levels up with that id
/// ("cousins"); once that ancestor would be above the root: all shapes of the document with the
/// id. A shape without cluster id uses its nearest ancestor that has one. Throws
/// InvalidArgumentError if neither it nor an ancestor came from an automatic split.
Selection clusterSelect(const Document& doc, NodeId clicked, int level);
/// The level at which clusterSelect already returns every shape with the id (further clicks
/// change nothing).
int clusterSelectMaxLevel(const Document& doc, NodeId clicked);

/// (d) Sync select: `clicked` and its corresponding shape in every other member of `syncGroup`.
/// Throws InvalidArgumentError if `clicked` lies in no member of the sync-group.
Selection syncSelect(const Document& doc, GroupId syncGroup, NodeId clicked);

/// (e) Selection ∪ group members, and selection \ group members.
Selection addGroupToSelection(const Document& doc, const Selection& current, GroupId group);
Selection subtractGroupFromSelection(const Document& doc, const Selection& current, GroupId group);

/// Drops ids that no longer exist (after an undo, say).
Selection pruneSelection(const Document& doc, const Selection& current);

}  // namespace fenestra
