#pragma once
// Boolean sculpting of a coarse model with the boxes of placed coded planar meshes (Peethambaran &
// Wang 2017, Section 4.4, Algorithm 1), and the mesh checks every sculpted result must pass.
//
// Two exact-predicate paths, both in the coarse mesh's coordinates (the result keeps its origin):
//  * fast: CGAL Polygon_mesh_processing corefinement on Epeck (exact constructions, the result
//    rounded to double once; Epick, which rounds every stage, via exactConstructions = false).
//    The boxes are applied in STAGES: stage k = the k-th codes of all faces of all elements;
//    within a stage the difference boxes form one operand and the union boxes another (a stage's
//    boxes that touch each other are split over several operands, since one operand must be a
//    2-manifold without self-contact). This equals Algorithm 1's sequential order because
//    (a) the order of the codes of one face is kept (code k in stage k), and (b) two regularised
//    booleans with boxes X, Y commute when X and Y have the same op, or when their interiors are
//    disjoint. Boxes of different faces with different ops whose interiors may meet (a conservative
//    separating-axis test) break (b): then the corefinement runs one box at a time in Algorithm 1
//    order (stats.path says so). docs/sculpting.md has the details.
//  * exact: Nef_polyhedron_3 over Epeck, as in the paper, with the same stages. Used when the fast
//    path refuses: the coarse mesh is not a closed, self-intersection-free 2-manifold (the Nef path
//    unions its closed components, so overlapping blocks work), corefinement returns false or throws,
//    or its output fails checkMesh. stats.fallbackReason records why.
//
// Margin: each box's start cap is moved back by `margin` along −axis (the depth grows by as much), so
// that no cutter cap is coplanar-but-rounded with the face it starts on (a window recess would keep
// a 1e-16 m skin). Behind a start cap lies what the previous step left: empty space in front of a
// wall for '-$', solid for '+#', the void of the previous difference box, the solid of the previous
// union box — so the extension does not change the result as long as nothing else lies within
// `margin` of the cap. No margin for a first code '-#' or '+$' (the wall's solid or the open air
// lies behind it), nor for a later code with offset 0: its start cap is the previous box's face with
// the same coordinates, exactly coplanar, which both paths handle exactly.
//
// Errors: InvalidArgumentError for an empty or non-finite coarse mesh, boxes with zero/non-finite
// depth or degenerate bases, or when both paths fail (the message says why each failed).

#include "algo/sculpt/sculpt_boxes.h"
#include "model/mesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace fenestra::sculpt {

struct SculptOptions {
    enum class Path { Auto, Corefinement, Nef };
    Path path = Path::Auto;       // Auto: corefinement, Nef on refusal; Corefinement: throw on refusal
    double margin = 1e-4;         // metres, see above
    bool checkOutput = true;      // checkMesh on the output: the fast path falls back when it fails, the exact
                                  // path keeps its result and says so in stats.note
    bool mergeCoplanar = true;    // merge coplanar triangles into polygon faces (mergeCoplanarTriangles)
    bool staged = true;           // false: one boolean per box in Algorithm 1 order (the paper's way)
    bool exactConstructions = true;  // fast path on Epeck: intersection points exact, rounded once at the end
};

struct SculptStats {
    std::string path;             // "corefinement (staged)", "nef (staged)", "corefinement (sequential: why)", …
    std::string fallbackReason;   // why the fast path was not used; empty when it was
    std::string note;             // the coplanar merge was dropped, the exact output failed checkMesh, …
    std::size_t boxCount = 0;
    std::size_t stageCount = 0;   // codes per face, maximum over faces
    std::size_t operandCount = 0; // boolean operations performed
    double msPlan = 0.0;          // staging and overlap tests
    double msConvert = 0.0;       // building the CGAL operands (and Nef polyhedra)
    double msBoolean = 0.0;       // the boolean operations
    double msCheck = 0.0;         // checkMesh of the output
    double msOutput = 0.0;        // conversion back to Mesh and coplanar merge
    double msTotal = 0.0;
};

struct SculptResult {
    Mesh mesh;
    SculptStats stats;
};

/// Sculpts `coarse` with `boxes` (in Algorithm 1 order, as buildSculptBoxes returns them). No boxes:
/// the coarse mesh (triangulated and merged like any result). Throws as described above.
SculptResult sculpt(const Mesh& coarse, const std::vector<SculptBox>& boxes, const SculptOptions& options = {});

/// buildSculptBoxes(elements), then sculpt. Throws as buildSculptBoxes and as above.
SculptResult sculpt(const Mesh& coarse, const std::vector<PlacedElement>& elements, const SculptOptions& options = {});

struct MeshCheck {
    std::size_t vertices = 0, faces = 0, triangles = 0;  // triangles after fan triangulation
    std::size_t boundaryEdges = 0;      // edges with one face: the mesh is not closed
    std::size_t nonManifoldEdges = 0;   // edges with more than two faces
    std::size_t nonManifoldVertices = 0;// vertices whose faces do not form one fan
    std::size_t misorientedEdges = 0;   // edges traversed twice in the same direction
    std::size_t degenerateFaces = 0;    // faces with repeated vertices or (near) zero area
    std::size_t selfIntersections = 0;  // pairs of intersecting non-adjacent triangles (CGAL)
    double volume = 0.0;                // signed, m³ (divergence theorem; > 0 for outward faces)
    bool closed() const { return boundaryEdges == 0; }
    bool manifold() const { return nonManifoldEdges == 0 && nonManifoldVertices == 0; }
    bool oriented() const { return misorientedEdges == 0; }
    bool ok() const { return closed() && manifold() && oriented() && degenerateFaces == 0 && selfIntersections == 0 && volume > 0.0; }
    std::string summary() const;  // one line, e.g. "closed, 2-manifold, oriented, 0 self-intersections, volume 899.5 m3"
};

/// Checks a polygon mesh: closed, 2-manifold, consistently oriented, no degenerate faces, free of
/// self-intersections (skipped, reported as 0, when `selfIntersections` is false: it is the costly
/// part), positive volume. Polygons are ear-clipped for the intersection test. Throws nothing.
MeshCheck checkMesh(const Mesh& mesh, bool selfIntersections = true);

/// Signed volume (m³) of a closed polygon mesh, faces counter-clockwise from outside.
double meshVolume(const Mesh& mesh);

/// Merges edge-connected coplanar triangles/polygons into polygon faces (own code: algo does not use
/// io). A region whose outline is one loop becomes one polygon; a region with holes (a wall with its
/// windows) is re-triangulated from its outline vertices only. Vertices left on straight edges
/// between two regions (corefinement's Steiner points) are removed. Keeps the mesh closed. Throws
/// nothing; regions it cannot handle keep their triangles.
Mesh mergeCoplanarTriangles(const Mesh& mesh, double angleToleranceDeg = 1e-3, double distanceTolerance = 1e-7);

}  // namespace fenestra::sculpt
