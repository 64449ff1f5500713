#pragma once
// Shared between sculpt.cpp and the two CGAL translation units (sculpt_corefine_cgal.cpp,
// sculpt_nef_cgal.cpp). Our own types only, so that only those two files pay CGAL's compile time.

#include "model/coded_mesh.h"
#include "model/mesh.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fenestra::sculpt::detail {

struct TriSoup {
    std::vector<glm::dvec3> points;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// One boolean operation: `mesh` (closed, outward, polygon faces; the union of pairwise disjoint
/// prisms) is unioned with or subtracted from the model.
struct Operand {
    SculptOp op = SculptOp::Difference;
    Mesh mesh;
    std::size_t stage = 0;
};

struct BooleanTimes {
    double convert = 0.0, boolean = 0.0, output = 0.0;  // milliseconds
};

/// The fast path. Returns false with `why` set when corefinement refuses (input not a closed,
/// self-intersection-free 2-manifold bounding a volume, a boolean returning false or throwing).
/// `exactConstructions`: Epeck instead of Epick (intersection points exact until the final rounding).
bool corefineAll(const Mesh& coarse, const std::vector<Operand>& operands, TriSoup& out, std::string& why, BooleanTimes& times,
                 bool exactConstructions);

/// The exact path (Nef_polyhedron_3 over Epeck). The coarse mesh may consist of several closed,
/// possibly overlapping components. Throws InvalidArgumentError when it cannot be used.
TriSoup nefAll(const Mesh& coarse, const std::vector<Operand>& operands, BooleanTimes& times);

/// Pairs of intersecting non-adjacent triangles of `triangles` (CGAL's self_intersections).
std::size_t countSelfIntersections(const TriSoup& soup);

}  // namespace fenestra::sculpt::detail
