#pragma once
// Polygons at the leaves of the shape tree (Musialski et al. 2012, Section 4.4), in
// shape-relative coordinates (see Polygon in shape.h).

#include "model/command.h"

namespace fenestra {

/// Adds a polygon to a leaf. execute() throws InvalidArgumentError if the shape is not a leaf or
/// the polygon has fewer than 3 points or points outside [0,1]².
class AddPolygon : public Command {
public:
    AddPolygon(NodeId node, Polygon polygon) : m_node(node), m_polygon(std::move(polygon)) {}
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Add polygon"; }

private:
    NodeId m_node;
    Polygon m_polygon;
};

/// Replaces polygon `index` of a leaf (vertex edits). Same checks as AddPolygon.
class SetPolygon : public Command {
public:
    SetPolygon(NodeId node, int index, Polygon polygon) : m_node(node), m_index(index), m_new(std::move(polygon)) {}
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Edit polygon"; }

private:
    NodeId m_node;
    int m_index;
    Polygon m_new;
    Polygon m_old;
};

class RemovePolygon : public Command {
public:
    RemovePolygon(NodeId node, int index) : m_node(node), m_index(index) {}
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Remove polygon"; }

private:
    NodeId m_node;
    int m_index;
    Polygon m_old;
};

/// Throws InvalidArgumentError describing the first problem of `p` as a leaf polygon.
void validatePolygon(const Polygon& p);

}  // namespace fenestra
