#pragma once
// `fenestra-cli synth --street N --out-dir DIR`: a synthetic street (algo/synth/street.h) written as
// the inputs of the city-scale runner — DIR/street.city.json (CityJSON 2.0) and DIR/street.gml
// (CityGML 2.0), the LoD2 boxes with the buildings' ids and attributes; DIR/scans/tile_NNN.EXT, the
// mobile-mapping scan cut into tiles of `tileSize` metres along the street; DIR/truth/ID.json, each
// building's ground truth (synth's truth.json); DIR/street.json, a summary.

#include <cstddef>
#include <cstdint>
#include <string>

namespace fenestra::cli {

struct StreetArgs {
    std::string outDir;
    int buildings = 12;
    std::size_t pointsPerBuilding = 200000;
    double sigma = 0.0;
    std::uint64_t seed = 1;
    double tileSize = 50.0;      // metres along the street
    std::string tileFormat = "laz";  // laz | las | ply
};

/// Returns the process exit code. Throws fenestra::Error.
int runSynthStreet(const StreetArgs& args);

}  // namespace fenestra::cli
