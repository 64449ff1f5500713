#pragma once
// Replaces the whole children subtree of one shape by a new split layout, as ONE command that owns
// the old subtree (re-running an automatic split with other parameters, e.g. a LiDAR wall's
// floors and tiles after h, w or alpha changed).

#include "model/command.h"

#include <map>
#include <string>
#include <vector>

namespace fenestra {

/// A nested split: `positions` are absolute (y for Horizontal, x for Vertical, façade units),
/// strictly increasing and strictly inside the shape; `children` is empty (all children stay
/// leaves) or one layout per child. `extra` is merged into the created child's attribute key/values
/// (ignored on the top level, which describes the target shape itself).
struct SplitLayout {
    SplitDirection direction = SplitDirection::Horizontal;
    std::vector<double> positions;
    std::vector<SplitLayout> children;
    std::map<std::string, std::string> extra;
};

class ReplaceChildren : public Command {
public:
    /// execute() throws InvalidArgumentError (unknown shape, a position outside its shape or not
    /// increasing, a children list of the wrong size) and InvalidStateError (a group or sync-group
    /// has a member in the subtree that would be replaced: delete or release it first), leaving the
    /// document unchanged. An empty top-level `positions` makes the shape a leaf.
    ReplaceChildren(NodeId node, SplitLayout layout, std::string label = "Replace split");
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return m_label; }
    std::size_t memoryBytes() const override;

private:
    NodeId m_node;
    SplitLayout m_layout;
    std::string m_label;
    std::vector<std::vector<Shape>> m_old;  // the removed child subtrees, in child order
    SplitDirection m_oldDirection = SplitDirection::Horizontal;
    std::vector<NodeId> m_ids;  // allocated on first execute (pre-order of the new shapes), reused by redo
    std::vector<NodeId> m_newChildren;
};

}  // namespace fenestra
