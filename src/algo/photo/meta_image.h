#pragma once
// Meta-images (Musialski et al. 2012, Sections 3 and 4.2, Fig. 5): several image regions processed
// as one. autoSplit() takes a list of regions directly (each its own DP chain); for a sync-group,
// whose members must all receive the SAME relative split, the members are resampled to a common
// size and averaged into one image, which is split once.

#include "model/geometry.h"
#include "model/image.h"

#include <span>

namespace fenestra {

/// The average of `regions` of `image`, each resampled (area interpolation) to width × height.
/// Throws InvalidArgumentError for an empty list, a region outside the image or a non-positive size.
ImageRgb8 averageRegions(const ImageRgb8& image, std::span<const PixelRect> regions, int width, int height);

/// The pixel rectangle covering a shape rectangle (edges rounded to the nearest pixel, clamped to
/// the image). Empty if nothing of it lies in the image.
PixelRect pixelRectOf(const Rect& r, int imageWidth, int imageHeight);

}  // namespace fenestra
