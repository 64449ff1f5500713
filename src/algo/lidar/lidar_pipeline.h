#pragma once
// The LiDAR façade pipeline of Peethambaran & Wang 2017 up to the façade grid: plane segmentation,
// local mapping (wall_mapping.h) and façade splitting (facade_split.h) of each mapped wall, with
// the time of every stage. What `fenestra-cli facade-split` and the `facade-split` action run.

#include "algo/lidar/facade_split.h"
#include "algo/lidar/wall_mapping.h"
#include "model/mesh.h"
#include "model/point_cloud.h"

#include <nlohmann/json_fwd.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fenestra::lidar {

struct PipelineParams {
    PlaneSegmentationParams segmentation;
    MappingParams mapping;  // mapping.walls = k
    SplitParams split;
};

struct WallResult {
    MappedWall wall;
    FacadeGrid grid;
};

struct PipelineResult {
    MappingResult mapping;  // rectified model (+ walls, whose points are also in `walls`)
    std::vector<WallResult> walls;
    bool meshFromScan = false;  // no mesh given: boxFromSegments stood in
    SegmentationMethod segmentation = SegmentationMethod::Ransac;  // the method that ran
    std::map<std::string, double> ms;  // stage → milliseconds: segmentation, mapping, boundary, horizontal, vertical, confidence, total
};

/// Runs the pipeline. `mesh` absent: boxFromSegments. Throws InvalidArgumentError (empty cloud,
/// no vertical segment, fewer mesh faces than walls).
PipelineResult runFacadeSplit(const PointCloud& cloud, const std::optional<Mesh>& mesh, const PipelineParams& params);

/// The CLI's JSON: {"walls": [{"frame": {"origin","u","v","normal"}, "width","height","floor_lines",
/// "column_lines","floors": [{"bottom","top","column_lines","confidence","replicated","kind","x0","x1",
/// "region","replication",...}], "regions": [{"x0","x1","top","floor_lines","column_lines",
/// "confident_floor","first_floor","floors"}], "tiles": [{"u0","v0","u1","v1","region","floor","column"}],
/// ...}], "ms": {...}}. Frame vectors in WORLD coordinates (cloud.origin added); tiles, regions and
/// lines in wall metres (u along frame.u from frame.origin, v along frame.v).
nlohmann::json pipelineToJson(const PipelineResult& result, const glm::dvec3& worldOrigin);

}  // namespace fenestra::lidar
