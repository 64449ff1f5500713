#pragma once
// Rectification of a façade photo taken in perspective (the way the paper's inputs were made,
// Musialski et al. 2012, Section 3): the user clicks the façade's four corners, a homography maps
// that quadrilateral onto an upright rectangle, and modeling continues on the rectified image.
//
//   rectify corners=x0,y0,x1,y1,x2,y2,x3,y3 out=PATH [facade=F] [width=W] [height=H]
// Corners are in pixels of façade F's image (origin top-left, y down), in the order top-left,
// top-right, bottom-right, bottom-left. The result is written to PATH and added as a new façade.

#include "model/geometry.h"
#include "model/image.h"
#include "algo/image_cache.h"
#include "model/actions/action_registry.h"

#include <array>
#include <memory>

namespace fenestra {

/// Warps `source` so the quadrilateral `corners` (TL, TR, BR, BL) fills a width×height image
/// (bilinear). width/height 0: the mean lengths of the opposite edges. Throws InvalidArgumentError
/// for a degenerate (collinear, self-intersecting or NaN) quadrilateral or an output above
/// 16384 pixels a side.
ImageRgb8 rectifyImage(const ImageRgb8& source, const std::array<Vec2, 4>& corners, int width = 0, int height = 0);

void registerRectifyAction(ActionRegistry& registry, std::shared_ptr<ImageCache> images);

}  // namespace fenestra
