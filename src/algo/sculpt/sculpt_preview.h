#pragma once
// A fast, approximate mesh of a sculpted façade for the live depth slider (no CGAL, no booleans).
//
// What it shows: the coarse model with, on every coarse face that carries elements, the first-code
// boxes' bases cut out as holes (the face re-triangulated around them), plus the other faces of every
// box: a difference box as the walls and back of a recess (faces turned to look into the box), a union
// box as a protrusion (its outer faces). The start cap of a box is left out (it is the opening, or it
// lies on the face the box grows from).
// What differs from sculpt(): it is not closed (the recess walls do not share vertices with the
// wall's holes); later codes are drawn as their boxes, so a hollow cut into a protrusion (the
// balcony's '-d') is hidden under the protrusion's own top face, and a union after a difference is a
// box drawn inside the recess; boxes are not clipped against each other or the model; faces whose
// holes touch or overlap each other (the triangulation fails) keep the whole face and the boxes are
// drawn over it.
//
// Coordinates as sculpt.h (the coarse mesh's; the preview keeps its origin).

#include "algo/sculpt/sculpt_boxes.h"
#include "model/mesh.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace fenestra::sculpt {

class SculptPreview {
public:
    /// Builds the preview. Throws InvalidArgumentError as buildSculptBoxes, or for an empty coarse mesh.
    SculptPreview(Mesh coarse, std::vector<PlacedElement> elements);

    const Mesh& mesh() const { return m_mesh; }
    const std::vector<PlacedElement>& elements() const { return m_elements; }

    /// Changes one element's depth scale and rewrites only that element's box vertices (the wall
    /// triangulation does not depend on depth). Throws InvalidArgumentError (index out of range, or
    /// as buildSculptBoxes) and then leaves the preview unchanged.
    void setDepthScale(std::size_t element, double depthScale);
    /// The same for every element (one slider for the façade).
    void setDepthScale(double depthScale);

private:
    void writeBoxes(std::size_t element, const std::vector<SculptBox>& boxes);

    Mesh m_mesh;
    std::vector<PlacedElement> m_elements;
    std::vector<std::uint32_t> m_firstVertex;  // per element: its box vertices start here
    std::vector<std::uint32_t> m_vertexCount;
};

}  // namespace fenestra::sculpt
