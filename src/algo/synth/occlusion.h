#pragma once
// Which parts of a wall the occluders hide from the scanner path, and occluder presets that hide a
// chosen fraction of the main façade (Peethambaran & Wang 2017, Fig. 16: about 25 % of the frontal
// façade's points occluded).
//
// A wall is rasterised into square cells (wall coordinates, row 0 at v = 0). A cell centre is
// "scannable" from a scanner position when the scanner's pattern could reach it: in front of the
// wall, within rangeMax, within the elevation (and, for stations, azimuth) limits, below the maximum
// incidence; for the Mobile mode the one profile whose plane contains the centre. It is blocked from
// that position when the segment to the centre crosses an occluder. Only occluders count: the
// building's own balconies also shadow the wall but are part of the truth, not of the occlusion.

#include "algo/synth/building_spec.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra::synth {

enum class OcclusionCell : std::uint8_t {
    Unscanned = 0,  // no scanner position can see it (side walls in Mobile mode, the back wall …)
    Visible = 1,    // blocked from fewer than half of the positions that can see it
    Mostly = 2,     // blocked from at least half but not all (Stations mode only)
    Full = 3,       // blocked from every position that can see it: no wall points there
};

struct OcclusionMask {
    int wall = 0;
    double cellSize = 0.25;
    int cols = 0, rows = 0;
    std::vector<OcclusionCell> cells;  // row-major, row 0 at the bottom (v from 0 up)

    OcclusionCell at(int col, int row) const { return cells[static_cast<std::size_t>(row * cols + col)]; }
    /// Occluded (Mostly or Full) cells over scannable cells; 0 when nothing is scannable.
    double occludedFraction() const;
    double fullyOccludedFraction() const;
    double scannableFraction() const;
    /// One string per row, top row first (as the wall is seen): '.' visible, '+' mostly, '#' fully
    /// occluded, '-' unscanned.
    std::vector<std::string> rowsTopDown() const;
};

/// `cellSize` > 0 metres. The scanner positions are those of makeScanPattern (Stations), or the
/// continuous profile path (Mobile). Throws InvalidArgumentError for an invalid spec or wall index.
OcclusionMask computeOcclusion(const BuildingSpec& spec, int wall, ScannerMode mode, double cellSize = 0.25);

enum class OccluderPreset {
    None,   // no occluders at all
    Spec,   // the spec's own occluders
    Paper,  // two street trees and a parked car in front of wall 0 (default target 25 %)
    Heavy,  // four trees and two cars (default target 45 %)
};
OccluderPreset parseOccluderPreset(const std::string& name);  // throws InvalidArgumentError
const char* toString(OccluderPreset p);
double defaultOcclusionTarget(OccluderPreset p);

/// Replaces spec.occluders per `preset`. For Paper and Heavy the tree crowns are sized by bisection
/// so computeOcclusion(spec, 0, mode).occludedFraction() is within 0.01 of `targetFraction`.
/// Returns the achieved fraction of wall 0. Throws InvalidArgumentError when the target (0 < target
/// < 1) cannot be reached with trees that fit between the street and the wall.
double applyOccluderPreset(BuildingSpec& spec, OccluderPreset preset, double targetFraction, ScannerMode mode);

}  // namespace fenestra::synth
