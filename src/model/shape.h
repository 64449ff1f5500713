#pragma once
// A shape of the guillotine shape tree (Musialski et al. 2012, Section 4): an axis-aligned
// rectangle in façade units (pixels, origin top-left, y down — see geometry.h), its attributes,
// its cluster id from an automatic split, and at leaves a set of polygons (Section 4.4).

#include "model/geometry.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fenestra {

using NodeId = std::uint64_t;
using GroupId = std::uint64_t;
constexpr NodeId kNoNode = 0;
constexpr GroupId kNoGroup = 0;
constexpr int kNoCluster = -1;

/// Semantic class of a shape, for label maps and materials. "Unset" means "inherit from the parent".
enum class SemanticClass : std::uint8_t { Unset, Wall, Window, Door, Balcony, Roof, Shop, Cornice, Sill, Ornament, Glass, Frame };

const char* toString(SemanticClass c);
/// Throws InvalidArgumentError naming the unknown class.
SemanticClass semanticClassFromString(const std::string& name);
/// Index used in label maps (0 = unset/background); stable across versions.
inline int labelIndex(SemanticClass c) { return static_cast<int>(c); }

/// A coded planar mesh of the document's template library (template_library.h) placed on a shape
/// (Peethambaran & Wang 2017, Section 4.3.2: the template assigned to a cell of the façade grid).
/// NOT inherited: it places one element relative to the shape that carries it.
struct TemplateAssignment {
    std::string name;  // a TemplateLibrary entry
    /// Where the template's origin (template (0, 0), the lower-left corner of its drawing) lies,
    /// in façade units (pixels, x right, y DOWN) from the shape's top-left corner. So a template
    /// w × h metres filling a tile exactly has offset (0, tile height in pixels).
    Vec2 offset{0.0, 0.0};
    /// Depth scale of this placement (the live "weight" slider): every code's depth is multiplied
    /// by weight × the library entry's weight; offsets are not. Finite and > 0.
    double weight = 1.0;
    /// Fscore of the fitting that placed it (Eq. 5); absent for a manual assignment.
    std::optional<double> score;
    friend bool operator==(const TemplateAssignment&, const TemplateAssignment&) = default;
};

/// Attributes of a shape. Unset optional fields inherit from the nearest ancestor that sets them
/// (see ShapeTree::effective*), so a depth given to a floor applies to all its windows.
struct Attributes {
    /// Offset along the façade normal, in façade units, positive towards the viewer
    /// (a balcony protrudes, a window recess is negative).
    std::optional<double> depth;
    std::optional<int> material;
    std::optional<Color> color;
    SemanticClass semantic = SemanticClass::Unset;
    std::map<std::string, std::string> extra;  // free key/values
    std::optional<TemplateAssignment> templateAssignment;  // not inherited (see above)
    friend bool operator==(const Attributes&, const Attributes&) = default;
};

/// A polygon in shape-relative coordinates: (0,0) the shape's top-left corner, (1,1) its
/// bottom-right, so the same polygon fits every member of a sync-group.
struct Polygon {
    std::vector<Vec2> points;
    friend bool operator==(const Polygon&, const Polygon&) = default;
};

struct Shape {
    NodeId id = kNoNode;
    NodeId parent = kNoNode;
    Rect rect;
    /// Direction of the split that produced `children` (meaningless for a leaf).
    SplitDirection splitDirection = SplitDirection::Horizontal;
    /// Children in order along the split axis: top to bottom, or left to right.
    std::vector<NodeId> children;
    /// Cluster of the automatic split that created this shape; unique per (auto-split, label), so
    /// equal ids mean "same kind of segment" document-wide. kNoCluster for manual splits.
    int clusterId = kNoCluster;
    Attributes attributes;
    std::vector<Polygon> polygons;  // leaves only
    /// Bumped on every change of this shape, for caches keyed by (id, version).
    std::uint64_t version = 0;

    bool isLeaf() const { return children.empty(); }
};

}  // namespace fenestra
