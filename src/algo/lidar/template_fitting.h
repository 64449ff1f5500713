#pragma once
// Template fitting (Peethambaran & Wang 2017, Section 4.3.2, Eq. 5–7): assigns coded planar meshes
// (model/coded_mesh.h) to the boundary clusters of the façade grid FG (facade_split.h).
//
// Per opening of a floor (one per tile that holds a boundary cluster C_ij) and per template T_m:
//   Fscore(C, T) = λ·AE(B(C), B(T)) − (1 − λ)·EF(T, C)                                    (Eq. 5)
//   AE = Area(B(T) Δ B(C)) / Area(B(T))   (symmetric difference of the two boxes)       (Eq. 6)
//   EF = Σ over (edge e of T, point p of C) with d(e, p) < µ of 1 − d(e, p)/µ             (Eq. 7)
// B(T) and the edges e are those of the template's HOLE faces only (CodedPlanarMesh::holeBounds,
// isHoleFace). T is first translated so the centroid of B(T) sits on the centroid of B(C), then moved
// over a square search box (side `searchBox`, step `searchStep`) around it; the lowest score wins
// per template. The paper then assigns each cell the template with its lowest score
// (TemplateChoice::PerCell); the default chooses one template per group of equal cells, the one with the
// lowest sum of the cells' scores (FittingParams::choice, docs/template_fitting.md "Joint choice").
//
// Units: metres in the wall frame (x along the wall, y up; facade_split.h). A placement's (x, y) is
// where the template's origin goes: wall point = (x, y) + template point.
//
// Deviation, measurable: EF is an unnormalised sum in the paper, so λ's meaning depends on the
// point density. EdgeFitNorm selects the paper's sum or a normalised variant; docs/template_fitting.md
// compares them.

#include "algo/lidar/facade_split.h"
#include "model/coded_mesh.h"

#include <glm/glm.hpp>

#include <vector>

namespace fenestra::lidar {

enum class EdgeFitNorm {
    Paper,      // Eq. 7 as written: the sum
    PerPoint,   // the sum divided by |C| (each point contributes at most ~1 per edge it is near)
    Perimeter,  // the sum divided by (hole perimeter / point spacing), the expected count of edge points
};
const char* toString(EdgeFitNorm n);

/// How the template of a cell is chosen from the per-template best scores.
enum class TemplateChoice {
    PerCell,       // the paper: each cell takes its own lowest Fscore
    ColumnGroups,  // joint: cells of one column with similar cluster boxes form a group (see below)
    SizeGroups,    // joint: cells anywhere on the wall with similar cluster boxes form a group
};
const char* toString(TemplateChoice c);

struct FittingParams {
    double lambda = 0.5;       // λ of Eq. 5, in [0, 1]
    double mu = 0.1;           // µ of Eq. 7, metres
    double searchBox = 0.1;    // side of the square search box around the centroid, metres (paper: 0.1)
    double searchStep = 0.01;  // step inside it, metres: (searchBox/searchStep + 1)² positions
    EdgeFitNorm edgeFit = EdgeFitNorm::PerPoint;
    /// C_ij = the boundary points of the tile that lie within the opening's box grown by this margin
    /// (metres).
    double clusterMargin = 0.15;
    /// B(C_ij): the box between the q and 1 − q quantiles of the cluster's x and y (each edge of a
    /// rectangular hole holds 15–35 % of its boundary points, so q = 0.1 stays on the edges while
    /// ignoring up to 10 % noise points spilled into or around the hole). 0: facade_split's opening
    /// box (its 2 % / 98 % percentiles over the whole tile).
    double boxQuantile = 0.1;
    /// Boundary points are WALL points next to the hole: they lie outside its true edge by between 0
    /// and one point spacing, half a spacing on average, and so does the cluster's box. Template
    /// outline and hole box are compared grown outward by this much (metres; each edge moved along
    /// its outward normal). < 0: half the grid's point spacing (FacadeGrid::spacing); 0: as the
    /// paper (which then prefers the ×1.1 variant of a 1.2 m window on a 5 cm scan,
    /// docs/template_fitting.md). Placements are always of the template itself.
    double boundaryOffset = -1.0;
    /// Joint choice (deviation, docs/template_fitting.md "Joint choice"): façades repeat their
    /// elements, so per-cell noise is averaged out by choosing ONE template per group of equal cells:
    /// the template m minimising Σ over the group's cells of that cell's best Fscore of m (each cell
    /// keeps its own best offset for m). Two fitted (non-replicated) cells are linked when their
    /// cluster boxes B(C) differ by at most `groupSizeTolerance` metres in width and in height and,
    /// for ColumnGroups, their centres by at most `groupColumnTolerance` metres in x; groups are the
    /// connected components (single linkage). Replicated openings still copy the confident floor.
    TemplateChoice choice = TemplateChoice::SizeGroups;
    double groupSizeTolerance = 0.2;   // metres; the 3 window types of the tests differ by >= 0.6 m
    double groupColumnTolerance = 0.3; // metres
    /// A fitted (non-replicated) cell whose chosen template's AE (Eq. 6) exceeds this gets no placement:
    /// no template explains its cluster (issue 11: a tree trunk's shadow in a blank ground floor took
    /// the smallest template). True windows fit at AE 0.02–0.2 (docs/template_fitting.md). −1 = off.
    double maxAlignmentError = 0.5;
};

/// One assigned template.
struct TemplatePlacement {
    int floor = 0;          // index into FacadeGrid::floors
    int column = 0;         // tile index on that floor (0 = left of the first of its columnLines)
    int templateIndex = 0;  // into the template list
    double x = 0.0, y = 0.0;  // wall metres of the template origin
    double score = 0.0;          // Fscore of the chosen placement (lower is better)
    double alignmentError = 0.0; // AE at that placement
    double edgeFit = 0.0;        // EF at that placement, normalised as FittingParams::edgeFit says
    bool replicated = false;     // the opening was replicated: the confident floor's placement, translated
    int group = -1;              // joint choice: index of the cell's group (cells sharing it got one template); -1 per cell / replicated
    friend bool operator==(const TemplatePlacement&, const TemplatePlacement&) = default;
};

/// An axis-aligned box in wall metres.
struct Box2 {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    double area() const { return (x1 > x0 && y1 > y0) ? (x1 - x0) * (y1 - y0) : 0.0; }
};

/// The score of one template at one placement, and its parts.
struct FitScore {
    double score = 0.0, alignmentError = 0.0, edgeFit = 0.0;
};

/// Fits every opening of `grid` (floors[].openings). Openings that were not replicated are fitted
/// against their cluster (and dropped when the best AE exceeds maxAlignmentError; an opening whose box
/// starts at the wall's bottom edge, y0 <= 0, a door to the ground, has its bottom edge there); replicated ones (occluded floors or tiles) take the placement of the
/// confident floor's opening in the same column, translated by the difference of the opening
/// centres (fitted directly when there is none). Tiles without an opening get nothing. Sorted by
/// (floor, column). Throws InvalidArgumentError for no templates, an invalid template (validate),
/// λ outside [0, 1], µ or searchStep not > 0, searchBox or clusterMargin < 0, boxQuantile outside
/// [0, 0.5), a non-finite boundaryOffset, a negative or non-finite group tolerance, or more than 10^6
/// search positions.
std::vector<TemplatePlacement> fitTemplates(const FacadeGrid& grid, const std::vector<CodedPlanarMesh>& templates, const FittingParams& params = {});

// ---- the pieces, exposed for tests and the benchmark ------------------------------------------

/// Eq. 6: Area(t Δ c) / Area(t); t must have a positive area.
double alignmentError(const Box2& clusterBox, const Box2& templateBox);
/// Eq. 7 for the hole edges of `mesh` translated by `at`, unnormalised (no boundary offset).
double edgeFitSum(const CodedPlanarMesh& mesh, glm::dvec2 at, const std::vector<glm::dvec2>& points, double mu);
/// Eq. 5 for `mesh` at `at` against a cluster (points and box), normalised as params say; `spacing`
/// is the point spacing (for EdgeFitNorm::Perimeter and a negative boundaryOffset).
FitScore fitScore(const CodedPlanarMesh& mesh, glm::dvec2 at, const std::vector<glm::dvec2>& points, const Box2& clusterBox,
                  double spacing, const FittingParams& params);
/// The best placement of each template for one cluster, and the winner: search as in the header
/// comment. `best` is the index of the winning template.
struct ClusterFit {
    std::vector<glm::dvec2> at;   // per template: origin of the best placement
    std::vector<FitScore> score;  // per template: its score there
    int best = -1;
};
ClusterFit fitCluster(const std::vector<CodedPlanarMesh>& templates, const std::vector<glm::dvec2>& points, const Box2& clusterBox,
                      double spacing, const FittingParams& params);

/// The boundary cluster C of an opening: boundary points inside the box grown by `margin`.
std::vector<glm::dvec2> clusterPoints(const FacadeGrid& grid, const Opening2D& opening, double margin);

/// Placements against known element boxes (wall metres; tests and benchmarks): placement i is matched
/// to the box with the smallest largest edge distance among those not yet matched, when every edge of
/// its template's hole box lies within `tolerance` of that box's (which also fixes the template's size).
/// Returns per placement the box index, −1 when none. Throws InvalidArgumentError for a placement
/// naming a missing template.
std::vector<int> matchPlacementsToBoxes(const std::vector<TemplatePlacement>& placements, const std::vector<CodedPlanarMesh>& templates,
                                        const std::vector<Box2>& boxes, double tolerance);

/// Distance from p to the outline of the hole faces of `mesh` translated by `at` (metres): the
/// ‖C_i − s‖ of Eq. 9.
double distanceToHoleOutline(const CodedPlanarMesh& mesh, glm::dvec2 at, glm::dvec2 p);

/// Eq. 9: the mean over placements of sqrt(mean over s ∈ S_i of distanceToHoleOutline²), metres.
/// `clusters[i]` is S_i for placements[i]; placements with an empty cluster are skipped.
double averageFittingRmse(const std::vector<TemplatePlacement>& placements, const std::vector<CodedPlanarMesh>& templates,
                          const std::vector<std::vector<glm::dvec2>>& clusters);

}  // namespace fenestra::lidar
