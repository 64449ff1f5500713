#include "algo/lidar/lidar_actions.h"

#include "algo/lidar/facade_grid_document.h"
#include "algo/lidar/lidar_pipeline.h"
#include "model/commands/replace_children.h"
#include "model/error.h"

#include <filesystem>
#include <memory>

namespace fenestra::lidar {
namespace {

const ScanLayer& findLayer(const Document& doc, const ActionArgs& a, const char* key, bool cloud) {
    for (const ScanLayer& l : doc.scans().all())
        if (l.isCloud() == cloud && (!a.has(key) || l.name == a.string(key))) return l;
    if (a.has(key)) throw InvalidArgumentError(std::string(key) + "=" + a.string(key) + ": no such " + (cloud ? "point-cloud" : "mesh") + " layer");
    throw InvalidStateError(cloud ? "no point-cloud layer in the document: open a scan first" : "no mesh layer");
}

// The layer's points without the hidden and deleted ones, moved by the layer's registration
// (scan-icp, scan-nudge): what the user sees is what is split.
std::shared_ptr<const PointCloud> visibleCloud(const ScanLayer& l) {
    if (l.pointStates.empty() && !l.hasTransform()) return l.cloud;
    return std::make_shared<PointCloud>(transformedPoints(l, true));
}

SplitParams splitParams(const ActionArgs& a, SplitParams p = {}) {
    p.h = a.numberOr("h", p.h);
    p.w = a.numberOr("w", p.w);
    p.alpha = a.numberOr("alpha", p.alpha);
    p.groundFloor = a.integerOr("ground", p.groundFloor ? 1 : 0) != 0;
    p.topFloor = a.integerOr("top", p.topFloor ? 1 : 0) != 0;
    if (!(p.h > 0) || !(p.w > 0) || p.alpha < 0) throw InvalidArgumentError("h and w must be positive and alpha not negative");
    return p;
}

}  // namespace

void registerLidarActions(ActionRegistry& r) {
    auto hasCloud = [](const Session& s) {
        for (const ScanLayer& l : s.document().scans().all())
            if (l.isCloud()) return true;
        return false;
    };
    r.add({"facade-split", "Split scanned façades",
           "facade-split [scan=LAYER] [mesh=LAYER|none] [walls=K] [h=2] [w=0.3] [alpha=A] [ground=0|1] [top=0|1]",
           "Maps the scan onto the coarse model (or a fitted box), splits each wall into floors and tiles, replicates occluded floors and adds one façade per wall.",
           "", OpCategory::Split, hasCloud, [](Session& s, const ActionArgs& a) {
               const Document& doc = s.document();
               const ScanLayer& scan = findLayer(doc, a, "scan", true);
               std::optional<Mesh> mesh;
               if (a.stringOr("mesh", "") != "none") {
                   bool any = false;
                   for (const ScanLayer& l : doc.scans().all()) any = any || l.isMesh();
                   if (any || a.has("mesh")) mesh = transformedMesh(findLayer(doc, a, "mesh", false));
               }
               PipelineParams p;
               p.mapping.walls = a.integerOr("walls", 1);
               p.split = splitParams(a);
               const auto cloud = visibleCloud(scan);
               const PipelineResult res = runFacadeSplit(*cloud, mesh, p);
               namespace fs = std::filesystem;
               const std::string project = !s.projectPath().empty() ? s.projectPath()
                                                                    : (fs::path(a.baseDir.empty() ? fs::current_path().string() : a.baseDir) /
                                                                       (fs::path(scan.name).stem().string() + ".fenestra"))
                                                                          .string();
               const auto roots = addWallFacades(s.undoStack(), res, *cloud, project, fs::path(scan.name).stem().string() + " wall");
               s.setSelection(roots);
           }});
    r.add({"facade-resplit", "Re-split scanned façade", "facade-resplit FACADE [scan=LAYER] [h=] [w=] [alpha=] [ground=0|1] [top=0|1]",
           "Re-runs the floor and tile split of a LiDAR façade with other h, w or alpha, as one undoable step.", "", OpCategory::Split, hasCloud,
           [](Session& s, const ActionArgs& a) {
               Document& doc = s.document();
               const int index = std::stoi(a.word(0, "façade index"));
               if (index < 0 || index >= static_cast<int>(doc.facades().size()))
                   throw InvalidArgumentError("facade-resplit: no façade " + std::to_string(index));
               const Facade f = doc.facades()[static_cast<std::size_t>(index)];
               if (!f.wallFrame) throw InvalidArgumentError("facade-resplit: façade " + f.name + " is not a LiDAR wall");
               const auto cloud = visibleCloud(findLayer(doc, a, "scan", true));
               WallFrame2D fr;
               fr.origin = f.wallFrame->origin + (f.wallFrame->heightMetres - f.imageHeight * f.metresPerUnit) * f.wallFrame->v - cloud->origin;
               fr.u = f.wallFrame->u;
               fr.v = f.wallFrame->v;
               fr.normal = f.wallFrame->normal;
               fr.width = f.imageWidth * f.metresPerUnit;
               fr.height = f.imageHeight * f.metresPerUnit;
               const auto pts = wallPointsFromFrame(*cloud, fr);
               FacadeGrid g = splitFacade(pts, fr.width, fr.height, splitParams(a));
               Transaction tx(s.undoStack(), "Re-split LiDAR façade " + f.name);
               tx.add(std::make_unique<ReplaceChildren>(f.root, wallLayout(g, f.imageWidth, f.imageHeight, f.metresPerUnit),
                                                        "Re-split LiDAR façade " + f.name));
               tx.commit();
           }});
}

}  // namespace fenestra::lidar
