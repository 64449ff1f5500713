#pragma once
// Ear clipping of a polygon with holes in 2-D, for sculpting (box caps, merged coplanar regions, the
// preview's wall with its element holes). Own code: algo does not use io's polygon_holes.cpp.

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace fenestra::sculpt {

/// Triangulates rings[0] (the outline) minus rings[1..] (holes, inside the outline, disjoint). Any
/// ring orientation is accepted. Triangles are counter-clockwise and index the rings' vertices
/// concatenated in order (ring 0 first). Holes are joined to the outline by bridges (Eberly's
/// visible-vertex rule), then ears are clipped with a uniform grid for the point-in-ear tests, so
/// hundreds of holes take milliseconds. Returns false (and leaves `out` unspecified) when the rings
/// are degenerate or no ear can be found (self-intersecting input). Where only collinear vertices are
/// left, `allowDegenerate` emits zero-area triangles (so every vertex stays on its edges: no
/// T-junctions); without it the call fails instead.
bool triangulatePolygon(const std::vector<std::vector<glm::dvec2>>& rings, std::vector<std::array<std::uint32_t, 3>>& out,
                        bool allowDegenerate = true);

/// 2-D coordinates of planar 3-D points in a frame of the plane with normal `n` (so that a polygon
/// counter-clockwise about n stays counter-clockwise).
std::vector<glm::dvec2> projectToPlane(const std::vector<glm::dvec3>& points, const glm::dvec3& n);

}  // namespace fenestra::sculpt
