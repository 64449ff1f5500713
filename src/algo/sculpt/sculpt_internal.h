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

/// Face provenance: every input triangle (coarse or box) carries a *source* id, an index into the
/// source table sculpt.cpp builds (coarse faces first, then the faces of every box); the booleans
/// hand each output triangle the source of the input triangle it is a piece of. kNoSource: unknown.
inline constexpr std::uint32_t kNoSource = 0xffffffffu;

struct TriSoup {
    std::vector<glm::dvec3> points;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<std::uint32_t> source;  // per triangle; empty when the path does not track sources
};

/// One boolean operation: `mesh` (closed, outward, triangles; the union of pairwise disjoint
/// prisms) is unioned with or subtracted from the model. `source[t]` is the source of triangle t.
struct Operand {
    SculptOp op = SculptOp::Difference;
    Mesh mesh;
    std::vector<std::uint32_t> source;
    std::size_t stage = 0;
};

struct BooleanTimes {
    double convert = 0.0, boolean = 0.0, output = 0.0;  // milliseconds
};

/// The fast path. `coarse` is a triangle mesh, `coarseSource[t]` the source of its triangle t.
/// Returns false with `why` set when corefinement refuses (input not a closed, self-intersection-free
/// 2-manifold bounding a volume, a boolean returning false or throwing). `out.source` is filled
/// through corefinement's visitor (a face split keeps its face's source, a face copied from an
/// operand keeps the operand face's). `exactConstructions`: Epeck instead of Epick (intersection
/// points exact until the final rounding).
bool corefineAll(const Mesh& coarse, const std::vector<std::uint32_t>& coarseSource, const std::vector<Operand>& operands, TriSoup& out,
                 std::string& why, BooleanTimes& times, bool exactConstructions);

/// The exact path (Nef_polyhedron_3 over Epeck). The coarse mesh may consist of several closed,
/// possibly overlapping components. Nef polyhedra carry no face data: `out.source` stays empty and
/// sculpt.cpp attributes the output faces geometrically (attributeSources). Throws
/// InvalidArgumentError when it cannot be used: a component of the coarse mesh that is not closed or
/// that intersects itself (Nef_polyhedron_3 would crash or loop on it).
TriSoup nefAll(const Mesh& coarse, const std::vector<Operand>& operands, BooleanTimes& times);

/// Pairs of intersecting non-adjacent triangles of `triangles` (CGAL's self_intersections).
std::size_t countSelfIntersections(const TriSoup& soup);

}  // namespace fenestra::sculpt::detail
