#pragma once
// Actions of the scan viewer (issue 4), in the one action registry: menus, palette, scripts and
// tests reach them by id. Every change is a command on the session's undo stack.
//
//   open-scan PATH          read a point cloud (PLY, XYZ/TXT/PTS/CSV, LAS, PCD) as a new scan layer
//   open-mesh PATH          read a mesh (OBJ, OFF, PLY, CityGML, CityJSON) as a new scan layer
//   scan-close [layer=ID]   remove a layer (default: the last one)
//   scan-hide-selected / scan-delete-selected / scan-show-all / scan-clear-selection [layer=ID]
//   scan-select-all [layer=ID]
//   scan-crop min=X,Y,Z max=X,Y,Z [layer=ID] [mode=keep|delete]
//       world coordinates; keep: hides every point outside the box, delete: deletes those inside
//   scan-icp [scan=NAME|ID] [mesh=NAME|ID] [iterations=20] [max-distance=1]
//       point-to-plane ICP of the cloud (as currently registered, visible points) against the mesh
//       layer (lidar::registerToMesh: yaw + translation); composes the result onto the layer's
//       transform as ONE undo step and reports the RMS point-to-model distance before and after
//   scan-nudge [scan=NAME|ID] [dx=0] [dy=0] [dz=0] [yaw=0]
//       moves the layer by metres (world axes) and turns it by degrees about the vertical axis
//       through its centre; relative to the current transform, one undo step
//   scan-reset-transform [scan=NAME|ID]   back to the file's coordinates (identity), one undo step
// Paths resolve against ActionArgs::baseDir. Errors: what readPointCloud/readMesh throw (IoError,
// ParseError, UnsupportedError naming the file); InvalidStateError when there is no point layer
// or nothing would change (the document is then unchanged).

#include "model/actions/action_registry.h"

#include <functional>
#include <string>

namespace fenestra {

void registerScanActions(ActionRegistry& registry);

/// The cloud layer an action addresses: `layer=ID`, else the last point-cloud layer. Throws
/// InvalidStateError when there is none, InvalidArgumentError for an unknown or mesh id.
ScanLayerId targetCloudLayer(const Session& s, const ActionArgs& args);

/// Reads `path` (a point cloud for open-scan, a mesh for open-mesh, decided by `asMesh`) and adds
/// it as one undo step; returns the new layer's id.
ScanLayerId openScanFile(Session& s, const std::string& path, bool asMesh);

/// Opens a file of either kind (io/file_format.h detectFileKind decides; a .ply with faces is a
/// mesh). Throws UnsupportedError for a file that is neither.
ScanLayerId openScanOrMesh(Session& s, const std::string& path);

/// True for extensions (lower case, with or without the dot) the scan viewer opens: ply, obj, off,
/// gml, xml, json, city.json, xyz, txt, pts, csv, las, laz, pcd.
bool isScanExtension(const std::string& extension);

/// The cloud layer of scan-icp / scan-nudge / scan-reset-transform: `scan=` (a layer name or id),
/// else what targetCloudLayer picks (`layer=ID`, else the last cloud). Throws InvalidArgumentError
/// for an unknown name, InvalidStateError without a cloud.
ScanLayerId registrationLayer(const Session& s, const ActionArgs& args);

/// How well a cloud sits on a mesh: point-to-polygon distances (metres) of up to `maxPoints`
/// evenly strided points (both in their own coordinates; the mesh is moved by the origin
/// difference). `rms` is over the points within `maxDistance` of the model (`inliers` of
/// `samples`); 0 when there are none. Throws InvalidArgumentError for an empty cloud or mesh.
struct ScanToMeshFit {
    double rms = 0.0;
    std::size_t inliers = 0, samples = 0;
};
ScanToMeshFit scanToMeshFit(const PointCloud& cloud, const Mesh& mesh, double maxDistance, std::size_t maxPoints = 20000);

/// Where scan-icp writes its one-line report ("ICP scan.ply: RMS 0.183 → 0.021 m …"). The scan
/// view points it at the studio's log; without a sink the line goes to stderr.
void setScanActionLog(std::function<void(const std::string&)> sink);
const std::function<void(const std::string&)>& scanActionLog();

}  // namespace fenestra
