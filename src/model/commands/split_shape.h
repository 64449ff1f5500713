#pragma once
// Splits a leaf along k split lines into k+1 children (Musialski et al. 2012, Section 4).

#include "model/command.h"

namespace fenestra {

class SplitShape : public Command {
public:
    /// `positions`: absolute coordinates along the split axis (y for Horizontal, x for Vertical),
    /// strictly increasing and strictly inside the shape. `clusterIds`: empty, or one per child.
    /// execute() throws InvalidArgumentError if the shape is not a leaf, a position lies outside it
    /// or a child would be empty.
    SplitShape(NodeId node, SplitDirection direction, std::vector<double> positions, std::vector<int> clusterIds = {});

    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override;
    std::size_t memoryBytes() const override;

    const std::vector<NodeId>& childIds() const { return m_children; }

private:
    NodeId m_node;
    SplitDirection m_direction;
    std::vector<double> m_positions;
    std::vector<int> m_clusterIds;
    std::vector<NodeId> m_children;  // allocated on first execute, reused by redo
    SplitDirection m_oldDirection = SplitDirection::Horizontal;
};

/// The smallest extent a shape may have, in façade units; splits and moves that would make a
/// thinner child are refused.
constexpr double kMinShapeExtent = 1e-6;

}  // namespace fenestra
