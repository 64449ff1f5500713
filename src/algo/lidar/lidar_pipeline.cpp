#include "algo/lidar/lidar_pipeline.h"

#include "algo/lidar/plane_segmentation.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <chrono>

namespace fenestra::lidar {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

nlohmann::json vec(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace

PipelineResult runFacadeSplit(const PointCloud& cloud, const std::optional<Mesh>& mesh, const PipelineParams& params) {
    PipelineResult r;
    const auto t0 = Clock::now();
    auto t = t0;
    PlaneSegmentationParams seg = params.segmentation;
    seg.maxPlanes = std::max(seg.maxPlanes, params.mapping.walls + 2);
    const std::vector<PlaneSegment> segments = detectVerticalPlanes(cloud, seg);
    if (segments.empty()) throw InvalidArgumentError("no vertical wall plane found in the scan");
    r.ms["segmentation"] = msSince(t);
    r.segmentation = seg.method;
    t = Clock::now();
    Mesh model;
    if (mesh) {
        model = *mesh;
    } else {
        model = boxFromSegments(cloud, segments);
        r.meshFromScan = true;
    }
    r.mapping = mapSegments(cloud, model, segments, params.mapping);
    r.ms["mapping"] = msSince(t);
    double b = 0, h = 0, v = 0, c = 0;
    for (const MappedWall& w : r.mapping.walls) {
        WallResult wr;
        wr.wall = w;
        wr.grid = splitFacade(w.points, w.frame.width, w.frame.height, params.split);
        b += wr.grid.ms.boundary;
        h += wr.grid.ms.horizontal;
        v += wr.grid.ms.vertical;
        c += wr.grid.ms.confidence;
        r.walls.push_back(std::move(wr));
    }
    r.ms["boundary"] = b;
    r.ms["horizontal"] = h;
    r.ms["vertical"] = v;
    r.ms["confidence"] = c;
    r.ms["total"] = msSince(t0);
    return r;
}

nlohmann::json pipelineToJson(const PipelineResult& result, const glm::dvec3& worldOrigin) {
    nlohmann::json walls = nlohmann::json::array();
    for (const WallResult& wr : result.walls) {
        const WallFrame2D& f = wr.wall.frame;
        const FacadeGrid& g = wr.grid;
        nlohmann::json floors = nlohmann::json::array();
        for (const FloorRow& row : g.floors) {
            nlohmann::json openings = nlohmann::json::array();
            for (const Opening2D& o : row.openings) openings.push_back({{"x0", o.x0}, {"y0", o.y0}, {"x1", o.x1}, {"y1", o.y1}, {"replicated", o.replicated}});
            floors.push_back({{"bottom", row.bottom},
                              {"top", row.top},
                              {"column_lines", row.columnLines},
                              {"confidence", row.confidence},
                              {"sim", row.sim},
                              {"coverage", row.coverage},
                              {"size", row.size},
                              {"replicated", row.replicated},
                              {"replicated_tiles", row.replicatedTiles},
                              {"kind", toString(row.kind)},
                              {"x0", row.x0},
                              {"x1", row.x1},
                              {"region", row.region},
                              {"replication", row.replication},
                              {"openings", openings}});
        }
        nlohmann::json tiles = nlohmann::json::array();
        for (const FacadeTile& t : g.tiles())
            tiles.push_back({{"u0", t.u0}, {"v0", t.v0}, {"u1", t.u1}, {"v1", t.v1}, {"region", t.region}, {"floor", t.floor}, {"column", t.column}});
        nlohmann::json regions = nlohmann::json::array();
        for (const FacadeRegion& r : g.regions)
            regions.push_back({{"x0", r.x0}, {"x1", r.x1}, {"top", r.top}, {"floor_lines", r.floorLines}, {"column_lines", r.columnLines},
                               {"confident_floor", r.confidentFloor}, {"first_floor", r.firstFloor}, {"floors", r.floorCount}});
        walls.push_back({{"frame", {{"origin", vec(worldOrigin + f.origin)}, {"u", vec(f.u)}, {"v", vec(f.v)}, {"normal", vec(f.normal)}}},
                         {"width", f.width},
                         {"height", f.height},
                         {"face", wr.wall.face},
                         {"misalignment", wr.wall.misalignment},
                         {"shift", wr.wall.shift},
                         {"raised", wr.wall.raised},
                         {"points", wr.wall.points.size()},
                         {"boundary_points", g.boundary.size()},
                         {"alpha", g.alpha},
                         {"spacing", g.spacing},
                         {"floor_lines", g.floorLines},
                         {"column_lines", g.columnLines},
                         {"confident_floor", g.confidentFloor},
                         {"floors", floors},
                         {"regions", regions},
                         {"tiles", tiles}});
    }
    nlohmann::json ms = nlohmann::json::object();
    for (const auto& [k, v] : result.ms) ms[k] = v;
    return {{"walls", walls}, {"mesh_from_scan", result.meshFromScan}, {"segmentation", toString(result.segmentation)}, {"ms", ms}};
}

}  // namespace fenestra::lidar
