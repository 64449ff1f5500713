#pragma once
// Fenestra's synthetic street-level LiDAR scanner (issue 4): the oracle for all LiDAR tests.
//
// Casts rays in a regular angular pattern from a scanner path in front of wall 0 (building_spec.h,
// ScannerSpec) into the analytic scene (synth_geometry.h) and keeps the first surface each ray hits:
// - Mobile: a vertical profile every `spacing` metres along the path (perpendicular to the street, or
//   turned by ±profileYawDeg), rays every `angularStepDeg` between the elevation limits, looking
//   towards the building (+y).
// - Stations: static stations every stationSpacing metres; each casts an azimuth × elevation grid
//   with step `angularStepDeg` covering the building footprint.
// A hit becomes a point when it is within rangeMax and at an incidence below maxIncidenceDeg, and then
// with probability (1 − 0.5 (r / rangeMax)²) · (0.55 + 0.45 cos incidence) — the density falls off
// with range through the angular pattern and through this return probability. The range gets
// Gaussian noise of standard deviation `sigma` metres along the ray. Rays through open windows
// (GlassMode::Open) enter the interior and are dropped, so windows appear as holes.
//
// Every random draw is a function of (seed, ray index): the same seed and options give the same
// cloud bit for bit; another seed gives another cloud.
//
// The cloud is in the scan frame with cloud.origin = spec.origin; scalars "class" (SurfaceClass),
// "wall" (wall index, −1 for ground/occluder/roof) and "element" (index of the window / door /
// balcony in the expanded wall lists, or the occluder index; −1 otherwise). Intensity is in [0, 1].

#include "algo/synth/building_spec.h"
#include "algo/synth/synth_geometry.h"
#include "model/point_cloud.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace fenestra::synth {

struct ScanOptions {
    /// About this many points (within a few percent): the angular step is chosen by pilot scans.
    /// 0: use angularStepDeg as given.
    std::size_t targetPoints = 200000;
    double angularStepDeg = 0.5;
    double sigma = 0.0;  // range noise, metres
    std::uint64_t seed = 1;
    std::optional<GlassMode> glass;           // overrides spec.glass
    std::optional<ScannerMode> mode;          // overrides spec.scanner.mode
    bool keepRayOrigins = false;              // fill ScanResult::rayOrigins (for tests)
};

struct ScanResult {
    PointCloud cloud;
    /// Scanner position of each point (scan frame), only with ScanOptions::keepRayOrigins.
    std::vector<glm::dvec3> rayOrigins;
    ScannerMode mode = ScannerMode::Mobile;
    GlassMode glass = GlassMode::Open;
    double angularStepDeg = 0.0;
    double profileSpacing = 0.0;  // Mobile: metres between profiles
    std::size_t raysCast = 0;
    /// Scan-frame scanner positions: the stations, or the first and last profile position (Mobile).
    std::vector<glm::dvec3> scannerPositions;
    std::array<std::size_t, 7> countPerClass{};  // indexed by SurfaceClass
};

/// Throws InvalidArgumentError (invalid spec, sigma < 0, targetPoints > 50 M, angularStepDeg <= 0
/// or a pattern that would need more than 400 M rays).
ScanResult scanBuilding(const BuildingSpec& spec, const ScanOptions& options);

/// The positions (building frame) and per-position ray pattern of the scanner path, shared with the
/// occlusion analysis so both see the building from the same places.
struct ScanPattern {
    ScannerMode mode = ScannerMode::Mobile;
    double angularStepRad = 0.0;
    double spacing = 0.0;           // Mobile: between profiles; Stations: between stations
    std::vector<glm::dvec3> positions;  // building frame
    // Stations: azimuth range per station (radians, from +x, counter-clockwise)
    std::vector<double> azimuthMin, azimuthMax;
    double elevationMin = 0.0, elevationMax = 0.0;  // radians; Stations: per pattern upper bound
    std::vector<double> profileYaws;                // Mobile: radians, one profile per entry and position
};

/// `angularStepDeg` > 0. Mobile profile spacing = step (rad) · scanner.distance, so profiles on wall
/// 0 are about as far apart as the rays within a profile.
ScanPattern makeScanPattern(const BuildingSpec& spec, ScannerMode mode, double angularStepDeg);

}  // namespace fenestra::synth
