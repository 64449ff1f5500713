#pragma once
// User actions of the LiDAR façade pipeline (issue 5), on the document's scan layers:
//   facade-split [scan=LAYER] [mesh=LAYER|none] [walls=K] [h=2] [w=0.3] [alpha=A] [ground=0|1] [top=0|1]
//       maps the scan (first point-cloud layer by default; hidden and deleted points are left out)
//       onto the mesh (first mesh layer; none or absent: a box fitted to the scan), splits each wall
//       and adds one façade per wall, rasters written beside the project (or in the base directory)
//       — ONE undo step.
//   facade-resplit FACADE [scan=LAYER] [h=] [w=] [alpha=] [ground=] [top=]
//       re-runs the split of LiDAR façade FACADE (index) with other parameters on the points of its
//       wall, replacing its floors and tiles — ONE undo step (refused while a group holds one of them).
#include "model/actions/action_registry.h"

namespace fenestra::lidar {

void registerLidarActions(ActionRegistry& registry);

}  // namespace fenestra::lidar
