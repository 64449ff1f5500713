// fenestra-cli facade-split --scan S [--mesh M] [--walls K] [--h 2.0] [--w 0.3] [--alpha A]
//                           [--segmentation ransac|region-growing] [--ground-floor] [--top-floor]
//                           [--no-replicate] --json OUT [--project P.fenestra]
// The LiDAR façade pipeline of Peethambaran & Wang 2017 (Sections 3, 4.1, 4.2): map the scan onto
// the coarse model (or a box fitted to the scan's dominant wall planes when --mesh is omitted), split
// each wall into floors and tiles, replicate occluded floors. Writes OUT as one JSON object
// {"walls": [...], "ms": {stage: milliseconds}} (docs/lidar_facade_split.md); with --project also a
// Fenestra project with one façade per wall, its raster PNG beside the project.
// --mesh may be a city model (CityGML, CityJSON): the selected buildings (--building ID,…|all,
// default all) form the coarse model, and only the points within 2 m of their footprint are used.

#include "algo/lidar/facade_grid_document.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/lidar/plane_segmentation.h"
#include "cli/cli_command.h"
#include "cli/coarse_input.h"
#include "io/city_model_io.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "model/atomic_file.h"
#include "model/error.h"
#include "model/project_file.h"
#include "model/session.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace fenestra::cli {
namespace {

// Numbers are taken as text and checked here, so a bad value gives one line naming the flag (and the
// documented exit code of InvalidArgumentError) instead of CLI11's two-line usage error.
struct Options {
    std::string scan, mesh, building, json, project;
    std::string segmentation = lidar::toString(lidar::PlaneSegmentationParams{}.method);
    std::string walls = "1", h = "2.0", w = "0.3", alpha = "0";
    bool ground = false, top = false, noReplicate = false;
};

double number(const std::string& flag, const std::string& text, bool allowZero) {
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (text.empty() || used != text.size() || !std::isfinite(v) || v < 0 || (!allowZero && v == 0))
        throw InvalidArgumentError(flag + " " + text + ": expected a " + (allowZero ? "non-negative" : "positive") + " number");
    return v;
}

int run(const Options& o) {
    const double walls = number("--walls", o.walls, false);
    if (walls != std::floor(walls) || walls > 16) throw InvalidArgumentError("--walls " + o.walls + ": expected a whole number from 1 to 16");
    const double h = number("--h", o.h, false), w = number("--w", o.w, false), alpha = number("--alpha", o.alpha, true);
    if (!o.building.empty() && o.mesh.empty()) throw InvalidArgumentError("--building " + o.building + ": needs --mesh with a city model");
    const CoarseInput input = o.mesh.empty() ? CoarseInput{} : readCoarseInput(o.mesh, o.building);
    PointCloud cloud = readPointCloud(o.scan);
    std::optional<Mesh> mesh;
    if (input.model) {
        try {
            mesh = mergeCoplanarFaces(cityObjectsMesh(*input.model, input.buildings));
        } catch (const InvalidArgumentError& e) {
            throw InvalidArgumentError(o.mesh + ": " + e.what());
        }
        cloud = cropToFootprint(cloud, *mesh, 2.0);
    } else if (!o.mesh.empty()) {
        mesh = mergeCoplanarFaces(readMesh(o.mesh));
    }
    lidar::PipelineParams p;
    p.mapping.walls = static_cast<int>(walls);
    try {
        p.segmentation.method = lidar::segmentationMethodFromString(o.segmentation);
    } catch (const InvalidArgumentError& e) {
        throw InvalidArgumentError(std::string("--segmentation: ") + e.what());
    }
    p.split.h = h;
    p.split.w = w;
    p.split.alpha = alpha;
    p.split.groundFloor = o.ground;
    p.split.topFloor = o.top;
    p.split.replicate = !o.noReplicate;
    lidar::PipelineResult result;
    try {
        result = lidar::runFacadeSplit(cloud, mesh, p);
    } catch (const InvalidArgumentError& e) {
        throw InvalidArgumentError(o.scan + (o.mesh.empty() ? "" : " on " + o.mesh) + ": " + e.what());
    }
    nlohmann::json j = lidar::pipelineToJson(result, cloud.origin);
    if (!o.project.empty()) {
        const auto dir = std::filesystem::absolute(o.project).parent_path();
        std::error_code ec;
        std::filesystem::create_directories(dir, ec);  // a failure shows up as the raster's IoError
        Session session;
        lidar::addWallFacades(session.undoStack(), result, cloud, o.project, "wall");
        saveProject(session.document(), o.project);
        j["project"] = o.project;
    }
    writeFileAtomically(o.json, j.dump(1) + "\n");
    std::cout << o.scan << ": " << cloud.size() << " points, " << result.walls.size() << " wall(s)"
              << (result.meshFromScan ? " (box fitted to the scan)" : "") << "\n";
    for (std::size_t i = 0; i < result.walls.size(); ++i) {
        const auto& g = result.walls[i].grid;
        std::cout << "  wall " << i << ": " << result.walls[i].wall.points.size() << " points, " << g.floors.size() << " floor(s), "
                  << g.columnLines.size() << " column line(s), confident floor " << g.confidentFloor << "\n";
    }
    std::cout << "  ms: total " << result.ms.at("total") << "\n";
    return 0;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<Options>();
    sub.add_option("--scan", o->scan, "Point cloud (PLY, XYZ/TXT, LAS, PCD)")->required();
    sub.add_option("--mesh", o->mesh, "Coarse model (OBJ, OFF, PLY) or city model (CityGML, CityJSON, CityJSONSeq); default: a box fitted to the scan");
    sub.add_option("--building", o->building, "City model buildings: comma-separated ids, or all (default)");
    sub.add_option("--walls", o->walls, "Number of walls (largest vertical segments) to map, 1-16 (default 1)");
    sub.add_option("--h", o->h, "Horizontal splitting window h, metres (Eq. 1; default 2.0)");
    sub.add_option("--w", o->w, "Vertical splitting window w, metres (Eq. 2; default 0.3)");
    sub.add_option("--alpha", o->alpha, "Alpha-shape radius, metres (default 0: from the point spacing)");
    sub.add_option("--segmentation", o->segmentation, "Plane segmentation: ransac or region-growing (default: the measured better one)");
    sub.add_flag("--ground-floor", o->ground, "Model the lowest floor separately");
    sub.add_flag("--top-floor", o->top, "Model the highest floor separately");
    sub.add_flag("--no-replicate", o->noReplicate, "Do not replace occluded floors by the confident one");
    sub.add_option("--json", o->json, "Output JSON file")->required();
    sub.add_option("--project", o->project, "Also write a Fenestra project (one façade per wall, rasters beside it)");
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"facade-split", "Map a scan onto a coarse model and split each wall into floors and tiles (Peethambaran 2017)",
                              &setup};

}  // namespace
}  // namespace fenestra::cli
