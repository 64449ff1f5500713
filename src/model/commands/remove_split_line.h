#pragma once
// Removes split line `index` of a shape: its children `index` and `index+1` merge into one
// (Musialski et al. 2012, Section 4.2, "Removing Splits").
//
// What happens to the subtrees: the merged shape keeps the id, attributes, cluster id, group
// memberships and polygons of the first (top/left) child and becomes a leaf; both children's
// subtrees are removed (the command owns them, undo restores them). Removing the only split line
// of a shape removes both children and makes the shape a leaf again — a shape never has exactly one
// child. Removed shapes leave every group they were in (undo puts them back).

#include "model/command.h"

namespace fenestra {

class RemoveSplitLine : public Command {
public:
    /// execute() throws InvalidArgumentError if the shape has no such split line.
    RemoveSplitLine(NodeId node, int index);

    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Remove split line"; }
    std::size_t memoryBytes() const override;

private:
    struct Membership {
        GroupId group;
        std::size_t index;
        NodeId node;
    };
    NodeId m_node;
    int m_index;
    NodeId m_first = kNoNode;
    Rect m_firstRect;
    SplitDirection m_firstDirection = SplitDirection::Horizontal;
    std::vector<std::vector<Shape>> m_firstChildren;
    std::vector<Shape> m_second;
    std::vector<Shape> m_collapsed;  // the merged child itself, when the last line was removed
    std::vector<Membership> m_memberships;
};

}  // namespace fenestra
