#pragma once
// Façade splitting of one mapped wall (Peethambaran & Wang 2017, Section 4.2): boundary points by
// alpha shapes minus those near the convex hull, the horizontal real-valued splitting function
// F(L_H) (Eq. 1) with its local minima as floor lines, the vertical binary function F(L_V) (Eq. 2)
// with the medians of its interior zero intervals as column lines, floor confidence
// Conf = Sim + Coverage (Eq. 3, mutual information of 5 cm occupancy grids, Eq. 4), floor
// replication and the façade grid FG with ground-/top-floor flags.
//
// Regions (an extension, issue 11): a wall whose outline is stepped or gabled (its top steps by at
// least SplitParams::regionStep somewhere, NUIST's shop houses) is first cut vertically where the
// step is, at a gap between elements, and each region [x0, x1] × [0, top] is split as above on its own
// points: its own floor lines, confident floor, column lines and replication. The paper's grid is the
// one-region case. The shape tree is regions → floors → tiles (FacadeGrid::tiles lists the leaves).
//
// All coordinates are metres in the wall's 2-D frame (wall_mapping.h): x along the wall from the
// face's left edge, y up from its bottom edge; the face rectangle is [0, width] × [0, height].

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra::lidar {

struct SplitParams {
    double h = 2.0;          // Eq. 1 weight window (metres between adjacent elements vertically)
    double w = 0.3;          // Eq. 2 window (metres between adjacent elements horizontally)
    double alpha = 0.0;      // alpha-shape radius in metres; 0 = max(0.1, 2 × spacing, 2 × sparseSpacing when that is > 1.5 × spacing)
    double hullDistance = 0.5;    // d: boundary points this close to the convex hull are dropped
    /// Empty regions larger than this (m²) are occlusion shadows (trees, cars), not openings: their
    /// outline points are dropped too, so they neither make floor lines nor column lines (an
    /// extension of the paper, which only removes the outer boundary; 0 = off). Shop windows are
    /// ~6 m²; a façade with larger glass areas needs a larger value.
    double maxHoleArea = 12.0;
    double sampleStep = 0.01;     // sweep step of both functions
    double minFloorHeight = 2.0;  // slices thinner than this are not floors
    /// Occupancy grid for Sim and Coverage: the paper's 5 cm, but at least 1.5 × the point spacing —
    /// on a scan sparser than the cell, "occupied" measures the point density, not what was scanned,
    /// and the nearer (denser) floors would always look best covered.
    double gridCell = 0.05;
    double replicateBelow = 0.7;  // floors smaller than this share of the confident floor are replaced
    /// Only floors with at least this share of the best coverage may be the confident floor (the
    /// paper wants it "free of outliers, occlusions and noises"; Sim + Coverage alone picked a floor
    /// under a tree crown in the Fig. 16 test, docs/lidar_facade_split.md). 0 = the paper's argmax.
    double confidentMinCoverage = 0.9;
    bool groundFloor = false;     // model the lowest floor separately (own column lines, kind "ground")
    bool topFloor = false;        // the same for the highest floor
    bool replicate = true;        // floor replication on/off (off: for comparisons)
    /// The same 70 % rule one level down (an extension): in a floor that is kept, a tile whose scanned
    /// share is under replicateBelow of the confident floor's tile in the same column gets that
    /// tile's opening. A crown hiding two windows of an otherwise well-scanned floor is then restored.
    bool replicateTiles = true;
    /// Move each accepted minimum of F(L_H) to the middle of the emptiest stretch of boundary points
    /// within ±h/2 of it (the longest run of 1 cm bins holding at most gapFraction of the fullest
    /// bin there). Eq. 1's window is cut off at h/2, so when h exceeds the gap between element rows
    /// F has TWO dips, one where each neighbouring row's edge leaves the window, and the plain minimum
    /// is off the gap's middle by up to (h − gap)/2 (docs/lidar_facade_split.md has the numbers).
    /// The minimum still chooses WHICH gap. false = the paper as written.
    bool gapCentre = true;
    /// Column lines where the confident floor lies in an occlusion shadow (inside the convex hull of the
    /// wall's points: the empty area outside a gabled or stepped outline hides nothing) come from F(L_V) of the most
    /// confident regular floor that scanned that stretch (an extension: the paper extends the
    /// confident floor's lines as they are, so a column no longer visible there is lost). Stretches no
    /// floor scanned get the elements the horizontal pitch of the seen ones implies (only where such
    /// an element would lie wholly in the unseen stretch). false = off.
    bool completeColumns = true;
    double gapFraction = 0.05;
    /// A floor line may have at most this many boundary points within alpha of it (stray points of a
    /// sparse or noisy wall); more means it cuts through openings — the middle of a window taller than
    /// h, where Eq. 1 dips as well (NUIST building 1: 3 m shop windows, h = 2 m). −1 = off (the paper).
    double maxLineCrossings = 2;
    /// An empty region that reaches only the wall's bottom edge and is smaller than maxHoleArea is an
    /// opening down to the ground (a door, a shop entrance), not outside the wall: its outline counts.
    /// false: any region touching the wall rectangle's border is outside (shadow).
    bool groundOpenings = false;
    /// Regions (see the header comment): cut the wall where the top of its outline steps by at least
    /// this much (metres) between the 0.8 m on either side; 0 = one region (the paper).
    double regionStep = 2.0;
    /// A region cut must find a vertical gap of the boundary points (at most 2 within ±w/2 below the
    /// lower top) within this distance of the step (metres); otherwise the step is not cut.
    double regionSearch = 1.2;
    /// Replication only with evidence: a floor (or an occluded tile) is filled from the confident
    /// floor only when its own visible part shows openings, or when it has no points at all; a band
    /// whose visible part is blank wall (a windowless ground floor, a shop band) is never filled.
    /// false: the paper's size rule alone.
    bool replicateNeedsEvidence = true;
    /// A blank band at the bottom of a region (no boundary point below its lowest floor line, a
    /// windowless ground floor): that line goes as far below the lowest row as the other floor lines lie
    /// below theirs, instead of the middle of F(L_H)'s flat stretch. false = the plain minimum.
    bool blankBottomLine = true;
};

/// A detected opening (window or door) of a tile: the bounding box of the tile's boundary cluster,
/// reaching on as far as its outline does where the hull-distance rule cut it (down to the wall's
/// bottom edge, y = 0, for a door to the ground).
struct Opening2D {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool replicated = false;  // copied from the confident floor (or implied by its row / column)
    int sourceFloor = -1;     // replicated: the floor whose opening was copied (index into FacadeGrid::floors)
};

enum class FloorKind { Ground, Regular, Top };
const char* toString(FloorKind k);

/// One row of FG.
struct FloorRow {
    double bottom = 0.0, top = 0.0;
    std::vector<double> columnLines;  // used on this floor
    double sim = 0.0, coverage = 0.0;  // normalised to their largest values
    double confidence = 0.0;           // sim + coverage
    double size = 0.0;                 // scanned area, m² (coverage × band area)
    bool replicated = false;
    int replicatedTiles = 0;  // tiles of a kept floor replaced by the confident floor's (tile-level rule)
    FloorKind kind = FloorKind::Regular;
    std::vector<Opening2D> openings;  // per tile (column), when the tile holds one
    double x0 = 0.0, x1 = 0.0;        // the floor's extent along the wall (its region's)
    int region = 0;                   // index into FacadeGrid::regions
    /// Why the floor was or was not replicated (one line for reports and the split-functions panel).
    std::string replication;
};

/// A region of the wall (see the header comment): [x0, x1] × [0, top], its floors
/// FacadeGrid::floors[firstFloor, firstFloor + floorCount).
struct FacadeRegion {
    double x0 = 0.0, x1 = 0.0, top = 0.0;
    int firstFloor = 0, floorCount = 0;
    int confidentFloor = -1;  // index into FacadeGrid::floors, −1 when none
    std::vector<double> floorLines, columnLines;
};

/// A leaf tile: [u0, u1] × [v0, v1] in wall metres, of floor `floor` (index into FacadeGrid::floors),
/// tile `column` on that floor (0 = left of its first column line), in region `region`.
struct FacadeTile {
    double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
    int region = 0, floor = 0, column = 0;
};

/// The splitting functions as sampled, for plots (Fig. 5 d/f).
struct SplitFunctions {
    double y0 = 0.0, x0 = 0.0, step = 0.01;
    std::vector<double> horizontal;       // F(L_H) at y0 + i·step
    std::vector<std::uint8_t> vertical;   // F(L_V) of the confident floor at x0 + i·step
    std::vector<double> minima;           // every local minimum of F(L_H) (before the 2 m rule)
};

/// The façade grid FG and everything that led to it.
struct FacadeGrid {
    double width = 0.0, height = 0.0;
    double alpha = 0.0;     // used
    double spacing = 0.0;   // estimated point spacing, metres
    std::vector<double> floorLines;    // interior horizontal split lines, bottom to top (of the largest region)
    std::vector<double> columnLines;   // of the most confident floor of each region, and the region cuts
    int confidentFloor = -1;           // of the largest region
    std::vector<FacadeRegion> regions; // left to right; one region [0, width] × [0, height] unless cut
    std::vector<FloorRow> floors;      // bottom to top
    std::vector<glm::dvec2> boundary;  // interior boundary points (after the hull-distance rule)
    SplitFunctions functions;
    struct Ms {
        double boundary = 0, horizontal = 0, vertical = 0, confidence = 0;
    } ms;
    /// Every leaf tile, region by region, floors bottom to top, tiles left to right.
    std::vector<FacadeTile> tiles() const;
};

/// Which leaf tile (index into grid.tiles()) holds each element box (wall metres): the tile holding
/// the box's centre, −1 when none does.
std::vector<int> tilesOfElements(const FacadeGrid& grid, const std::vector<Opening2D>& elements);
/// How many of the element boxes are alone in their tile: no other element's centre in the same tile
/// and at least `inside` of the box's area within it.
int elementsAloneInTiles(const FacadeGrid& grid, const std::vector<Opening2D>& elements, double inside = 0.6);

/// Truth lines of a set of element extents along one axis ([a, b] intervals, metres): the intervals
/// merged where they overlap, and the line midway between each two consecutive merged ones.
std::vector<double> linesBetweenIntervals(std::vector<std::pair<double, double>> intervals);
/// RMSD of the truth lines to our nearest line, over the truth lines that have one within `maxDistance`
/// (their count in `matched`); 0 when none matched.
double matchedLineRmsd(const std::vector<double>& ours, const std::vector<double>& truth, int& matched, double maxDistance = 0.5);
/// The q-quantile (0 … 1, nearest rank) of v; v must not be empty.
double quantile(std::vector<double> v, double q);

/// Splits one wall. `points` are the wall's 2-D points, `width` × `height` the face rectangle.
/// Throws InvalidArgumentError for bad parameters or fewer than 10 points.
FacadeGrid splitFacade(const std::vector<glm::dvec2>& points, double width, double height, const SplitParams& params);

// ---- the pieces, exposed for tests and the plot panel ------------------------------------------

/// Point spacing: sqrt(occupied area / points) on a 0.25 m grid.
double estimateSpacing(const std::vector<glm::dvec2>& points);
/// The `quantile` of the local spacing 1/sqrt(points per m²) over the 1 m cells wholly covered by
/// points (all sixteen 0.25 m sub-cells occupied); estimateSpacing when fewer than 10 such cells.
double sparseSpacing(const std::vector<glm::dvec2>& points, double quantile = 0.9);
/// Eq. 1 sampled every `step` from y0 over `count` samples.
std::vector<double> horizontalSplittingFunction(const std::vector<double>& ys, double h, double y0, double step, std::size_t count);
/// Eq. 2 sampled every `step` from x0 over `count` samples.
std::vector<std::uint8_t> verticalSplittingFunction(const std::vector<double>& xs, double w, double x0, double step, std::size_t count);
/// Positions of the strict local minima (plateaus: their centre) of f, interior only.
std::vector<double> localMinima(const std::vector<double>& f, double x0, double step);
/// The middle of the longest run of bins of `hist` within [i − radius, i + radius] whose count is at
/// most fraction · (the largest count there); x0 + step · i when there is no such run.
double gapCentre(const std::vector<double>& hist, std::size_t i, std::size_t radius, double fraction, double x0, double step);
/// Medians of the zero intervals of f that lie between a 1→0 and a 0→1 transition.
std::vector<double> zeroIntervalMedians(const std::vector<std::uint8_t>& f, double x0, double step);
/// Mutual information (nats) of two equally sized cell-intensity grids (Eq. 4).
double mutualInformation(const std::vector<int>& a, const std::vector<int>& b);

}  // namespace fenestra::lidar
