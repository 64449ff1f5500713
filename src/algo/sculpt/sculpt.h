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
#include <map>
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
    std::size_t facesAttributedGeometrically = 0;  // output triangles whose source was found by geometry (all of them on the Nef path)
    std::size_t facesWithoutSource = 0;            // output triangles no input face contains (labelled by their normal)
};

// ---- face semantics ---------------------------------------------------------------------------
// Every face of a sculpt result is labelled (Mesh::faceLabels, CityGML 2.0 / CityJSON 2.0 semantic
// surface names, the list agreed with the city-model writers):
//   coarse faces keep the coarse mesh's label; an unlabelled coarse face is RoofSurface when its
//   outward normal has n_z >= sin 10°, GroundSurface when n_z <= −sin 10°, WallSurface otherwise;
//   an opening (the first '-$' box of a hole face, SculptBox::isOpening): its back (the box's far cap)
//   is Window or Door (SculptBox::opening), its side faces (the reveals) and start cap WallSurface;
//   every other box (protrusions, balconies, later codes): faces whose outward normal is within 10° of
//   up are OuterFloorSurface, within 10° of down OuterCeilingSurface, the rest WallSurface.
// Which input face an output face is a piece of is tracked through the booleans: corefinement's
// visitor hands a split face's source to its pieces (sculpt_corefine_cgal.cpp); Nef polyhedra carry no
// face data, so the exact path's faces are attributed geometrically (the input triangle whose plane
// the output triangle lies in, within 1e-6 m, and that contains its centroid; on a tie the later box).
// The coplanar merge never merges faces of different labels.
inline constexpr const char* kWallSurface = "WallSurface";
inline constexpr const char* kRoofSurface = "RoofSurface";
inline constexpr const char* kGroundSurface = "GroundSurface";
inline constexpr const char* kWindow = "Window";
inline constexpr const char* kDoor = "Door";
inline constexpr const char* kOuterFloorSurface = "OuterFloorSurface";
inline constexpr const char* kOuterCeilingSurface = "OuterCeilingSurface";

/// Where an output face comes from.
struct FaceOrigin {
    enum class Kind { Coarse, OpeningBack, Reveal, Installation };
    Kind kind = Kind::Coarse;
    int coarseFace = -1;  // Coarse: index into the coarse mesh's faces
    int element = -1;     // otherwise: SculptBox::element (the PlacedElement index)
    int box = -1;         // otherwise: index into the boxes given to sculpt
};

struct SculptResult {
    Mesh mesh;                        // faceLabels always filled (see above)
    std::vector<FaceOrigin> origins;  // one per mesh face
    SculptStats stats;
};

/// What a labelled result holds: elements with a Window / Door back (each counted once however many
/// faces its back has), and per label the total face area in m².
struct SemanticSummary {
    std::size_t windows = 0, doors = 0;
    std::map<std::string, double> area;
};
SemanticSummary summarizeSemantics(const SculptResult& result);

/// Sculpts `coarse` with `boxes` (in Algorithm 1 order, as buildSculptBoxes returns them). No boxes:
/// the coarse mesh (triangulated and merged like any result). Throws as described above.
SculptResult sculpt(const Mesh& coarse, const std::vector<SculptBox>& boxes, const SculptOptions& options = {});

/// buildSculptBoxes(elements), then sculpt. Throws as buildSculptBoxes and as above.
SculptResult sculpt(const Mesh& coarse, const std::vector<PlacedElement>& elements, const SculptOptions& options = {});

/// What checkMesh tests, with val3dity's defaults for an ISO 19107 solid.
struct MeshCheckOptions {
    bool selfIntersections = true;    // the costly part; false: reported as 0
    double planarityTolerance = 0.01; // metres: every vertex of a face within this of the face's plane (val3dity planarity_d2p_tol)
    double snapTolerance = 0.001;     // metres: distinct vertices closer than this are duplicates (val3dity snap_tol)
};

struct MeshCheck {
    std::size_t vertices = 0, faces = 0, triangles = 0;  // triangles after fan triangulation
    std::size_t boundaryEdges = 0;      // edges with one face: the mesh is not closed
    std::size_t nonManifoldEdges = 0;   // edges with more than two faces
    std::size_t nonManifoldVertices = 0;// vertices whose faces do not form one fan
    std::size_t misorientedEdges = 0;   // edges traversed twice in the same direction
    std::size_t degenerateFaces = 0;    // faces with repeated vertices or (near) zero area
    std::size_t selfIntersections = 0;  // pairs of intersecting non-adjacent triangles (CGAL)
    std::size_t nonPlanarFaces = 0;     // faces with a vertex farther than planarityTolerance from their plane
    double maxPlaneDistance = 0.0;      // metres, the largest vertex-to-face-plane distance
    std::size_t duplicateVertices = 0;  // pairs of distinct vertices closer than snapTolerance
    double volume = 0.0;                // signed, m³ (divergence theorem; > 0 for outward faces)
    bool closed() const { return boundaryEdges == 0; }
    bool manifold() const { return nonManifoldEdges == 0 && nonManifoldVertices == 0; }
    bool oriented() const { return misorientedEdges == 0; }
    bool outward() const { return volume > 0.0; }
    bool planar() const { return nonPlanarFaces == 0; }
    /// A closed, 2-manifold, consistently oriented, self-intersection-free surface bounding a positive
    /// volume, without degenerate faces: what a boolean result must be (the fast path falls back otherwise).
    bool solid() const { return closed() && manifold() && oriented() && degenerateFaces == 0 && selfIntersections == 0 && outward(); }
    /// solid(), planar faces, no duplicate vertices: an ISO 19107 solid as val3dity checks it.
    bool ok() const { return solid() && planar() && duplicateVertices == 0; }
    std::string summary() const;  // one line, e.g. "8 vertices, 6 faces: closed, 2-manifold, oriented, …, volume 900 m3"
};

/// Checks a polygon mesh as val3dity checks an ISO 19107 solid: closed (every edge has two faces),
/// 2-manifold (edges and vertices), consistently oriented, outward (positive volume), no degenerate
/// faces, free of self-intersections (polygons ear-clipped, CGAL), every face planar within
/// planarityTolerance (distance of each vertex to the plane through the face's centroid with its
/// Newell normal), no two distinct vertices within snapTolerance. Throws nothing.
MeshCheck checkMesh(const Mesh& mesh, const MeshCheckOptions& options);
MeshCheck checkMesh(const Mesh& mesh, bool selfIntersections = true);

/// Signed volume (m³) of a closed polygon mesh, faces counter-clockwise from outside.
double meshVolume(const Mesh& mesh);

/// Merges edge-connected coplanar triangles/polygons into polygon faces (own code: algo does not use
/// io). A region whose outline is one loop becomes one polygon; a region with holes (a wall with its
/// windows) is re-triangulated from its outline vertices only. Vertices left on straight edges
/// between two regions (corefinement's Steiner points) are removed. Keeps the mesh closed. Faces
/// with different faceLabels are never merged; the output carries the labels (when the input has
/// one per face). `sourceFace`, when given, receives per output face one input face it was made of.
/// Throws nothing; regions it cannot handle keep their triangles.
Mesh mergeCoplanarTriangles(const Mesh& mesh, double angleToleranceDeg = 1e-3, double distanceTolerance = 1e-7,
                            std::vector<std::size_t>* sourceFace = nullptr);

}  // namespace fenestra::sculpt
