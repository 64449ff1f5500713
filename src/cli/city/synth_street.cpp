#include "cli/city/synth_street.h"

#include "algo/synth/street.h"
#include "io/city_model_io.h"
#include "io/point_cloud_io.h"
#include "model/atomic_file.h"
#include "model/city_model.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

namespace fenestra::cli {
namespace fs = std::filesystem;

int runSynthStreet(const StreetArgs& a) {
    const auto t0 = std::chrono::steady_clock::now();
    if (a.tileFormat != "laz" && a.tileFormat != "las" && a.tileFormat != "ply") throw InvalidArgumentError("--tile-format: laz, las or ply");
    if (!(a.tileSize > 0.0)) throw InvalidArgumentError("--tile-size must be > 0 metres");
    const std::vector<synth::StreetBuilding> street = synth::makeStreet(a.buildings, a.seed);
    const synth::StreetOutput out = synth::synthesizeStreet(street, a.pointsPerBuilding, a.sigma, a.seed);

    std::error_code ec;
    for (const char* sub : {"scans", "truth", "templates"}) {
        fs::create_directories(fs::path(a.outDir) / sub, ec);
        if (ec) throw IoError((fs::path(a.outDir) / sub).string(), "cannot create the folder: " + ec.message());
    }

    // The street's template library: a rectangular hole per opening size.
    for (const synth::StreetTemplate& t : synth::streetTemplates()) {
        char text[512];
        std::snprintf(text, sizeof text, "OFFC\n# %s: a %.2f x %.2f m opening recessed %.2f m (synth --street)\n4 1 4\n0 0 0\n%g 0 0\n%g %g 0\n0 %g 0\n4 0 1 2 3 \"{-(%g/0)$}\"\n",
                      t.name.c_str(), t.width, t.height, t.depth, t.width, t.width, t.height, t.height, t.depth);
        writeFileAtomically((fs::path(a.outDir) / "templates" / (t.name + ".offc")).string(), text);
    }

    // The LoD2 model: one Building per street building, its coarse box as a lod-2 Solid.
    CityModel model;
    model.crs = "EPSG:7415";
    model.metadata = {{"title", "Fenestra synthetic street (" + std::to_string(a.buildings) + " buildings, seed " + std::to_string(a.seed) + ")"}};
    for (std::size_t i = 0; i < street.size(); ++i) {
        const synth::BuildingSpec& s = out.scans[i].spec;
        CityObject o;
        o.id = street[i].id;
        o.type = "Building";
        o.attributes = {{"storeysAboveGround", static_cast<int>(s.floorHeights.size())},
                        {"measuredHeight", s.height()},
                        {"fenestra_kind", street[i].kind}};
        CityGeometry g;
        g.type = "Solid";
        g.lod = "2";
        g.mesh = out.scans[i].coarse;
        assignSemanticSurfaces(g);
        o.geometries.push_back(std::move(g));
        model.objects.push_back(std::move(o));
        writeFileAtomically((fs::path(a.outDir) / "truth" / (street[i].id + ".json")).string(), out.scans[i].truthJson);
    }
    const std::string cityJson = (fs::path(a.outDir) / "street.city.json").string();
    const std::string cityGml = (fs::path(a.outDir) / "street.gml").string();
    writeCityModel(model, cityJson);
    writeCityModel(model, cityGml);

    // Tiles along the street (x), in world coordinates around one shared origin.
    // Tile 0 starts at the westmost point (the scanner's path starts before the first building).
    glm::dvec3 origin = glm::floor(street.front().spec.origin);
    double xMin = origin.x;
    for (const auto& scan : out.scans)
        for (std::size_t i = 0; i < scan.scan.cloud.size(); ++i) xMin = std::min(xMin, scan.scan.cloud.world(i).x);
    origin.x = std::floor(xMin);
    std::map<long, PointCloud> tiles;
    std::size_t total = 0;
    for (const auto& scan : out.scans) {
        const PointCloud& c = scan.scan.cloud;
        for (std::size_t i = 0; i < c.size(); ++i) {
            const glm::dvec3 w = c.world(i);
            const long t = static_cast<long>(std::floor((w.x - origin.x) / a.tileSize));
            PointCloud& tile = tiles[t];
            tile.origin = origin;
            tile.positions.emplace_back(glm::vec3(w - origin));
            if (c.hasIntensity()) tile.intensity.push_back(c.intensity[i]);
        }
        total += c.size();
    }
    nlohmann::json tileList = nlohmann::json::array();
    for (auto& [t, tile] : tiles) {
        if (!tile.intensity.empty() && tile.intensity.size() != tile.size()) tile.intensity.clear();
        char name[64];
        std::snprintf(name, sizeof name, "tile_%03ld.%s", t, a.tileFormat.c_str());
        const std::string path = (fs::path(a.outDir) / "scans" / name).string();
        writePointCloud(path, tile);
        tileList.push_back({{"file", path}, {"points", tile.size()}, {"x0", origin.x + t * a.tileSize}, {"x1", origin.x + (t + 1) * a.tileSize}});
    }
    nlohmann::json buildings = nlohmann::json::array();
    for (std::size_t i = 0; i < street.size(); ++i)
        buildings.push_back({{"id", street[i].id},
                             {"kind", street[i].kind},
                             {"width", street[i].spec.width},
                             {"storeys", street[i].spec.floorHeights.size()},
                             {"points", out.scans[i].scan.cloud.size()},
                             {"truth", (fs::path(a.outDir) / "truth" / (street[i].id + ".json")).string()}});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const nlohmann::json summary = {{"buildings", buildings}, {"tiles", tileList}, {"points", total}, {"model", {cityJson, cityGml}}, {"seconds", seconds}};
    writeFileAtomically((fs::path(a.outDir) / "street.json").string(), summary.dump(1) + "\n");
    std::cout << "wrote " << cityJson << " and " << cityGml << " (" << street.size() << " buildings), " << tiles.size() << " tile(s) of " << total
              << " points in " << (fs::path(a.outDir) / "scans").string() << ", truth per building (" << seconds << " s)\n";
    return 0;
}

}  // namespace fenestra::cli
