#pragma once
// Layout regularisation (Peethambaran & Wang 2017, Section 4.3.2, Eq. 8, after [JNY*16]): fits one
// vertical line x*_i per grid column and one horizontal line y*_j per grid row to the centres of the
// placed templates' hole boxes by least squares, subject to equal spacing between neighbouring
// boxes —
//     (x*_{i+1} − w_{i+1}/2) − (x*_i + w_i/2) = (x*_i − w_i/2) − (x*_{i−1} + w_{i−1}/2)
// (and the same for rows with heights h_j) — clamped to the façade bounds, and snaps every placement
// onto its grid node (x*_i, y*_j). Only placements on Regular floors take part (ground and top floors
// have their own columns); w_i / h_j are the median hole-box sizes of the templates in column i /
// row j. Elements standing on the wall's bottom edge (hole within 0.15 m of y = 0: doors to the ground)
// form a row of their own on their floor (issue 11: one line for a shop front's doors and its shop windows
// on a sill moved each 0.2-0.3 m); columns are per region. `rows` may then name a floor twice.
//
// Deviation: a façade whose gaps are really unequal (a wider shop bay) would be forced regular; when
// the unconstrained solution's gaps differ by more than `maxGapSpread` metres, the equal-spacing
// constraint of that axis is dropped and only the alignment is kept (reported in the result). Equal
// tiles with windows of different widths (1.2 m beside 2.0 m) have gaps 0.4 m apart: the paper's
// constraint would move their centres by ~0.1 m off the truth, so the default is 0.25 m.

#include "algo/lidar/facade_split.h"
#include "algo/lidar/template_fitting.h"
#include "model/coded_mesh.h"

#include <vector>

namespace fenestra::lidar {

struct RegularisationParams {
    bool equalSpacing = true;    // the constraints of Eq. 8
    double maxGapSpread = 0.25;  // metres; see above (<= 0: always keep the constraints)
};

struct RegularisationResult {
    std::vector<TemplatePlacement> placements;  // snapped (others unchanged)
    std::vector<int> columns;                   // tile indices that got a line x* (region · 1000 + tile index)
    std::vector<double> columnLines;            // x*_i (wall metres, hole-box centres)
    std::vector<int> rows;                      // floor indices that got a line y*
    std::vector<double> rowLines;               // y*_j
    bool columnSpacingEqual = false, rowSpacingEqual = false;  // constraint applied
    double maxShift = 0.0;                      // largest move of a placement, metres
};

/// Throws InvalidArgumentError when a placement refers to a missing template or floor.
RegularisationResult regulariseLayout(const FacadeGrid& grid, const std::vector<CodedPlanarMesh>& templates,
                                      const std::vector<TemplatePlacement>& placements, const RegularisationParams& params = {});

}  // namespace fenestra::lidar
