#pragma once
// Boundary points of a 2-D point set by alpha shapes (Edelkamer, Kirkpatrick & Seidel 1983), as the
// façade splitting of Peethambaran & Wang 2017 (Section 4.2) uses them to find hole (window) outlines.
// alpha_shape_cgal.cpp reads the regularized alpha shape off CGAL's Delaunay triangulation with the
// classification of CGAL's Alpha_shape_2 (same points out, without its alpha-spectrum maps); no CGAL
// type appears here.

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace fenestra::lidar {

/// Indices of the points that are vertices of a REGULAR edge of the regularized alpha shape with
/// radius `alpha` (metres; CGAL's alpha is its square). Duplicate points count once. `alpha` > 0,
/// otherwise InvalidArgumentError. Fewer than 3 points: all of them.
std::vector<std::uint32_t> alphaShapeBoundary(const std::vector<glm::dvec2>& points, double alpha);

}  // namespace fenestra::lidar
