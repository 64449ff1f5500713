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
// Paths resolve against ActionArgs::baseDir. Errors: what readPointCloud/readMesh throw (IoError,
// ParseError, UnsupportedError naming the file); InvalidStateError when there is no point layer
// or nothing would change (the document is then unchanged).

#include "model/actions/action_registry.h"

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

}  // namespace fenestra
