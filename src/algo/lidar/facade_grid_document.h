#pragma once
// Hands a split wall to the document as an editable façade (issue 5): the façade grid FG becomes a
// shape tree wall → floors → tiles, the wall's 2-D points a raster image beside the project, and
// the wall frame the façade's WallFrame, so every tool of the image modeler works on it.
//
// Raster: pixel (px, py) ↔ wall point (x, y) = (px·m, H·m − py·m), m = metresPerPixel, H the raster's
// height in pixels; the façade's WallFrame maps it to the scan (WORLD coordinates). Every point is
// splatted over half the point spacing. Channels: red = point density (96 + 40 per point, saturating),
// green = depth in front of (+) / behind (−) the wall plane
// (128 = on the plane, ±0.5 m full scale), blue = 255 where any point fell.

#include "algo/image.h"
#include "algo/lidar/facade_split.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/lidar/wall_mapping.h"
#include "model/commands/replace_children.h"
#include "model/undo_stack.h"

#include <string>
#include <vector>

namespace fenestra::lidar {

/// The raster of a wall's points. `depths` empty or one per point. Throws InvalidArgumentError for
/// a non-positive size or scale.
ImageRgb8 rasterizeWall(const std::vector<glm::dvec2>& points, const std::vector<double>& depths, double width, double height,
                        double metresPerPixel);

/// Split layout of a wall root in pixels: horizontal lines (y down) and per floor (top to bottom)
/// the vertical lines. Lines closer than a pixel to an edge or to each other are dropped.
struct TreeLayout {
    std::vector<double> rows;                   // pixel y of the floor lines, increasing
    std::vector<std::vector<double>> columns;   // per row band (top first): pixel x of its column lines
};
TreeLayout layoutOf(const FacadeGrid& grid, int imageWidth, int imageHeight, double metresPerPixel);

/// The same as the nested layout of a wall root (floors → tiles) for ReplaceChildren; each floor
/// carries the extra attributes "kind", "confidence" and "replicated". `grid.height` must be the
/// raster's height in metres (imageHeight · metresPerPixel). A grid of several regions gives
/// regions → floors → tiles (each region child carries "region", the band above a region's top
/// "kind" = "outside"); layoutOf describes only the one-region case.
SplitLayout wallLayout(const FacadeGrid& grid, int imageWidth, int imageHeight, double metresPerPixel);

/// Adds one façade for the wall as ONE undo step ("LiDAR façade NAME"): AddFacade, the floor split,
/// the tile splits. The floors get extra attributes "kind" (ground/regular/top), "confidence" and
/// "replicated". Returns the façade's root. Throws InvalidArgumentError (image size 0) with the
/// document unchanged.
NodeId addWallFacade(UndoStack& stack, const std::string& name, const std::string& imagePath, int imageWidth, int imageHeight,
                     double metresPerPixel, const WallFrame2D& frame, const glm::dvec3& worldOrigin, const FacadeGrid& grid);

/// The same inside a caller's transaction (several walls, a re-split: one undo step).
NodeId appendWallFacade(Transaction& tx, const std::string& name, const std::string& imagePath, int imageWidth, int imageHeight,
                        double metresPerPixel, const WallFrame2D& frame, const glm::dvec3& worldOrigin, const FacadeGrid& grid);

/// Writes the raster of every wall of `result` beside `projectPath` (STEM_wall_I.png, I from 0) and
/// adds one façade per wall ("NAMEPREFIX I") as ONE undo step. Returns the roots. Throws IoError (a
/// raster cannot be written; nothing is added then).
std::vector<NodeId> addWallFacades(UndoStack& stack, const PipelineResult& result, const PointCloud& cloud, const std::string& projectPath,
                                   const std::string& namePrefix, double metresPerPixel = 0.02);

/// Per-point depth (metres in front of the wall plane) of a mapped wall's points.
std::vector<double> wallDepths(const MappedWall& wall, const PointCloud& cloud);

}  // namespace fenestra::lidar
