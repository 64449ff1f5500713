#pragma once
// A synthetic street for the city-scale runner's tests and benchmarks (`fenestra-cli synth
// --street N`): N buildings side by side along the street, of varied width, depth, storeys, window
// grids, shop fronts, doors, balconies and (every fourth) a stepped gable, each scanned by the
// mobile scanner driving past, with its coarse LoD2 box and its ground truth.
//
// Frames: the street runs along +x in a projected CRS (EPSG:7415-like metres; the street's
// world origin is far from 0, as real city tiles are, so readers exercise their global shift). Each
// building's frame is placed at x = its offset along the street, y = 0 (the façade line), z = 0.
// Each building is scanned on its own (its neighbours are not in the ray caster): façades are
// separated by gaps of 0–2 m, so what a real van would see of a neighbour's side wall is missing.
// Deterministic for a given (n, seed, points per building).

#include "algo/synth/ground_truth.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra::synth {

struct StreetBuilding {
    std::string id;      // "street-0007"
    BuildingSpec spec;   // origin = world position of the building frame
    std::string kind;    // "terrace", "shops", "balconies", "gabled"
};

/// The openings of the street come in a few sizes (as a row of houses of one builder does), so that
/// a template library of five rectangles covers all of them: streetTemplates() (name, width, height,
/// recess depth), written by `synth --street` as DIR/templates/NAME.offc.
struct StreetTemplate {
    std::string name;
    double width = 0.0, height = 0.0, depth = 0.0;
};
const std::vector<StreetTemplate>& streetTemplates();

/// The specs of a street of `n` buildings (1 ≤ n ≤ 500). Throws InvalidArgumentError.
std::vector<StreetBuilding> makeStreet(int n, std::uint64_t seed, glm::dvec3 worldOrigin = {85000.0, 446000.0, 0.0});

struct StreetOutput {
    std::vector<StreetBuilding> buildings;
    std::vector<SynthOutput> scans;  // per building: its cloud (world frame via cloud.origin), coarse box, truth
};

/// Scans every building with about `pointsPerBuilding` points (mobile scanner, the given noise).
StreetOutput synthesizeStreet(const std::vector<StreetBuilding>& street, std::size_t pointsPerBuilding, double sigma, std::uint64_t seed);

}  // namespace fenestra::synth
