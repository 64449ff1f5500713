#pragma once
// Sculpting boxes of Algorithm 1 (Peethambaran & Wang 2017, Sections 4.3.1 and 4.4): every face
// code of a placed coded planar mesh (CPM) becomes a prism — a planar polygon extruded along one of
// the six directions — that is later unioned with or subtracted from the coarse model (sculpt.h).
//
// Coordinates: the boxes are in the coarse mesh's coordinates (Mesh::vertices, i.e. relative to
// Mesh::origin), metres. The wall frame of a placed element must be given in those coordinates too
// (e.g. lidar::MappingResult::rectified and its walls' frames share the scan frame).
//
// Box construction, for each element, each face in order, each code in order (Algorithm 1):
//  * First code of a face (must be along '$' or '#'): the face polygon, mapped onto the wall
//    (p = frame.origin + x·u + y·v with (x, y) = position + q for template point q), shrunk by the
//    code's offset on every side (each edge moved inwards by `offset`, mitred corners), extruded
//    `depth` from the wall plane along −normal ('$', into the building) or +normal ('#').
//  * Every later code acts on a *sculptable face* of the previous box of the same face. Sculptable
//    faces are the faces of the previous box (its two caps and its side quads: the model faces the
//    previous operation created that consist of new vertices only, Fig. 11; we take them from the box
//    itself instead of tracking the model's face lists). The candidates are the faces whose outward
//    normal is parallel to the code's direction D ('$' −n, '#' +n, 'u' +Z, 'd' −Z, 'l' −u, 'r' +u).
//    Of the two opposite candidates the rule of Sec. 4.3.1 picks:
//      - op differs from the previous code's op (a '-' after a '+', or a '+' after a '-'): the
//        ENTERING face, whose outward normal is −D: moving along D from it enters the previous box.
//        (Balcony f2: the '-d' after the '+#' hollows the slab from its TOP face downwards.)
//      - op equals the previous op: the FAR face, whose outward normal is +D: the new box continues
//        beyond the previous one (a deeper recess behind a recess, a protrusion on a protrusion;
//        a '+d' after a '+' works with the bottom face, as the paper says).
//    The previous box's start cap is never a candidate (it is glued to the solid it grew from, or it
//    is the opening of a cut: not a face of the model, so Fig. 11 counts 5 sculptable faces); when
//    the rule's face does not exist for that reason, the opposite one is taken, the only sculptable
//    face along D. Several candidates with the same orientation (a polygon with two horizontal top
//    edges): the one of largest area, the first in face order on a tie. The new box is that face shrunk by the
//    code's offset on every side, extruded `depth` along D starting in the face's plane.
//    Example, balcony f2 = {+(0.5/0)#}{-(0.5/0.05)d}{-(0.1/0)$} on a w × h face at wall height y0:
//      B1 = [0,w] × [y0,y0+h] × depth [0, 0.5] (union);  B2 = top face of B1 shrunk 0.05:
//      [0.05, w−0.05] × [y0+h−0.5, y0+h] × [0.05, 0.45] (difference);  B3 = far face of B2 along '$'
//      (its back, at depth 0.05): [0.05, w−0.05] × [y0+h−0.5, y0+h] × [−0.05, 0.05] (difference).
//  * depthScale multiplies every depth (the live depth slider); offsets are not scaled.
//
// Errors (InvalidArgumentError, the message names the element, face and code): invalid template
// (validate() of coded_mesh.h), non-finite or non-positive depth·depthScale, a degenerate frame
// (u, v, normal not orthonormal), a template outside the wall rectangle [0, width] × [0, height] by
// more than 1 mm (checked only when the frame's width and height are > 0), an offset that collapses
// the face, a later code with no sculptable face along its direction.

#include "algo/lidar/wall_mapping.h"
#include "model/coded_mesh.h"
#include "model/mesh.h"

#include <glm/glm.hpp>

#include <vector>

namespace fenestra::sculpt {

/// What the back face of an element's openings is (the far cap of a hole face's first '-$' box,
/// sculpt.h "Face semantics"). Auto: Door when the element's hole bounds (CodedPlanarMesh::holeBounds)
/// start within kDoorSill of the wall's bottom edge (wall y = 0), Window otherwise.
enum class OpeningKind { Auto, Window, Door };
inline constexpr double kDoorSill = 0.2;  // metres

/// One template placed on a wall.
struct PlacedElement {
    CodedPlanarMesh cpm;          // the template, template metres (coded_mesh.h)
    lidar::WallFrame2D frame;     // the wall, in the coarse mesh's coordinates
    glm::dvec2 position{0.0};     // wall metres: template point q lands at wall point position + q
    double depthScale = 1.0;      // > 0, multiplies every code's depth
    OpeningKind opening = OpeningKind::Auto;
};

/// `element.opening` resolved: Window or Door (never Auto), by the rule above.
OpeningKind openingKind(const PlacedElement& element);

/// A prism: `base` (planar, >= 3 vertices, counter-clockwise seen from the side `extrusion` points
/// to) and base + extrusion. |extrusion| is the code's depth, its direction the code's direction.
struct SculptBox {
    std::vector<glm::dvec3> base;
    glm::dvec3 extrusion{0.0};
    SculptOp op = SculptOp::Difference;
    SculptDirection direction = SculptDirection::Into;
    int element = -1;  // index into the element list
    int face = -1;     // face index in the element's template
    int code = -1;     // code index in that face's codes (0 = first)
    double offset = 0.0;  // the code's offset (metres); with 0 a later box starts exactly on a previous face
    OpeningKind opening = OpeningKind::Window;  // the element's openingKind (what a hole box's back is)

    /// The first code of a hole face (a '-' along '$', coded_mesh.h): its far cap is an opening's
    /// back (Window/Door), its side quads the reveals.
    bool isOpening() const { return code == 0 && op == SculptOp::Difference && direction == SculptDirection::Into; }

    double depth() const { return glm::length(extrusion); }
    double volume() const;  // |base area| × depth
};

/// A face of a prism: polygon counter-clockwise seen from outside, unit outward normal.
struct PrismFace {
    std::vector<glm::dvec3> polygon;
    glm::dvec3 normal{0.0};
    double area = 0.0;
};

/// The faces of `box`: [0] the base cap (normal −axis), [1] the far cap (+axis), then one side quad
/// per base edge (base[i], base[i+1], base[i+1] + e, base[i] + e).
std::vector<PrismFace> prismFaces(const SculptBox& box);

/// World direction of a code on `frame`: '$' −normal, '#' +normal, 'u' +v, 'd' −v, 'l' −u, 'r' +u.
glm::dvec3 directionVector(SculptDirection direction, const lidar::WallFrame2D& frame);

/// The boxes of one element in Algorithm 1 order (face by face, code by code); `elementIndex` is
/// stored in SculptBox::element. Throws InvalidArgumentError as described above.
std::vector<SculptBox> buildSculptBoxes(const PlacedElement& element, int elementIndex = 0);

/// The boxes of all elements, element by element (Algorithm 1 order). Throws as above.
std::vector<SculptBox> buildSculptBoxes(const std::vector<PlacedElement>& elements);

/// `polygon` (planar, counter-clockwise about `normal`) with every edge moved inwards by `offset`
/// (mitred corners). Throws InvalidArgumentError when the result collapses or turns inside out.
std::vector<glm::dvec3> shrinkPolygon(const std::vector<glm::dvec3>& polygon, const glm::dvec3& normal, double offset);

/// The closed prism as a Mesh (polygon faces, outward; origin 0, same coordinates as the box), the
/// base moved back by `margin` along −axis and the depth grown by it (sculpt.h explains why).
Mesh boxMesh(const SculptBox& box, double margin = 0.0);

}  // namespace fenestra::sculpt
