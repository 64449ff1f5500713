#pragma once
// Geometry on scan layers that needs no GL: point spacing, the level-of-detail order used by the
// point renderer, screen-space selection (rectangle, lasso), and measurement (distances, height
// above the lowest point, plane fit). The scan viewer (render/, app/) calls these; they are tested
// on known geometry in tests/algo/test_scan_tools.cpp.
//
// Units: metres in world coordinates (world = cloud.origin + position) unless stated; screen
// coordinates are pixels with the origin at the top-left of the viewport, y down.

#include "model/point_cloud.h"
#include "model/scan_layer.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace fenestra {

/// Median distance from a point to its k-th nearest neighbour, over `samples` points drawn
/// deterministically from the cloud (metres). Returns 0 for clouds with fewer than k + 1 points.
/// Cost: one pass over the cloud plus a small search per sample (~0.1 s for 5 M points).
double estimatePointSpacing(const PointCloud& cloud, int k = 6, int samples = 1000);

/// Spreads the low 21 bits of v so that bit i lands at bit 3i: one axis of a Morton code.
std::uint64_t mortonSpread3(std::uint64_t v);
/// Sorts keys of the form (30-bit Morton code << 32 | index) by the code, stably (LSD radix sort,
/// 4 passes of 8 bits: ~4x faster than std::sort on 5 M points). Used by the LOD order and by
/// the picking clusters, which both want points in Morton order.
void radixSortByHigh32(std::vector<std::uint64_t>& keys);

/// Level-of-detail order (as in Potree's octree levels): a permutation of the cloud's indices in
/// which every prefix is a spatially uniform subsample. Points are ranked by the coarsest level of a
/// cubic grid hierarchy (cell size halving per level) at which they are the representative of
/// their cell; within one level the order is a deterministic shuffle. So drawing the first N points
/// shows the whole cloud at reduced density, never a spatial chunk of it.
std::vector<std::uint32_t> lodOrder(const PointCloud& cloud, std::uint64_t seed = 1);

// ---- screen-space selection ------------------------------------------------------------------

/// What a selection needs from the camera: clip = viewProjection * vec4(world - origin, 1), with
/// `origin` the view's common render origin (double, so georeferenced clouds do not jitter), and the
/// viewport size in pixels.
struct ScreenProjection {
    glm::dmat4 viewProjection{1.0};
    glm::dvec3 origin{0.0};
    double width = 1.0;
    double height = 1.0;
    /// Pixel position (origin top-left) and NDC depth; returns false for points behind the eye or
    /// outside the depth range.
    bool project(const glm::dvec3& world, glm::dvec2& pixel) const;
};

/// Indices of visible (not hidden, not deleted) points of `layer` whose projection lies in the
/// pixel rectangle spanned by corners a and b (any order). Occluded points are included (as in
/// CloudCompare's segmentation tool): the selection goes through the cloud.
std::vector<std::uint32_t> selectPointsInRect(const ScanLayer& layer, const ScreenProjection& proj, glm::dvec2 a,
                                              glm::dvec2 b);
/// Same for a closed lasso polygon in pixels (even-odd rule). Fewer than 3 vertices select nothing.
std::vector<std::uint32_t> selectPointsInLasso(const ScanLayer& layer, const ScreenProjection& proj,
                                               const std::vector<glm::dvec2>& lasso);
/// Indices of visible points inside an axis-aligned crop box given in world coordinates.
std::vector<std::uint32_t> pointsInBox(const ScanLayer& layer, const glm::dvec3& min, const glm::dvec3& max);

// ---- measurement -----------------------------------------------------------------------------

/// A plane n·x = d in world coordinates (|n| = 1), with the fit's RMS residual (metres).
struct Plane {
    glm::dvec3 point{0.0};   // centroid of the fitted points
    glm::dvec3 normal{0.0, 0.0, 1.0};
    double rms = 0.0;
    std::size_t pointCount = 0;
    /// Signed distance (positive on the normal's side).
    double signedDistance(const glm::dvec3& p) const { return glm::dot(p - point, normal); }
};

/// Least-squares plane (PCA: normal = eigenvector of the smallest eigenvalue of the covariance)
/// through the given world points. Throws InvalidArgumentError for fewer than 3 points or
/// collinear/coincident points.
Plane fitPlane(const std::vector<glm::dvec3>& points);
/// The plane through the selected, visible points of a cloud layer. Throws InvalidStateError when
/// fewer than 3 points are selected, InvalidArgumentError as fitPlane.
Plane fitPlaneToSelection(const ScanLayer& layer);

/// World z of the lowest visible point (metres). Throws InvalidStateError when none is visible.
double lowestPointZ(const ScanLayer& layer);

/// A measurement between picks, ready for display.
struct Measurement {
    double distance = 0.0;        // |b − a|, metres
    glm::dvec3 delta{0.0};        // b − a
    double horizontal = 0.0;      // length of delta's xy part
    double vertical = 0.0;        // delta.z
};
Measurement measure(const glm::dvec3& a, const glm::dvec3& b);

}  // namespace fenestra
