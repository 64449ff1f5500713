#pragma once
// Moves split line `index` of a shape (between children index and index+1) to a new absolute
// position. The subtrees of both children are rescaled along the split axis, so their inner
// split lines keep their relative positions (the same rule as synchronized splits).

#include "model/command.h"

#include <utility>

namespace fenestra {

class MoveSplitLine : public Command {
public:
    /// execute() throws InvalidArgumentError if the shape has no such line or the new position
    /// would make one of the two children empty.
    MoveSplitLine(NodeId node, int index, double position);

    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Move split line"; }
    std::size_t memoryBytes() const override { return sizeof(*this) + m_oldRects.capacity() * sizeof(m_oldRects[0]); }

private:
    NodeId m_node;
    int m_index;
    double m_position;
    std::vector<std::pair<NodeId, Rect>> m_oldRects;
};

}  // namespace fenestra
