#pragma once
// What the synthetic scanner knows and a reconstruction should find: per wall its frame in the scan
// frame, floor and column lines, window / door rectangles with depths, balconies and the occluded
// regions; plus the coarse model (the building box without details). The JSON format is documented
// in docs/synthetic_scanner.md.

#include "algo/synth/building_spec.h"
#include "algo/synth/occlusion.h"
#include "algo/synth/synthetic_scanner.h"
#include "model/mesh.h"

#include <optional>
#include <string>
#include <vector>

namespace fenestra::synth {

/// The building box in the scan frame (mesh.origin = spec.origin): 8 vertices, 6 quads with
/// counter-clockwise vertex order seen from outside, faces 0..3 = walls 0..3 ("WallSurface"),
/// 4 = roof ("RoofSurface"), 5 = bottom ("GroundSurface").
Mesh coarseMesh(const BuildingSpec& spec);

/// A column of openings: the union of the u-intervals of windows and doors that overlap in u.
struct OpeningColumn {
    double u0 = 0.0, u1 = 0.0;
};
/// Columns of a wall's openings (expanded), left to right.
std::vector<OpeningColumn> openingColumns(const WallSpec& wall);
/// Vertical split lines between adjacent columns (midway between their centres), metres along u.
std::vector<double> columnLines(const WallSpec& wall);

struct SynthSettings {
    ScanOptions scan;
    OccluderPreset occluders = OccluderPreset::Spec;
    std::optional<double> occlusionTarget;  // Paper/Heavy; default defaultOcclusionTarget()
    double occlusionCellSize = 0.25;        // metres
};

struct SynthOutput {
    BuildingSpec spec;  // as scanned: with the preset's occluders
    ScanResult scan;
    Mesh coarse;
    std::vector<OcclusionMask> occlusion;  // per wall
    std::string truthJson;
};

/// Applies the occluder preset, scans and derives the truth. Deterministic for given inputs.
/// Throws InvalidArgumentError (invalid spec or settings, unreachable occlusion target).
SynthOutput synthesize(const BuildingSpec& spec, const SynthSettings& settings);

/// The truth JSON of a finished scan (also part of synthesize()).
std::string groundTruthJson(const BuildingSpec& spec, const SynthSettings& settings, const ScanResult& scan,
                            const std::vector<OcclusionMask>& occlusion);

}  // namespace fenestra::synth
